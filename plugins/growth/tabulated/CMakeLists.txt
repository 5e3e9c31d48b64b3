tribosim_plugin(growth.tabulated SOURCES src/tabulated.cpp TESTS tests/test_tabulated.cpp LIBRARIES tribosim::numerics)
