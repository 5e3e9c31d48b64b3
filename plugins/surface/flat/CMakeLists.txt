tribosim_plugin(surface.flat SOURCES src/flat.cpp TESTS tests/test_flat.cpp LIBRARIES tribosim::numerics)
