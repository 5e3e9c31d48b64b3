tribosim_plugin(wear_coefficient.constant SOURCES src/constant.cpp TESTS tests/test_constant.cpp)
