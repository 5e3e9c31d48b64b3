# Unit-testing support installed with the SDK (header <tribosim/testing.hpp>):
#   tribosim::testing    the in-memory NodeContext and helpers; no test framework needed
#   tribosim::test_main  a precompiled Catch2 main, so that a plugin's test compiles only its
#                        own test cases (exported separately: it needs Catch2 where it is used)
add_library(tribosim_testing STATIC test_context.cpp)
add_library(tribosim::testing ALIAS tribosim_testing)
set_target_properties(tribosim_testing PROPERTIES EXPORT_NAME testing OUTPUT_NAME tribosim_testing)
target_link_libraries(tribosim_testing PUBLIC tribosim::sdk)
target_compile_options(tribosim_testing PRIVATE -Wall -Wextra)
install(TARGETS tribosim_testing EXPORT tribosimTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})

if(NOT Catch2_FOUND)
  find_package(Catch2 2 QUIET)
endif()
if(Catch2_FOUND)
  add_library(tribosim_test_main STATIC test_main.cpp)
  add_library(tribosim::test_main ALIAS tribosim_test_main)
  add_library(tribosim_catch_main ALIAS tribosim_test_main)  # the name the suite's CMake uses
  set_target_properties(tribosim_test_main PROPERTIES EXPORT_NAME test_main OUTPUT_NAME tribosim_test_main)
  target_link_libraries(tribosim_test_main PUBLIC Catch2::Catch2)
  install(TARGETS tribosim_test_main EXPORT tribosimTestingTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
  install(EXPORT tribosimTestingTargets NAMESPACE tribosim:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/tribosim)
endif()
