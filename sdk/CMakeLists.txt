file(GLOB_RECURSE sdk_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(tribosim_sdk SHARED ${sdk_sources})
add_library(tribosim::sdk ALIAS tribosim_sdk)
set_target_properties(tribosim_sdk PROPERTIES EXPORT_NAME sdk OUTPUT_NAME tribosim_sdk
                      VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR})
target_include_directories(tribosim_sdk PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(tribosim_sdk PUBLIC Eigen3::Eigen FFTW3::fftw3 Boost::headers Threads::Threads)
target_compile_options(tribosim_sdk PRIVATE -Wall -Wextra)
install(TARGETS tribosim_sdk EXPORT tribosimTargets
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/tribosim DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
add_subdirectory(testing)
