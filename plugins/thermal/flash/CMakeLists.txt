tribosim_plugin(thermal.flash SOURCES src/flash.cpp TESTS tests/test_flash.cpp LIBRARIES tribosim::numerics)
