tribosim_plugin(contact.prescribed SOURCES src/prescribed.cpp TESTS tests/test_prescribed.cpp LIBRARIES tribosim::numerics)
