tribosim_plugin(criterion.max_temperature SOURCES src/max_temperature.cpp TESTS tests/test_max_temperature.cpp LIBRARIES tribosim::numerics)
