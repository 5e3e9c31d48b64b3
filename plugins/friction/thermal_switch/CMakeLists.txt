tribosim_plugin(friction.thermal_switch SOURCES src/thermal_switch.cpp TESTS tests/test_thermal_switch.cpp LIBRARIES tribosim::numerics)
