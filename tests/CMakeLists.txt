# Kernel unit tests, CLI end-to-end tests, workflow tests, the out-of-tree plugin test.
add_subdirectory(plugins)

set(test_tmp ${CMAKE_BINARY_DIR}/test_tmp)
add_library(tribosim_cli_support STATIC support/cli.cpp)
target_include_directories(tribosim_cli_support PUBLIC support)
target_compile_definitions(tribosim_cli_support PUBLIC
  TRIBOSIM_EXECUTABLE="$<TARGET_FILE:tribosim>"
  TRIBOSIM_TEST_TMP="${test_tmp}"
  TRIBOSIM_TEST_WORKFLOWS="${CMAKE_CURRENT_SOURCE_DIR}/workflows"
  TRIBOSIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  TRIBOSIM_TEST_PLUGIN_DIR="${TRIBOSIM_TEST_PLUGIN_DIR}"
  TRIBOSIM_BROKEN_PLUGIN_DIR="${TRIBOSIM_BROKEN_PLUGIN_DIR}"
  TRIBOSIM_DUPLICATE_PLUGIN_DIR="${TRIBOSIM_DUPLICATE_PLUGIN_DIR}")
target_link_libraries(tribosim_cli_support PUBLIC nlohmann_json::nlohmann_json)

add_executable(kernel_tests kernel/test_json_util.cpp kernel/test_cli.cpp kernel/test_shipped_workflows.cpp kernel/test_runner.cpp)
target_link_libraries(kernel_tests PRIVATE tribosim_kernel tribosim_cli_support tribosim_catch_main)
add_dependencies(kernel_tests tribosim test_plugins)
add_test(NAME kernel COMMAND kernel_tests)
set_tests_properties(kernel PROPERTIES LABELS "kernel")

# sdk numerics unit tests: one executable of every tests/sdk/*.cpp.
file(GLOB sdk_test_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/sdk/*.cpp)
add_executable(sdk_tests ${sdk_test_sources})
target_link_libraries(sdk_tests PRIVATE tribosim::sdk tribosim_catch_main)
target_include_directories(sdk_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/support)
add_test(NAME sdk COMMAND sdk_tests)

# The installed tree and an out-of-tree plugin built against it.
add_test(NAME out_of_tree_plugin
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/out_of_tree/run.sh ${CMAKE_BINARY_DIR} ${PROJECT_SOURCE_DIR})
set_tests_properties(out_of_tree_plugin PROPERTIES LABELS "install")

add_test(NAME plugin_includes_only_sdk
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/check_plugin_includes.sh ${PROJECT_SOURCE_DIR})
# End-to-end physics of reduced workflows through the CLI (mild-to-severe transition).
add_executable(integration_tests integration/test_transition.cpp)
target_link_libraries(integration_tests PRIVATE tribosim_cli_support tribosim_catch_main)
add_dependencies(integration_tests tribosim contact_polonsky_keer thermal_flash surface_cylinder surface_gaussian
                 friction_constant friction_thermal_switch wear_archard wear_severe_adhesive stress_love
                 criterion_area_above_temperature criterion_max_temperature criterion_friction_above)
add_test(NAME integration COMMAND integration_tests)
set_tests_properties(integration PROPERTIES LABELS "integration")
