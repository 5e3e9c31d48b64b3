tribosim_plugin(stress.love SOURCES src/love.cpp TESTS tests/test_love.cpp LIBRARIES tribosim::numerics)
