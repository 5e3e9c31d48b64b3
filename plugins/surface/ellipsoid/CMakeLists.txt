tribosim_plugin(surface.ellipsoid SOURCES src/ellipsoid.cpp TESTS tests/test_ellipsoid.cpp LIBRARIES tribosim::numerics)
