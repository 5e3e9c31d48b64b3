#include "png.hpp"

#include <zlib.h>
#include <fstream>
#include <stdexcept>

namespace tribosim::kernel {

namespace {

void put_u32(std::string& out, unsigned long value) {
    for (int shift = 24; shift >= 0; shift -= 8) out += static_cast<char>((value >> shift) & 0xff);
}

// length, type, data, CRC-32 of type and data (section 5.3)
void put_chunk(std::string& out, const char* type, const std::string& data) {
    put_u32(out, data.size());
    const std::string body = std::string(type, 4) + data;
    out += body;
    put_u32(out, crc32(0L, reinterpret_cast<const Bytef*>(body.data()), static_cast<uInt>(body.size())));
}

}  // namespace

std::string encode_png(const RgbImage& image) {
    if (image.width <= 0 || image.height <= 0)
        throw std::invalid_argument("encode_png: an image needs at least one pixel");
    const std::size_t row_bytes = 3 * static_cast<std::size_t>(image.width);
    if (image.rgb.size() != row_bytes * static_cast<std::size_t>(image.height))
        throw std::invalid_argument("encode_png: the pixel buffer does not match width x height x 3");
    // every scanline starts with its filter type, 0 (none)
    std::string raw;
    raw.reserve((row_bytes + 1) * static_cast<std::size_t>(image.height));
    for (int r = 0; r < image.height; ++r) {
        raw += '\0';
        raw.append(reinterpret_cast<const char*>(image.rgb.data()) + r * row_bytes, row_bytes);
    }
    uLongf size = compressBound(static_cast<uLong>(raw.size()));
    std::string compressed(size, '\0');
    if (compress2(reinterpret_cast<Bytef*>(compressed.data()), &size, reinterpret_cast<const Bytef*>(raw.data()),
                  static_cast<uLong>(raw.size()), 6) != Z_OK)
        throw std::runtime_error("encode_png: zlib could not compress the image");
    compressed.resize(size);
    std::string png("\x89PNG\r\n\x1a\n", 8);
    std::string header;
    put_u32(header, static_cast<unsigned long>(image.width));
    put_u32(header, static_cast<unsigned long>(image.height));
    header +=
        std::string("\x08\x02\x00\x00\x00", 5);  // bit depth 8, colour type 2 (RGB), deflate, filter 0, no interlace
    put_chunk(png, "IHDR", header);
    put_chunk(png, "IDAT", compressed);
    put_chunk(png, "IEND", "");
    return png;
}

bool write_png(const std::filesystem::path& file, const RgbImage& image) {
    const std::string bytes = encode_png(image);
    std::ofstream out(file, std::ios::binary);
    out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    return static_cast<bool>(out);
}

std::string base64(const std::string& bytes) {
    static const char* alphabet = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    std::string out;
    out.reserve((bytes.size() + 2) / 3 * 4);
    for (std::size_t i = 0; i < bytes.size(); i += 3) {
        const unsigned a = static_cast<unsigned char>(bytes[i]);
        const unsigned b = i + 1 < bytes.size() ? static_cast<unsigned char>(bytes[i + 1]) : 0u;
        const unsigned c = i + 2 < bytes.size() ? static_cast<unsigned char>(bytes[i + 2]) : 0u;
        const unsigned triple = (a << 16) | (b << 8) | c;
        out += alphabet[(triple >> 18) & 63];
        out += alphabet[(triple >> 12) & 63];
        out += i + 1 < bytes.size() ? alphabet[(triple >> 6) & 63] : '=';
        out += i + 2 < bytes.size() ? alphabet[triple & 63] : '=';
    }
    return out;
}

}  // namespace tribosim::kernel
