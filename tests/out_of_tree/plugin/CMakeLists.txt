# An out-of-tree plugin, built against an installed tribosim exactly as a researcher would.
cmake_minimum_required(VERSION 3.25)
project(max_pressure_criterion LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
find_package(tribosim REQUIRED)
tribosim_add_plugin(criterion.max_pressure SOURCES src/max_pressure.cpp)
enable_testing()
tribosim_add_plugin_test(criterion.max_pressure SOURCES tests/test_max_pressure.cpp)
