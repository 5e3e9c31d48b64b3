#pragma once
// Version of the numerics library (libtribosim_numerics), independent of the plugin ABI: the
// major number is the library's SOVERSION and changes when a numerics interface changes
// incompatibly. sdk/CMakeLists.txt reads the three numbers from this file.
namespace tribosim::numerics {

inline constexpr int kVersionMajor = 4;
inline constexpr int kVersionMinor = 1;
inline constexpr int kVersionPatch = 0;

}  // namespace tribosim::numerics
