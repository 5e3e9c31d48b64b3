# tribosim_add_plugin(<kind.name> SOURCES <files...> [LIBRARIES <libs...>] [OUTPUT_DIRECTORY dir])
# Builds the loadable plugin module <kind.name>.so (the file name is the plugin name: the loader
# finds a plugin by it). It links the plugin contract, tribosim::sdk, and nothing else unless
# asked: a plugin that uses the shared numerics (a tribosim/numerics/ header) adds
# `LIBRARIES tribosim::numerics`. Undefined symbols are link errors, not load-time surprises.
# For out-of-tree plugins after find_package(tribosim); the target is <kind>_<name>.
function(tribosim_add_plugin name)
  cmake_parse_arguments(ARG "" "OUTPUT_DIRECTORY" "SOURCES;LIBRARIES" ${ARGN})
  string(REPLACE "." "_" target ${name})
  add_library(${target} MODULE ${ARG_SOURCES})
  target_link_libraries(${target} PRIVATE tribosim::sdk ${ARG_LIBRARIES})
  target_link_options(${target} PRIVATE LINKER:--no-undefined)
  set_target_properties(${target} PROPERTIES PREFIX "" OUTPUT_NAME ${name})
  if(ARG_OUTPUT_DIRECTORY)
    set_target_properties(${target} PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${ARG_OUTPUT_DIRECTORY})
  endif()
endfunction()

# In-tree: tribosim_plugin(<kind.name> SOURCES ... [TESTS test files...] [LIBRARIES ...])
# (in this argument order; LIBRARIES tribosim::numerics only for a plugin that uses the numerics).
# The plugin's objects are shared by the module and by its test executable. Every in-tree plugin
# module is collected in the global property TRIBOSIM_PLUGIN_TARGETS (the target
# tribosim_plugins builds them all).
function(tribosim_plugin name)
  cmake_parse_arguments(ARG "" "" "SOURCES;TESTS;LIBRARIES" ${ARGN})
  string(REPLACE "." "_" target ${name})
  add_library(${target}_objects OBJECT ${ARG_SOURCES})
  target_link_libraries(${target}_objects PUBLIC tribosim::sdk ${ARG_LIBRARIES})
  target_compile_options(${target}_objects PRIVATE -Wall -Wextra)
  add_library(${target} MODULE $<TARGET_OBJECTS:${target}_objects>)
  target_link_libraries(${target} PRIVATE ${target}_objects)
  target_link_options(${target} PRIVATE LINKER:--no-undefined)
  set_target_properties(${target} PROPERTIES PREFIX "" OUTPUT_NAME ${name}
                        LIBRARY_OUTPUT_DIRECTORY ${TRIBOSIM_PLUGIN_OUTPUT_DIR}
                        INSTALL_RPATH "$ORIGIN/../..")
  set_property(GLOBAL APPEND PROPERTY TRIBOSIM_PLUGIN_TARGETS ${target})
  install(TARGETS ${target} LIBRARY DESTINATION ${TRIBOSIM_PLUGIN_DIR})
  if(ARG_TESTS AND TRIBOSIM_BUILD_TESTS)
    add_executable(${target}_tests ${ARG_TESTS})
    target_link_libraries(${target}_tests PRIVATE ${target}_objects tribosim::testing tribosim::test_main)
    target_include_directories(${target}_tests PRIVATE ${PROJECT_SOURCE_DIR}/tests/support)
    target_compile_options(${target}_tests PRIVATE -Wall -Wextra)
    # the source tree, for tests that read shipped data (__FILE__ is relative under ccache base_dir)
    target_compile_definitions(${target}_tests PRIVATE TRIBOSIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
    add_test(NAME ${name} COMMAND ${target}_tests)
    set_tests_properties(${name} PROPERTIES LABELS "plugin")
  endif()
endfunction()

# tribosim_add_plugin_test(<kind.name> SOURCES <test files...>)
# The unit test of a plugin made by tribosim_add_plugin: the plugin's sources compiled into a test
# executable with <tribosim/testing.hpp> (tribosim::testing) and the shipped, precompiled Catch2
# main (tribosim::test_main), so that only the test cases themselves are compiled. Registers the
# test <kind.name> with CTest (call enable_testing() first).
set(_tribosim_cmake_dir ${CMAKE_CURRENT_LIST_DIR})
function(tribosim_add_plugin_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES" ${ARGN})
  string(REPLACE "." "_" target ${name})
  if(NOT TARGET tribosim::test_main)
    find_package(Catch2 2 REQUIRED)
    include(${_tribosim_cmake_dir}/tribosimTestingTargets.cmake)
  endif()
  get_target_property(plugin_dir ${target} SOURCE_DIR)
  get_target_property(plugin_sources ${target} SOURCES)
  get_target_property(plugin_libraries ${target} LINK_LIBRARIES)
  list(TRANSFORM plugin_sources PREPEND ${plugin_dir}/ REGEX "^[^/]")
  add_executable(${target}_tests ${ARG_SOURCES} ${plugin_sources})
  target_link_libraries(${target}_tests PRIVATE ${plugin_libraries} tribosim::testing tribosim::test_main)
  add_test(NAME ${name} COMMAND ${target}_tests)
endfunction()
