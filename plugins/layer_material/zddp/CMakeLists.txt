tribosim_plugin(layer_material.zddp SOURCES src/zddp.cpp TESTS tests/test_zddp.cpp)
