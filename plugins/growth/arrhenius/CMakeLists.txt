tribosim_plugin(growth.arrhenius SOURCES src/arrhenius.cpp TESTS tests/test_arrhenius.cpp LIBRARIES tribosim::numerics)
