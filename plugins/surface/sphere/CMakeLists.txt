tribosim_plugin(surface.sphere SOURCES src/sphere.cpp TESTS tests/test_sphere.cpp LIBRARIES tribosim::numerics)
