tribosim_plugin(wear.plastic_strain SOURCES src/plastic_strain.cpp TESTS tests/test_plastic_strain.cpp LIBRARIES tribosim::numerics)
