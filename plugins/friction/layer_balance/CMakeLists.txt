tribosim_plugin(friction.layer_balance SOURCES src/layer_balance.cpp TESTS tests/test_layer_balance.cpp LIBRARIES tribosim::numerics)
