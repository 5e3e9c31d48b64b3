# Two libraries. tribosim::sdk is the plugin contract (abi, errors, grid, kinds, node, params,
# scene): the only thing kAbiVersion guards. tribosim::numerics is the shared numerics
# (include/tribosim/numerics, src/numerics) with its own version and SOVERSION; a plugin links it
# only when it asks for it (tribosim_plugin(... LIBRARIES tribosim::numerics)).

# --- tribosim::sdk: the contract ---------------------------------------------------------------
file(GLOB sdk_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(tribosim_sdk SHARED ${sdk_sources})
add_library(tribosim::sdk ALIAS tribosim_sdk)
set_target_properties(tribosim_sdk PROPERTIES EXPORT_NAME sdk OUTPUT_NAME tribosim_sdk
                      VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR})
target_include_directories(tribosim_sdk PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(tribosim_sdk PUBLIC Eigen3::Eigen Boost::headers Threads::Threads)
target_compile_options(tribosim_sdk PRIVATE -Wall -Wextra)

# --- tribosim::numerics: DC-FFT, influence coefficients, Polonsky-Keer, Love stress, eigenstrain
# and SAM, moving heat sources, Krylov, surfaces, field files -----------------------------------
file(STRINGS include/tribosim/numerics/version.hpp numerics_version_lines REGEX "kVersion(Major|Minor|Patch) = [0-9]+")
foreach(part IN ITEMS Major Minor Patch)
  string(REGEX MATCH "kVersion${part} = [0-9]+" numerics_version_part "${numerics_version_lines}")
  string(REGEX MATCH "[0-9]+$" TRIBOSIM_NUMERICS_VERSION_${part} "${numerics_version_part}")
endforeach()
set(TRIBOSIM_NUMERICS_VERSION
    ${TRIBOSIM_NUMERICS_VERSION_Major}.${TRIBOSIM_NUMERICS_VERSION_Minor}.${TRIBOSIM_NUMERICS_VERSION_Patch})
set(TRIBOSIM_NUMERICS_VERSION ${TRIBOSIM_NUMERICS_VERSION} PARENT_SCOPE)
file(GLOB_RECURSE numerics_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/numerics/*.cpp)
add_library(tribosim_numerics SHARED ${numerics_sources})
add_library(tribosim::numerics ALIAS tribosim_numerics)
set_target_properties(tribosim_numerics PROPERTIES EXPORT_NAME numerics OUTPUT_NAME tribosim_numerics
                      VERSION ${TRIBOSIM_NUMERICS_VERSION} SOVERSION ${TRIBOSIM_NUMERICS_VERSION_Major})
# The numerics speak the contract's types (Grid, Field, Scene; SurfaceContribution is a SurfaceModel).
target_link_libraries(tribosim_numerics PUBLIC tribosim::sdk FFTW3::fftw3 Threads::Threads)
target_compile_options(tribosim_numerics PRIVATE -Wall -Wextra)
# Measured-topography readers (topography_formats.cpp): X3P is a zip of XML + binary, Zygo .datx is HDF5.
# libzip through pkg-config: Debian's libzip CMake package also demands the zipcmp tools
find_package(PkgConfig REQUIRED)
pkg_check_modules(LIBZIP REQUIRED IMPORTED_TARGET libzip)
find_package(pugixml REQUIRED)
find_package(HDF5 REQUIRED COMPONENTS C)
target_link_libraries(tribosim_numerics PRIVATE PkgConfig::LIBZIP pugixml::pugixml HDF5::HDF5)

install(TARGETS tribosim_sdk tribosim_numerics EXPORT tribosimTargets
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/tribosim DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
add_subdirectory(testing)
