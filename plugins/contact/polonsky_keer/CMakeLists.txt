tribosim_plugin(contact.polonsky_keer SOURCES src/polonsky_keer.cpp TESTS tests/test_polonsky_keer.cpp LIBRARIES tribosim::numerics)
