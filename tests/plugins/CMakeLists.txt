# Plugins used only by the kernel tests, in their own folder (loaded via TRIBOSIM_PLUGIN_PATH).
set(test_plugin_dir ${CMAKE_BINARY_DIR}/test_plugins)
set(TRIBOSIM_TEST_PLUGIN_DIR ${test_plugin_dir} PARENT_SCOPE)
tribosim_add_plugin(surface.test_constant SOURCES test_constant_surface.cpp OUTPUT_DIRECTORY ${test_plugin_dir}
                    LIBRARIES tribosim::numerics)
tribosim_add_plugin(contact.test_linear SOURCES test_linear_contact.cpp OUTPUT_DIRECTORY ${test_plugin_dir})
tribosim_add_plugin(contact.test_input_error SOURCES test_input_error.cpp OUTPUT_DIRECTORY ${test_plugin_dir})
tribosim_add_plugin(thermal.test_map SOURCES test_map.cpp OUTPUT_DIRECTORY ${test_plugin_dir})
target_compile_definitions(thermal_test_map PRIVATE TEST_MAP_KIND=1)
tribosim_add_plugin(friction.test_map SOURCES test_map.cpp OUTPUT_DIRECTORY ${test_plugin_dir})
target_compile_definitions(friction_test_map PRIVATE TEST_MAP_KIND=2)
tribosim_add_plugin(wear.test_uniform SOURCES test_wear.cpp OUTPUT_DIRECTORY ${test_plugin_dir})
target_compile_definitions(wear_test_uniform PRIVATE TEST_WEAR_KIND=1)
tribosim_add_plugin(criterion.test_threshold SOURCES test_wear.cpp OUTPUT_DIRECTORY ${test_plugin_dir})
target_compile_definitions(criterion_test_threshold PRIVATE TEST_WEAR_KIND=2)
# Broken on purpose: one per refusal path, in a folder of their own (broken/).
add_subdirectory(broken)
set(TRIBOSIM_BROKEN_PLUGIN_DIR ${TRIBOSIM_BROKEN_PLUGIN_DIR} PARENT_SCOPE)
set(TRIBOSIM_FAULTY_PLUGIN_DIR ${TRIBOSIM_FAULTY_PLUGIN_DIR} PARENT_SCOPE)
# The same plugin name in a second folder: a duplicate the loader must report.
set(duplicate_plugin_dir ${CMAKE_BINARY_DIR}/test_plugins_duplicate)
set(TRIBOSIM_DUPLICATE_PLUGIN_DIR ${duplicate_plugin_dir} PARENT_SCOPE)
add_library(duplicate_test_constant MODULE test_constant_surface.cpp)
target_link_libraries(duplicate_test_constant PRIVATE tribosim::sdk tribosim::numerics)
set_target_properties(duplicate_test_constant PROPERTIES PREFIX "" OUTPUT_NAME surface.test_constant
                      LIBRARY_OUTPUT_DIRECTORY ${duplicate_plugin_dir})
add_custom_target(test_plugins DEPENDS surface_test_constant contact_test_linear contact_test_input_error thermal_test_map
                  friction_test_map wear_test_uniform criterion_test_threshold broken_test_plugins faulty_test_plugins
                  duplicate_test_constant)
