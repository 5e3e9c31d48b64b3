tribosim_plugin(surface.gaussian SOURCES src/gaussian.cpp TESTS tests/test_gaussian.cpp LIBRARIES tribosim::numerics)
