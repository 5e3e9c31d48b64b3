# Plugins broken on purpose, one per refusal path of the loader and the kernel
# (tests/kernel/test_plugin_loader.cpp), kept in a folder of their own so that listing the good
# ones stays clean. The file name is what the loader looks a plugin up by.
set(broken_plugin_dir ${CMAKE_BINARY_DIR}/test_plugins_broken)
set(TRIBOSIM_BROKEN_PLUGIN_DIR ${broken_plugin_dir} PARENT_SCOPE)
set(broken_plugin_targets "")
function(broken_plugin name source)
  tribosim_add_plugin(${name} SOURCES ${source} OUTPUT_DIRECTORY ${broken_plugin_dir})
  string(REPLACE "." "_" target ${name})
  target_include_directories(${target} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  set(broken_plugin_targets ${broken_plugin_targets} ${target} PARENT_SCOPE)
endfunction()
broken_plugin(contact.test_abi_mismatch abi_mismatch.cpp)
broken_plugin(contact.test_old_abi abi_mismatch.cpp)
target_compile_definitions(contact_test_old_abi PRIVATE "BROKEN_ABI_VERSION=(tribosim::kAbiVersion - 1)"
                           BROKEN_NAME="contact.test_old_abi")
broken_plugin(contact.test_no_entry_point no_entry_point.cpp)
broken_plugin(contact.test_null_info null_info.cpp)
broken_plugin(contact.test_info_size info_size.cpp)
broken_plugin(contact.test_misnamed misnamed.cpp)
broken_plugin(lubricant.test_unknown_kind unknown_kind.cpp)
broken_plugin(friction.test_kind_prefix kind_prefix.cpp)
broken_plugin(contact.test_wrong_interface wrong_interface.cpp)
broken_plugin(surface.test_throwing_constructor throwing.cpp)
target_compile_definitions(surface_test_throwing_constructor PRIVATE THROW_IN_CONSTRUCTOR=1)
broken_plugin(surface.test_throwing_run throwing.cpp)
target_compile_definitions(surface_test_throwing_run PRIVATE THROW_IN_CONSTRUCTOR=0)
# Not a shared library at all (a file truncated by a failed copy).
file(MAKE_DIRECTORY ${broken_plugin_dir})
file(WRITE ${broken_plugin_dir}/contact.test_not_a_library.so "not an ELF file\n")
add_custom_target(broken_test_plugins DEPENDS ${broken_plugin_targets})
# Plugins that fail at run time the way careless code does (faulty.cpp, FAULT selects), in a
# folder of their own: one of them crashes whoever opens its library, so listing the broken
# folder above stays possible in-process.
set(faulty_plugin_dir ${CMAKE_BINARY_DIR}/test_plugins_faulty)
set(TRIBOSIM_FAULTY_PLUGIN_DIR ${faulty_plugin_dir} PARENT_SCOPE)
set(faulty_plugin_targets "")
foreach(fault IN ITEMS throw_int_constructor:1 throw_int_configure:2 throw_int_run:3 segfault_run:4 exit_run:5
                       schema_throws:6 crash_on_load:7 slow:8)
  string(REPLACE ":" ";" parts ${fault})
  list(GET parts 0 fault_name)
  list(GET parts 1 fault_number)
  tribosim_add_plugin(surface.test_${fault_name} SOURCES faulty.cpp OUTPUT_DIRECTORY ${faulty_plugin_dir})
  target_compile_definitions(surface_test_${fault_name} PRIVATE FAULT=${fault_number})
  # their crashes are the point: not turned into sanitizer reports under TRIBOSIM_SANITIZE
  target_compile_options(surface_test_${fault_name} PRIVATE -fno-sanitize=all)
  list(APPEND faulty_plugin_targets surface_test_${fault_name})
endforeach()
add_custom_target(faulty_test_plugins DEPENDS ${faulty_plugin_targets})
