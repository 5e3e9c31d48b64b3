#pragma once
// A small PNG encoder: 8-bit RGB, one IDAT chunk compressed with zlib (filter type 0 on every
// row), as the field figures need; PNG specification (ISO/IEC 15948) sections 5, 11.2.2, 12.
#include <filesystem>
#include <string>
#include <vector>

namespace tribosim::kernel {

// An RGB image, row 0 at the top: pixel (column c, row r) at rgb[3 * (r * width + c)].
struct RgbImage {
    int width = 0, height = 0;
    std::vector<unsigned char> rgb;
};

// The bytes of a PNG file holding `image` (throws std::invalid_argument for an empty image or a
// buffer of the wrong size).
std::string encode_png(const RgbImage& image);

// encode_png written to `file`; false when the file cannot be written.
bool write_png(const std::filesystem::path& file, const RgbImage& image);

// Base64 (RFC 4648) of `bytes`, for a PNG embedded in an SVG figure as a data URI.
std::string base64(const std::string& bytes);

}  // namespace tribosim::kernel
