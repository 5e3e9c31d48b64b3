tribosim_plugin(criterion.friction_above SOURCES src/friction_above.cpp TESTS tests/test_friction_above.cpp LIBRARIES tribosim::numerics)
