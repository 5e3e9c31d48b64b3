tribosim_plugin(wear.archard SOURCES src/archard.cpp TESTS tests/test_archard.cpp LIBRARIES tribosim::numerics)
