tribosim_plugin(contact.sam SOURCES src/sam.cpp TESTS tests/test_sam.cpp LIBRARIES tribosim::numerics)
