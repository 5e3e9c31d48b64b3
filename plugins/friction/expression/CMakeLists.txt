tribosim_plugin(friction.expression SOURCES src/expression.cpp TESTS tests/test_expression.cpp LIBRARIES tribosim::numerics)
