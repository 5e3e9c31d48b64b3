tribosim_plugin(wear.severe_adhesive SOURCES src/severe_adhesive.cpp TESTS tests/test_severe_adhesive.cpp LIBRARIES tribosim::numerics)
