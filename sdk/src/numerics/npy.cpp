#include "tribosim/numerics/npy.hpp"

#include <algorithm>
#include <bit>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "tribosim/errors.hpp"

namespace tribosim::numerics {
namespace {

static_assert(std::endian::native == std::endian::little, "the .npy code assumes a little-endian host");

constexpr char kMagic[] = "\x93NUMPY";

// The quoted value after 'key': in the header dict.
std::string dict_value(const std::string& header, const std::string& key, const std::string& path) {
    const auto key_pos = header.find("'" + key + "'");
    if (key_pos == std::string::npos) throw InputError(path, "npy header has no '" + key + "' entry");
    const auto colon = header.find(':', key_pos);
    if (colon == std::string::npos) throw InputError(path, "npy header is malformed near '" + key + "'");
    auto begin = header.find_first_not_of(" \t", colon + 1);
    if (begin == std::string::npos) throw InputError(path, "npy header is malformed near '" + key + "'");
    if (header[begin] == '\'' || header[begin] == '"') {
        const auto end = header.find(header[begin], begin + 1);
        if (end == std::string::npos) throw InputError(path, "npy header is malformed near '" + key + "'");
        return header.substr(begin + 1, end - begin - 1);
    }
    if (header[begin] == '(') {
        const auto end = header.find(')', begin);
        if (end == std::string::npos) throw InputError(path, "npy header is malformed near '" + key + "'");
        return header.substr(begin + 1, end - begin - 1);
    }
    const auto end = header.find_first_of(",}", begin);
    std::string word = header.substr(begin, end - begin);
    while (!word.empty() && (word.back() == ' ' || word.back() == '\t')) word.pop_back();
    return word;
}

std::vector<std::size_t> parse_shape(const std::string& text, const std::string& path) {
    std::vector<std::size_t> shape;
    std::stringstream stream(text);
    std::string item;
    while (std::getline(stream, item, ',')) {
        const auto first = item.find_first_not_of(" \t");
        if (first == std::string::npos) continue;  // trailing comma of a 1-tuple
        const auto last = item.find_last_not_of(" \tL");
        const std::string digits = item.substr(first, last - first + 1);
        if (digits.empty() || digits.find_first_not_of("0123456789") != std::string::npos)
            throw InputError(path, "npy shape '(" + text + ")' is not a tuple of integers");
        if (digits.size() > 18)  // above 10^18: more than any file holds, and stoull could overflow
            throw InputError(path, "npy shape '(" + text + ")': extent " + digits + " is too large");
        shape.push_back(static_cast<std::size_t>(std::stoull(digits)));
    }
    return shape;
}

std::size_t product(const std::vector<std::size_t>& shape) {
    std::size_t count = 1;
    for (auto extent : shape) count *= extent;
    return count;
}

// The element count of `shape`, refused when it exceeds kMaxNpyElements (checked factor by
// factor, so that a product that would wrap around is refused as well).
std::size_t checked_count(const std::vector<std::size_t>& shape, const std::string& path) {
    std::size_t count = 1;
    for (auto extent : shape) {
        if (extent != 0 && count > kMaxNpyElements / extent)
            throw InputError(path, "npy shape declares more than " + std::to_string(kMaxNpyElements) +
                                       " elements; refused before reading");
        count *= extent;
    }
    return count;
}

}  // namespace

std::size_t NpyArray::size() const {
    return product(shape);
}

NpyArray read_npy(const std::string& path) {
    std::error_code status_error;
    const auto status = std::filesystem::status(path, status_error);
    if (!status_error && std::filesystem::exists(status) && !std::filesystem::is_regular_file(status))
        throw InputError(path, "not a regular file (a directory, FIFO or device)");
    std::ifstream file(path, std::ios::binary);
    if (!file) throw InputError(path, "cannot open file");
    file.seekg(0, std::ios::end);
    const auto file_bytes = static_cast<std::size_t>(std::max<std::streamoff>(0, file.tellg()));
    file.seekg(0, std::ios::beg);
    char magic[6] = {};
    unsigned char version[2] = {};
    file.read(magic, 6);
    file.read(reinterpret_cast<char*>(version), 2);
    if (!file || std::memcmp(magic, kMagic, 6) != 0) throw InputError(path, "not a .npy file (bad magic string)");
    std::uint32_t header_length = 0;
    if (version[0] == 1) {
        unsigned char bytes[2] = {};
        file.read(reinterpret_cast<char*>(bytes), 2);
        header_length = bytes[0] | (bytes[1] << 8);
    } else if (version[0] == 2 || version[0] == 3) {
        unsigned char bytes[4] = {};
        file.read(reinterpret_cast<char*>(bytes), 4);
        header_length = bytes[0] | (bytes[1] << 8) | (bytes[2] << 16) | (static_cast<std::uint32_t>(bytes[3]) << 24);
    } else {
        throw InputError(
            path, "unsupported .npy format version " + std::to_string(version[0]) + "." + std::to_string(version[1]));
    }
    if (header_length > kMaxNpyHeaderBytes || header_length > file_bytes)
        throw InputError(path, "npy header of " + std::to_string(header_length) + " bytes (at most " +
                                   std::to_string(kMaxNpyHeaderBytes) + ", and within the file)");
    std::string header(header_length, '\0');
    file.read(header.data(), header_length);
    if (!file) throw InputError(path, "truncated .npy header");

    const std::string descr = dict_value(header, "descr", path);
    const std::string order = dict_value(header, "fortran_order", path);
    NpyArray array;
    array.shape = parse_shape(dict_value(header, "shape", path), path);
    std::size_t item_size = 0;
    if (descr == "<f8") {
        item_size = 8;
    } else if (descr == "<f4") {
        item_size = 4;
        array.single_precision = true;
    } else if (descr == ">f8" || descr == ">f4") {
        throw InputError(path, "big-endian data ('" + descr + "') is not supported; save as little endian");
    } else {
        throw InputError(path, "data type '" + descr + "' is not supported (float64 '<f8' or float32 '<f4')");
    }
    bool fortran_order = false;
    if (order == "True")
        fortran_order = true;
    else if (order != "False")
        throw InputError(path, "npy header: fortran_order is '" + order + "'");

    const std::size_t count = checked_count(array.shape, path);
    const auto data_start = static_cast<std::size_t>(file.tellg());
    const std::size_t available = file_bytes > data_start ? file_bytes - data_start : 0;
    if (count * item_size > available)
        throw InputError(path, "file truncated: shape needs " + std::to_string(count) + " values, found " +
                                   std::to_string(available / item_size));
    std::vector<char> bytes(count * item_size);
    file.read(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    if (static_cast<std::size_t>(file.gcount()) != bytes.size())
        throw InputError(path, "file truncated: shape needs " + std::to_string(count) + " values, found " +
                                   std::to_string(file.gcount() / static_cast<std::streamsize>(item_size)));
    std::vector<double> stored(count);
    for (std::size_t k = 0; k < count; ++k) {
        if (item_size == 8) {
            std::memcpy(&stored[k], bytes.data() + 8 * k, 8);
        } else {
            float value;
            std::memcpy(&value, bytes.data() + 4 * k, 4);
            stored[k] = value;
        }
    }
    if (!fortran_order || array.shape.size() < 2) {
        array.values = std::move(stored);
        return array;
    }
    // Fortran (column-major) order to C order: walk the C index, accumulate the F offset.
    array.values.resize(count);
    const std::size_t rank = array.shape.size();
    std::vector<std::size_t> fortran_stride(rank, 1), index(rank, 0);
    for (std::size_t d = 1; d < rank; ++d) fortran_stride[d] = fortran_stride[d - 1] * array.shape[d - 1];
    for (std::size_t k = 0; k < count; ++k) {
        std::size_t offset = 0;
        for (std::size_t d = 0; d < rank; ++d) offset += index[d] * fortran_stride[d];
        array.values[k] = stored[offset];
        for (std::size_t d = rank; d-- > 0;) {
            if (++index[d] < array.shape[d]) break;
            index[d] = 0;
        }
    }
    return array;
}

Field read_npy_field(const std::string& path) {
    NpyArray array = read_npy(path);
    if (array.shape.size() != 2)
        throw InputError(
            path, "expected a 2-D array, the file holds " + std::to_string(array.shape.size()) + " dimension(s)");
    Field field(static_cast<Eigen::Index>(array.shape[0]), static_cast<Eigen::Index>(array.shape[1]));
    std::copy(array.values.begin(), array.values.end(), field.data());
    return field;
}

void write_npy(const std::string& path, const std::vector<std::size_t>& shape, const double* values) {
    std::string shape_text = "(";
    for (std::size_t d = 0; d < shape.size(); ++d)
        shape_text += std::to_string(shape[d]) + (shape.size() == 1 ? "," : (d + 1 < shape.size() ? ", " : ""));
    shape_text += ")";
    std::string header = "{'descr': '<f8', 'fortran_order': False, 'shape': " + shape_text + ", }";
    // magic (6) + version (2) + length (2) + header + '\n' is a multiple of 64 bytes
    const std::size_t unpadded = 10 + header.size() + 1;
    header.append((64 - unpadded % 64) % 64, ' ');
    header.push_back('\n');
    if (header.size() > 65535) throw std::runtime_error("npy header too long: " + path);
    std::ofstream file(path, std::ios::binary | std::ios::trunc);
    if (!file) throw std::runtime_error("cannot write " + path);
    file.write(kMagic, 6);
    const char version[2] = {1, 0};
    file.write(version, 2);
    const unsigned char length[2] = {static_cast<unsigned char>(header.size() & 0xff),
                                     static_cast<unsigned char>(header.size() >> 8)};
    file.write(reinterpret_cast<const char*>(length), 2);
    file.write(header.data(), static_cast<std::streamsize>(header.size()));
    file.write(reinterpret_cast<const char*>(values), static_cast<std::streamsize>(product(shape) * sizeof(double)));
    if (!file) throw std::runtime_error("error writing " + path);
}

void write_npy(const std::string& path, const Field& field) {
    write_npy(path, {static_cast<std::size_t>(field.rows()), static_cast<std::size_t>(field.cols())}, field.data());
}

void write_npy(const std::string& path, const VolumeField& volume) {
    if (volume.layers.empty()) throw std::runtime_error("cannot write an empty volume field to " + path);
    const auto nx = static_cast<std::size_t>(volume.layers.front().rows());
    const auto ny = static_cast<std::size_t>(volume.layers.front().cols());
    std::vector<double> values;
    values.reserve(volume.layers.size() * nx * ny);
    for (const auto& layer : volume.layers) {
        if (static_cast<std::size_t>(layer.rows()) != nx || static_cast<std::size_t>(layer.cols()) != ny)
            throw std::runtime_error("volume layers differ in shape: " + path);
        values.insert(values.end(), layer.data(), layer.data() + layer.size());
    }
    write_npy(path, {volume.layers.size(), nx, ny}, values.data());
}

}  // namespace tribosim::numerics
