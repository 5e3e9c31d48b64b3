tribosim_plugin(wear_coefficient.expression SOURCES src/expression.cpp TESTS tests/test_expression.cpp LIBRARIES tribosim::numerics)
