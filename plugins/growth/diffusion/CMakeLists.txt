tribosim_plugin(growth.diffusion SOURCES src/diffusion.cpp TESTS tests/test_diffusion.cpp)
