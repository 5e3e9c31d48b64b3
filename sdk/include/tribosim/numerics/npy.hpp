#pragma once
// NumPy .npy files (format versions 1.0, 2.0, 3.0; https://numpy.org/doc/stable/reference/
// generated/numpy.lib.format.html). Reading: little-endian float64 ('<f8') or float32 ('<f4'),
// C or Fortran order, any number of dimensions. Writing: version 1.0, '<f8', C order.
// Errors are tribosim::InputError with the file in `where`. Before anything is allocated the
// reader refuses a header longer than kMaxNpyHeaderBytes, a shape whose element or byte count
// overflows, more than kMaxNpyElements elements, and a shape the file is too short to hold.
#include <cstddef>
#include <string>
#include <vector>

#include "tribosim/grid.hpp"

namespace tribosim::numerics {

inline constexpr std::size_t kMaxNpyHeaderBytes = 65536;              // numpy writes a few hundred
inline constexpr std::size_t kMaxNpyElements = std::size_t{1} << 27;  // 1 GiB as float64

struct NpyArray {
    std::vector<std::size_t> shape;
    std::vector<double> values;     // C (row-major) order, converted to double
    bool single_precision = false;  // the file held float32
    std::size_t size() const;
};

NpyArray read_npy(const std::string& path);
// A 2-D array as a Field (throws InputError if the array is not 2-D).
Field read_npy_field(const std::string& path);

// Writes `values` (C order) with the given shape. Throws std::runtime_error on I/O failure.
void write_npy(const std::string& path, const std::vector<std::size_t>& shape, const double* values);
void write_npy(const std::string& path, const Field& field);  // shape (nx, ny)
// A volume field as shape (nz, nx, ny).
void write_npy(const std::string& path, const VolumeField& volume);

}  // namespace tribosim::numerics
