tribosim_plugin(surface.cylinder SOURCES src/cylinder.cpp TESTS tests/test_cylinder.cpp LIBRARIES tribosim::numerics)
