tribosim_plugin(wear.tribochemical SOURCES src/tribochemical.cpp TESTS tests/test_tribochemical.cpp LIBRARIES tribosim::numerics)
