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
    target_link_libraries(${target}_tests PRIVATE ${target}_objects tribosim_catch_main tribosim_test_support)
    add_test(NAME ${name} COMMAND ${target}_tests)
    set_tests_properties(${name} PROPERTIES LABELS "plugin")
  endif()
endfunction()
