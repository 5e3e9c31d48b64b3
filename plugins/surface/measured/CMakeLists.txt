tribosim_plugin(surface.measured SOURCES src/measured.cpp TESTS tests/test_measured.cpp LIBRARIES tribosim::numerics)
