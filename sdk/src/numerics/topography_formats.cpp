#include "tribosim/numerics/topography_formats.hpp"

#include <hdf5.h>
#include <zip.h>
#include <pugixml.hpp>

#include <algorithm>
#include <bit>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <memory>
#include <sstream>

#include "tribosim/errors.hpp"

namespace tribosim::numerics {

std::size_t Topography::missing_count() const {
    return static_cast<std::size_t>(missing.count());
}

namespace {

std::string trimmed(std::string text) {
    const auto keep = [](unsigned char c) { return !(std::isspace(c) || c == '\0'); };
    text.erase(text.begin(), std::find_if(text.begin(), text.end(), keep));
    text.erase(std::find_if(text.rbegin(), text.rend(), keep).base(), text.end());
    return text;
}

std::string at_offset(const std::string& path, std::uint64_t offset) {
    return path + "@" + std::to_string(offset);
}

double parse_number(const std::string& text, const std::string& where) {
    const std::string value = trimmed(text);
    if (value.empty()) throw InputError(where, "no value");
    errno = 0;
    char* end = nullptr;
    const double number = std::strtod(value.c_str(), &end);
    if (end != value.c_str() + value.size() || errno == ERANGE || !std::isfinite(number))
        throw InputError(where, "'" + value + "' is not a finite number");
    return number;
}

// A dimension: a positive integer no larger than kMaxTopographyPoints.
std::size_t parse_dimension(const std::string& text, const std::string& where) {
    const std::string value = trimmed(text);
    if (value.empty() || value.find_first_not_of("0123456789") != std::string::npos || value.size() > 12)
        throw InputError(where, "'" + value + "' is not a positive integer");
    const auto number = std::stoull(value);
    if (number == 0) throw InputError(where, "is 0");
    if (number > kMaxTopographyPoints)
        throw InputError(where, value + " exceeds the limit of " + std::to_string(kMaxTopographyPoints) + " points");
    return static_cast<std::size_t>(number);
}

void check_points(std::size_t nx, std::size_t ny, const std::string& where) {
    if (nx == 0 || ny == 0) throw InputError(where, "a dimension is 0");
    if (nx > kMaxTopographyPoints / ny)
        throw InputError(where, std::to_string(nx) + " x " + std::to_string(ny) + " points exceed the limit of " +
                                    std::to_string(kMaxTopographyPoints));
    if (nx < 2 || ny < 2) throw InputError(where, "needs at least 2 x 2 points");
}

Topography empty_topography(std::size_t nx, std::size_t ny, double dx, double dy, const std::string& format,
                            const std::string& where) {
    if (!(dx > 0.0) || !(dy > 0.0) || !std::isfinite(dx) || !std::isfinite(dy)) {
        std::ostringstream message;
        message << "pixel size " << dx << " x " << dy << " m is not positive and finite";
        throw InputError(where, message.str());
    }
    Topography topography;
    topography.height = Field::Zero(static_cast<Eigen::Index>(nx), static_cast<Eigen::Index>(ny));
    topography.missing = MissingMask::Constant(static_cast<Eigen::Index>(nx), static_cast<Eigen::Index>(ny), false);
    topography.dx = dx;
    topography.dy = dy;
    topography.format = format;
    return topography;
}

// Stores one value in metres; NaN is a missing point, an infinite value an error.
void store(Topography& topography, Eigen::Index i, Eigen::Index j, double value, const std::string& path) {
    if (std::isnan(value)) {
        topography.height(i, j) = std::numeric_limits<double>::quiet_NaN();
        topography.missing(i, j) = true;
    } else if (!std::isfinite(value)) {
        throw InputError(path, "height at (" + std::to_string(i) + ", " + std::to_string(j) + ") is infinite");
    } else {
        topography.height(i, j) = value;
    }
}

template <typename T>
T little_endian(const unsigned char* bytes) {
    static_assert(std::endian::native == std::endian::little, "big-endian hosts are not supported");
    T value;
    std::memcpy(&value, bytes, sizeof(T));
    return value;
}

std::uint64_t file_size(const std::string& path) {
    std::error_code error;
    const auto size = std::filesystem::file_size(path, error);
    if (error) throw InputError(path, "cannot be read: " + error.message());
    return size;
}

std::ifstream open_binary(const std::string& path) {
    std::ifstream stream(path, std::ios::binary);
    if (!stream) throw InputError(path, "cannot be opened");
    return stream;
}

std::vector<unsigned char> read_bytes(std::ifstream& stream, std::uint64_t offset, std::size_t count,
                                      const std::string& path) {
    std::vector<unsigned char> bytes(count);
    stream.seekg(static_cast<std::streamoff>(offset));
    stream.read(reinterpret_cast<char*>(bytes.data()), static_cast<std::streamsize>(count));
    if (static_cast<std::size_t>(stream.gcount()) != count)
        throw InputError(at_offset(path, offset), "file truncated: " + std::to_string(count) + " bytes expected");
    return bytes;
}

// --- X3P ------------------------------------------------------------------------------------

struct ZipCloser {
    void operator()(zip_t* archive) const { zip_discard(archive); }
};
using Zip = std::unique_ptr<zip_t, ZipCloser>;

Zip open_zip(const std::string& path) {
    int error = 0;
    zip_t* archive = zip_open(path.c_str(), ZIP_RDONLY, &error);
    if (archive == nullptr) throw InputError(path, "not a readable zip archive (an X3P file is a zip)");
    return Zip(archive);
}

// The uncompressed entry `name`, refused if its declared size differs from `expected` (or
// exceeds `limit` when `expected` is 0) before anything is allocated.
std::vector<unsigned char> zip_entry(zip_t* archive, const std::string& name, std::uint64_t expected,
                                     std::uint64_t limit, const std::string& path) {
    zip_stat_t stat;
    zip_stat_init(&stat);
    if (zip_stat(archive, name.c_str(), 0, &stat) != 0 || !(stat.valid & ZIP_STAT_SIZE))
        throw InputError(path + ":" + name, "entry missing from the archive");
    if (expected != 0 && stat.size != expected)
        throw InputError(path + ":" + name, "holds " + std::to_string(stat.size) + " bytes, the header declares " +
                                                std::to_string(expected));
    if (stat.size > limit)
        throw InputError(path + ":" + name,
                         std::to_string(stat.size) + " bytes exceed the limit of " + std::to_string(limit));
    std::unique_ptr<zip_file_t, decltype(&zip_fclose)> file(zip_fopen(archive, name.c_str(), 0), &zip_fclose);
    if (!file) throw InputError(path + ":" + name, "cannot be opened (compression or encryption not supported)");
    std::vector<unsigned char> bytes(stat.size);
    std::uint64_t done = 0;
    while (done < stat.size) {
        const auto got = zip_fread(file.get(), bytes.data() + done, stat.size - done);
        if (got <= 0)
            throw InputError(path + ":" + name, "truncated or corrupt after " + std::to_string(done) + " bytes");
        done += static_cast<std::uint64_t>(got);
    }
    return bytes;
}

pugi::xml_node required_child(const pugi::xml_node& parent, const char* name, const std::string& path,
                              const std::string& parent_key) {
    const auto child = parent.child(name);
    const std::string key = parent_key.empty() ? name : parent_key + "/" + name;
    if (!child) throw InputError(path + ":main.xml:" + key, "missing");
    return child;
}

std::string key_of(const std::string& parent, const char* name) {
    return parent + "/" + name;
}

struct X3pAxis {
    std::string type;       // I (incremental) or A (absolute)
    std::string data_type;  // I, L, F, D
    double increment = 1.0;
    double offset = 0.0;
};

X3pAxis x3p_axis(const pugi::xml_node& axes, const char* name, const std::string& path) {
    const std::string key = std::string("Record1/Axes/") + name;
    const auto node = required_child(axes, name, path, "Record1/Axes");
    X3pAxis axis;
    axis.type = trimmed(required_child(node, "AxisType", path, key).child_value());
    if (const auto type = node.child("DataType")) axis.data_type = trimmed(type.child_value());
    if (const auto increment = node.child("Increment"))
        axis.increment = parse_number(increment.child_value(), path + ":main.xml:" + key_of(key, "Increment"));
    if (const auto offset = node.child("Offset"))
        axis.offset = parse_number(offset.child_value(), path + ":main.xml:" + key_of(key, "Offset"));
    return axis;
}

}  // namespace

Topography read_x3p(const std::string& path) {
    const Zip archive = open_zip(path);
    const auto xml_bytes = zip_entry(archive.get(), "main.xml", 0, 64u << 20, path);
    pugi::xml_document document;
    const auto parsed = document.load_buffer(xml_bytes.data(), xml_bytes.size());
    if (!parsed)
        throw InputError(path + ":main.xml@" + std::to_string(parsed.offset),
                         std::string("not well-formed XML: ") + parsed.description());
    const auto root = document.document_element();
    const std::string root_name = root.name();
    if (root_name.size() < 9 || root_name.compare(root_name.size() - 9, 9, "ISO5436_2") != 0)
        throw InputError(path + ":main.xml", "root element '" + root_name + "' is not ISO5436_2");
    const auto record1 = required_child(root, "Record1", path, "");
    const std::string feature = trimmed(required_child(record1, "FeatureType", path, "Record1").child_value());
    if (feature != "SUR")
        throw InputError(path + ":main.xml:Record1/FeatureType", "'" + feature + "' is not SUR (an areal surface)");
    const auto axes = required_child(record1, "Axes", path, "Record1");
    const X3pAxis cx = x3p_axis(axes, "CX", path), cy = x3p_axis(axes, "CY", path), cz = x3p_axis(axes, "CZ", path);
    if (cx.type != "I" || cy.type != "I")
        throw InputError(path + ":main.xml:Record1/Axes/" + (cx.type != "I" ? "CX" : "CY") + "/AxisType",
                         "only incremental (I) lateral axes are read (absolute coordinates are a point cloud)");
    if (cz.type != "A") throw InputError(path + ":main.xml:Record1/Axes/CZ/AxisType", "must be A (absolute)");
    std::size_t bytes_per_point = 0;
    if (cz.data_type == "I")
        bytes_per_point = 2;
    else if (cz.data_type == "L" || cz.data_type == "F")
        bytes_per_point = 4;
    else if (cz.data_type == "D")
        bytes_per_point = 8;
    else
        throw InputError(path + ":main.xml:Record1/Axes/CZ/DataType",
                         "'" + cz.data_type + "' is not one of I, L, F, D");

    const auto record3 = required_child(root, "Record3", path, "");
    if (record3.child("ListDimension"))
        throw InputError(path + ":main.xml:Record3/ListDimension", "point lists are not read (a matrix is needed)");
    const auto matrix = required_child(record3, "MatrixDimension", path, "Record3");
    const std::string mkey = path + ":main.xml:Record3/MatrixDimension/";
    const auto nx =
        parse_dimension(required_child(matrix, "SizeX", path, "Record3/MatrixDimension").child_value(), mkey + "SizeX");
    const auto ny =
        parse_dimension(required_child(matrix, "SizeY", path, "Record3/MatrixDimension").child_value(), mkey + "SizeY");
    const auto nz =
        parse_dimension(required_child(matrix, "SizeZ", path, "Record3/MatrixDimension").child_value(), mkey + "SizeZ");
    if (nz != 1) throw InputError(mkey + "SizeZ", "is " + std::to_string(nz) + "; a surface has 1 layer");
    check_points(nx, ny, mkey + "SizeX");
    const auto link = required_child(record3, "DataLink", path, "Record3");
    const std::string data_name =
        trimmed(required_child(link, "PointDataLink", path, "Record3/DataLink").child_value());
    // X3P lengths are metres by the standard (ISO 5436-2: SI units throughout).
    Topography topography =
        empty_topography(nx, ny, cx.increment, cy.increment, "x3p", path + ":main.xml:Record1/Axes");
    const std::size_t points = nx * ny;
    const auto data = zip_entry(archive.get(), data_name, points * bytes_per_point, points * 8, path);
    std::vector<unsigned char> valid;
    if (const auto valid_link = link.child("ValidPointsLink")) {
        const std::string valid_name = trimmed(valid_link.child_value());
        valid = zip_entry(archive.get(), valid_name, (points + 7) / 8, points, path);
    }
    const bool integer = cz.data_type == "I" || cz.data_type == "L";
    for (std::size_t k = 0; k < points; ++k) {
        const auto i = static_cast<Eigen::Index>(k % nx), j = static_cast<Eigen::Index>(k / nx);  // x fastest
        const unsigned char* bytes = data.data() + k * bytes_per_point;
        double value = 0.0;
        if (cz.data_type == "I")
            value = little_endian<std::int16_t>(bytes);
        else if (cz.data_type == "L")
            value = little_endian<std::int32_t>(bytes);
        else if (cz.data_type == "F")
            value = little_endian<float>(bytes);
        else
            value = little_endian<double>(bytes);
        // valid.bin: one bit per point, least significant bit first, 1 = measured
        if (!valid.empty() && ((valid[k / 8] >> (k % 8)) & 1u) == 0) value = std::numeric_limits<double>::quiet_NaN();
        // integer data are codes: z = offset + increment * code (ISO 5436-2, axis CZ)
        if (integer && !std::isnan(value)) value = cz.offset + cz.increment * value;
        store(topography, i, j, value, path + ":" + data_name);
    }
    return topography;
}

// --- GSF ------------------------------------------------------------------------------------

Topography read_gsf(const std::string& path) {
    static const std::string magic = "Gwyddion Simple Field 1.0\n";
    const auto size = file_size(path);
    auto stream = open_binary(path);
    constexpr std::size_t kMaxHeader = 65536;
    std::string header(static_cast<std::size_t>(std::min<std::uint64_t>(size, kMaxHeader)), '\0');
    stream.read(header.data(), static_cast<std::streamsize>(header.size()));
    if (header.compare(0, magic.size(), magic) != 0)
        throw InputError(at_offset(path, 0), "does not start with 'Gwyddion Simple Field 1.0'");
    const auto end = header.find('\0');
    if (end == std::string::npos) throw InputError(path, "header not terminated by NUL within 65536 bytes");
    const std::size_t data_offset = end + (4 - end % 4);  // 1 to 4 NULs pad the header to 4n bytes
    for (std::size_t k = end; k < data_offset; ++k)
        if (k >= header.size() || header[k] != '\0')
            throw InputError(at_offset(path, k), "header padding is not NUL bytes");
    std::map<std::string, std::string> values;
    std::istringstream lines(header.substr(magic.size(), end - magic.size()));
    std::string line;
    while (std::getline(lines, line)) {
        if (trimmed(line).empty()) continue;
        const auto equals = line.find('=');
        if (equals == std::string::npos) throw InputError(path, "header line '" + trimmed(line) + "' has no '='");
        values[trimmed(line.substr(0, equals))] = trimmed(line.substr(equals + 1));
    }
    const auto value = [&](const std::string& key) {
        const auto found = values.find(key);
        if (found == values.end()) throw InputError(path + ":" + key, "missing from the header");
        return found->second;
    };
    const auto nx = parse_dimension(value("XRes"), path + ":XRes");
    const auto ny = parse_dimension(value("YRes"), path + ":YRes");
    check_points(nx, ny, path + ":XRes");
    const double xy_unit = length_unit_in_metres(value("XYUnits"), path + ":XYUnits");
    const double z_unit = length_unit_in_metres(value("ZUnits"), path + ":ZUnits");
    const double x_real = parse_number(value("XReal"), path + ":XReal") * xy_unit;
    const double y_real = parse_number(value("YReal"), path + ":YReal") * xy_unit;
    const std::uint64_t expected = data_offset + std::uint64_t{4} * nx * ny;
    if (size != expected)
        throw InputError(path, "is " + std::to_string(size) + " bytes; XRes x YRes = " + std::to_string(nx) + " x " +
                                   std::to_string(ny) + " float32 after a " + std::to_string(data_offset) +
                                   "-byte header need " + std::to_string(expected));
    Topography topography = empty_topography(nx, ny, x_real / nx, y_real / ny, "gsf", path + ":XReal");
    const auto data = read_bytes(stream, data_offset, 4 * nx * ny, path);
    for (std::size_t k = 0; k < nx * ny; ++k)  // row by row, x fastest
        store(topography, static_cast<Eigen::Index>(k % nx), static_cast<Eigen::Index>(k / nx),
              little_endian<float>(data.data() + 4 * k) * z_unit, path);
    return topography;
}

// --- DATX (HDF5) -----------------------------------------------------------------------------
namespace {

class H5Handle {
public:
    H5Handle(hid_t id, herr_t (*close)(hid_t)) : id_(id), close_(close) {}
    H5Handle(const H5Handle&) = delete;
    H5Handle& operator=(const H5Handle&) = delete;
    ~H5Handle() {
        if (id_ >= 0) close_(id_);
    }
    hid_t get() const { return id_; }
    bool valid() const { return id_ >= 0; }

private:
    hid_t id_;
    herr_t (*close_)(hid_t);
};

struct Converter {
    std::string category;
    std::string base_unit;
    std::vector<double> parameters;
};

// One member of a compound attribute: read through a memory compound holding only that member
// (HDF5 converts compound types by member name).
std::string string_member(hid_t attribute, hid_t file_type, const char* name, const std::string& where) {
    const int index = H5Tget_member_index(file_type, name);
    if (index < 0) throw InputError(where, std::string("has no member '") + name + "'");
    H5Handle member(H5Tget_member_type(file_type, static_cast<unsigned>(index)), H5Tclose);
    if (H5Tget_class(member.get()) != H5T_STRING) throw InputError(where, std::string(name) + " is not a string");
    H5Handle space(H5Aget_space(attribute), H5Sclose);
    const auto count = H5Sget_simple_extent_npoints(space.get());
    if (count < 1 || count > 1024) throw InputError(where, "holds no element");
    H5Handle string_type(H5Tcopy(member.get()), H5Tclose);
    const bool variable = H5Tis_variable_str(member.get()) > 0;
    const std::size_t element = variable ? sizeof(char*) : H5Tget_size(member.get());
    H5Handle memory(H5Tcreate(H5T_COMPOUND, element), H5Tclose);
    H5Tinsert(memory.get(), name, 0, string_type.get());
    std::vector<unsigned char> buffer(element * static_cast<std::size_t>(count), 0);
    if (H5Aread(attribute, memory.get(), buffer.data()) < 0) throw InputError(where, std::string(name) + " unreadable");
    std::string text;
    if (variable) {
        char* pointer = nullptr;
        std::memcpy(&pointer, buffer.data(), sizeof pointer);
        if (pointer != nullptr) text = pointer;
        H5Dvlen_reclaim(memory.get(), space.get(), H5P_DEFAULT, buffer.data());
    } else {
        text.assign(reinterpret_cast<const char*>(buffer.data()),
                    strnlen(reinterpret_cast<const char*>(buffer.data()), element));
    }
    return trimmed(text);
}

std::vector<double> doubles_member(hid_t attribute, hid_t file_type, const char* name, const std::string& where) {
    const int index = H5Tget_member_index(file_type, name);
    if (index < 0) throw InputError(where, std::string("has no member '") + name + "'");
    H5Handle member(H5Tget_member_type(file_type, static_cast<unsigned>(index)), H5Tclose);
    H5Handle space(H5Aget_space(attribute), H5Sclose);
    const auto count = H5Sget_simple_extent_npoints(space.get());
    if (count < 1 || count > 1024) throw InputError(where, "holds no element");
    std::vector<double> values;
    if (H5Tget_class(member.get()) == H5T_VLEN) {
        H5Handle vlen(H5Tvlen_create(H5T_NATIVE_DOUBLE), H5Tclose);
        H5Handle memory(H5Tcreate(H5T_COMPOUND, sizeof(hvl_t)), H5Tclose);
        H5Tinsert(memory.get(), name, 0, vlen.get());
        std::vector<hvl_t> buffer(static_cast<std::size_t>(count));
        if (H5Aread(attribute, memory.get(), buffer.data()) < 0)
            throw InputError(where, std::string(name) + " unreadable");
        const auto* first = static_cast<const double*>(buffer[0].p);
        if (first != nullptr) values.assign(first, first + std::min<std::size_t>(buffer[0].len, 64));
        H5Dvlen_reclaim(memory.get(), space.get(), H5P_DEFAULT, buffer.data());
    } else if (H5Tget_class(member.get()) == H5T_ARRAY && H5Tget_array_ndims(member.get()) == 1) {
        hsize_t length = 0;
        H5Tget_array_dims2(member.get(), &length);
        if (length == 0 || length > 64) throw InputError(where, std::string(name) + " has a bad length");
        H5Handle array(H5Tarray_create2(H5T_NATIVE_DOUBLE, 1, &length), H5Tclose);
        H5Handle memory(H5Tcreate(H5T_COMPOUND, sizeof(double) * length), H5Tclose);
        H5Tinsert(memory.get(), name, 0, array.get());
        std::vector<double> buffer(static_cast<std::size_t>(length * static_cast<hsize_t>(count)));
        if (H5Aread(attribute, memory.get(), buffer.data()) < 0)
            throw InputError(where, std::string(name) + " unreadable");
        values.assign(buffer.begin(), buffer.begin() + static_cast<std::ptrdiff_t>(length));
    } else {
        throw InputError(where, std::string(name) + " is not a list of numbers");
    }
    return values;
}

Converter read_converter(hid_t dataset, const char* name, const std::string& path) {
    const std::string where = path + ":" + name;
    if (H5Aexists(dataset, name) <= 0) throw InputError(where, "attribute missing");
    H5Handle attribute(H5Aopen(dataset, name, H5P_DEFAULT), H5Aclose);
    H5Handle type(H5Aget_type(attribute.get()), H5Tclose);
    if (!attribute.valid() || H5Tget_class(type.get()) != H5T_COMPOUND)
        throw InputError(where, "is not a compound (Category, BaseUnit, Parameters)");
    return {string_member(attribute.get(), type.get(), "Category", where),
            string_member(attribute.get(), type.get(), "BaseUnit", where),
            doubles_member(attribute.get(), type.get(), "Parameters", where)};
}

double first_number_attribute(hid_t dataset, const char* name, const std::string& path) {
    const std::string where = path + ":" + name;
    if (H5Aexists(dataset, name) <= 0) throw InputError(where, "attribute missing");
    H5Handle attribute(H5Aopen(dataset, name, H5P_DEFAULT), H5Aclose);
    H5Handle type(H5Aget_type(attribute.get()), H5Tclose);
    H5Handle space(H5Aget_space(attribute.get()), H5Sclose);
    const auto count = H5Sget_simple_extent_npoints(space.get());
    const auto type_class = H5Tget_class(type.get());
    if (count < 1 || count > 1024 || (type_class != H5T_FLOAT && type_class != H5T_INTEGER))
        throw InputError(where, "is not a number");
    std::vector<double> values(static_cast<std::size_t>(count));
    if (H5Aread(attribute.get(), H5T_NATIVE_DOUBLE, values.data()) < 0) throw InputError(where, "unreadable");
    return values[0];
}

}  // namespace

Topography read_datx(const std::string& path, const std::string& channel) {
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);  // errors are reported as InputError, not printed
    if (H5Fis_hdf5(path.c_str()) <= 0) throw InputError(path, "not an HDF5 file (a .datx file is HDF5)");
    H5Handle file(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose);
    if (!file.valid()) throw InputError(path, "HDF5 file cannot be opened (truncated or corrupt)");
    if (H5Lexists(file.get(), "/Measurement", H5P_DEFAULT) <= 0)
        throw InputError(path + ":/Measurement", "group missing (not a Zygo .datx file)");
    std::vector<std::string> channels;
    {
        H5Handle group(H5Gopen2(file.get(), "/Measurement", H5P_DEFAULT), H5Gclose);
        H5G_info_t info;
        if (!group.valid() || H5Gget_info(group.get(), &info) < 0)
            throw InputError(path + ":/Measurement", "is not a group");
        for (hsize_t k = 0; k < info.nlinks && k < 256; ++k) {
            char name[256] = {};
            if (H5Lget_name_by_idx(group.get(), ".", H5_INDEX_NAME, H5_ITER_INC, k, name, sizeof name, H5P_DEFAULT) > 0)
                channels.emplace_back(name);
        }
    }
    const std::string selected = channel.empty() ? "Surface" : channel;
    const std::string dataset_path = "/Measurement/" + selected;
    if (std::find(channels.begin(), channels.end(), selected) == channels.end()) {
        std::string list;
        for (const auto& name : channels) list += (list.empty() ? "" : ", ") + name;
        throw InputError(path + ":" + dataset_path, "missing (/Measurement holds: " + list + ")");
    }
    H5Handle dataset(H5Dopen2(file.get(), dataset_path.c_str(), H5P_DEFAULT), H5Dclose);
    if (!dataset.valid()) throw InputError(path + ":" + dataset_path, "is not a dataset");
    H5Handle space(H5Dget_space(dataset.get()), H5Sclose);
    if (H5Sget_simple_extent_ndims(space.get()) != 2)
        throw InputError(path + ":" + dataset_path, "is not a 2-D dataset");
    hsize_t dims[2] = {0, 0};
    H5Sget_simple_extent_dims(space.get(), dims, nullptr);
    if (dims[0] > kMaxTopographyPoints || dims[1] > kMaxTopographyPoints)
        throw InputError(path + ":" + dataset_path,
                         "dimensions exceed the limit of " + std::to_string(kMaxTopographyPoints) + " points");
    // rows along y, columns along x (the X Converter describes the columns)
    const auto ny = static_cast<std::size_t>(dims[0]), nx = static_cast<std::size_t>(dims[1]);
    check_points(nx, ny, path + ":" + dataset_path);
    H5Handle type(H5Dget_type(dataset.get()), H5Tclose);
    const auto type_class = H5Tget_class(type.get());
    if (type_class != H5T_FLOAT && type_class != H5T_INTEGER)
        throw InputError(path + ":" + dataset_path, "is not numeric");
    const std::string where = path + ":" + dataset_path;
    const Converter x = read_converter(dataset.get(), "X Converter", where);
    const Converter y = read_converter(dataset.get(), "Y Converter", where);
    const Converter z = read_converter(dataset.get(), "Z Converter", where);
    for (const auto* converter : {&x, &y}) {
        const char* name = converter == &x ? ":X Converter" : ":Y Converter";
        if (converter->category != "LateralCat")
            throw InputError(where + name, "Category '" + converter->category + "' is not LateralCat");
        if (converter->parameters.size() < 2)
            throw InputError(where + name, "Parameters hold no pixel size (second entry, m)");
    }
    const double z_unit = length_unit_in_metres(z.base_unit, where + ":Z Converter:BaseUnit");
    const double no_data = first_number_attribute(dataset.get(), "No Data", where);
    Topography topography = empty_topography(nx, ny, x.parameters[1], y.parameters[1], "datx", where + ":X Converter");
    topography.channel = selected;
    topography.channels = channels;
    // the data are read in the file's dataset storage (chunked or compressed by HDF5 itself)
    std::vector<double> values(nx * ny);
    if (H5Dread(dataset.get(), H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data()) < 0)
        throw InputError(where, "data cannot be read (truncated or corrupt)");
    for (std::size_t k = 0; k < nx * ny; ++k) {
        const double value = values[k] == no_data ? std::numeric_limits<double>::quiet_NaN() : values[k] * z_unit;
        store(topography, static_cast<Eigen::Index>(k % nx), static_cast<Eigen::Index>(k / nx), value, where);
    }
    return topography;
}

// --- SUR ------------------------------------------------------------------------------------

Topography read_sur(const std::string& path, const std::string& channel) {
    constexpr std::size_t kHeader = 512;
    const auto size = file_size(path);
    auto stream = open_binary(path);
    std::uint64_t offset = 0;
    int objects = 1;
    std::vector<std::string> names;
    for (int object = 0; object < objects; ++object) {
        if (offset + kHeader > size)
            throw InputError(at_offset(path, offset),
                             "file truncated: object " + std::to_string(object) + " needs a 512-byte header");
        const auto header = read_bytes(stream, offset, kHeader, path);
        const std::string signature(reinterpret_cast<const char*>(header.data()), 12);
        if (signature == "DSCOMPRESSED")
            throw InputError(at_offset(path, offset), "compressed Digital Surf data are not read; save uncompressed");
        if (signature != "DIGITAL SURF") throw InputError(at_offset(path, offset), "signature is not 'DIGITAL SURF'");
        const auto field = [&](std::size_t at) { return at_offset(path, offset + at); };
        if (little_endian<std::int16_t>(&header[12]) != 0)
            throw InputError(field(12), "format is not 0 (PC, little endian)");
        if (object == 0) {
            objects = std::max<int>(1, little_endian<std::int16_t>(&header[14]));
            if (objects > 1024) throw InputError(field(14), "declares " + std::to_string(objects) + " objects");
        }
        const std::string name = trimmed(std::string(reinterpret_cast<const char*>(&header[20]),
                                                     strnlen(reinterpret_cast<const char*>(&header[20]), 30)));
        names.push_back(name);
        const int type = little_endian<std::int16_t>(&header[18]);
        const int non_measured = little_endian<std::int16_t>(&header[86]);
        const int bits = little_endian<std::int16_t>(&header[98]);
        const std::int32_t min_point = little_endian<std::int32_t>(&header[100]);
        const std::int32_t nx_signed = little_endian<std::int32_t>(&header[108]);
        const std::int32_t ny_signed = little_endian<std::int32_t>(&header[112]);
        const std::int32_t total = little_endian<std::int32_t>(&header[116]);
        const int comment = little_endian<std::uint16_t>(&header[334]);
        const int private_zone = little_endian<std::uint16_t>(&header[336]);
        if (bits != 16 && bits != 32) throw InputError(field(98), std::to_string(bits) + " bits per point (16 or 32)");
        if (nx_signed <= 0 || ny_signed <= 0)
            throw InputError(field(108), "points per line and lines must be positive");
        const auto nx = static_cast<std::size_t>(nx_signed), ny = static_cast<std::size_t>(ny_signed);
        if (nx > kMaxTopographyPoints / ny)
            throw InputError(field(108), std::to_string(nx) + " x " + std::to_string(ny) +
                                             " points exceed the limit of " + std::to_string(kMaxTopographyPoints));
        if (total != nx_signed * ny_signed)
            throw InputError(field(116), "total points " + std::to_string(total) + " differ from " +
                                             std::to_string(nx) + " x " + std::to_string(ny));
        const std::uint64_t data_offset = offset + kHeader + static_cast<std::uint64_t>(comment + private_zone);
        const std::uint64_t data_bytes = static_cast<std::uint64_t>(nx) * ny * static_cast<std::uint64_t>(bits / 8);
        if (data_offset + data_bytes > size)
            throw InputError(at_offset(path, data_offset),
                             "file truncated: " + std::to_string(data_bytes) + " data bytes declared, " +
                                 std::to_string(size > data_offset ? size - data_offset : 0) + " present");
        const bool wanted = channel.empty() ? object == 0 : (channel == name || channel == std::to_string(object));
        if (wanted) {
            if (type != 2) throw InputError(field(18), "object type " + std::to_string(type) + " is not a surface (2)");
            check_points(nx, ny, field(108));
            const auto unit_text = [&](std::size_t at) {
                return std::string(reinterpret_cast<const char*>(&header[at]),
                                   strnlen(reinterpret_cast<const char*>(&header[at]), 16));
            };
            const double x_unit = length_unit_in_metres(unit_text(180), field(180));
            const double y_unit = length_unit_in_metres(unit_text(196), field(196));
            const double z_unit = length_unit_in_metres(unit_text(212), field(212));
            const double dx = little_endian<float>(&header[120]) * x_unit;
            const double dy = little_endian<float>(&header[124]) * y_unit;
            const double dz = little_endian<float>(&header[128]) * z_unit;
            const double z_offset = little_endian<float>(&header[474]) * z_unit;
            if (!std::isfinite(dz) || dz == 0.0) throw InputError(field(128), "z spacing is zero or not finite");
            Topography topography = empty_topography(nx, ny, dx, dy, "sur", field(120));
            topography.channel = name;
            const auto data = read_bytes(stream, data_offset, static_cast<std::size_t>(data_bytes), path);
            for (std::size_t k = 0; k < nx * ny; ++k) {  // line by line, points of a line along x
                const std::int32_t code = bits == 16 ? little_endian<std::int16_t>(data.data() + 2 * k)
                                                     : little_endian<std::int32_t>(data.data() + 4 * k);
                // non-measured points carry min_point - 2 when the flag at offset 86 is set
                const bool missing =
                    non_measured == 1 && static_cast<std::int64_t>(code) == std::int64_t{min_point} - 2;
                store(topography, static_cast<Eigen::Index>(k % nx), static_cast<Eigen::Index>(k / nx),
                      missing ? std::numeric_limits<double>::quiet_NaN() : code * dz + z_offset, path);
            }
            // the names of all objects, for the error message of a wrong channel and the report
            std::uint64_t next = data_offset + data_bytes;
            for (int later = object + 1; later < objects && next + kHeader <= size; ++later) {
                const auto more = read_bytes(stream, next, kHeader, path);
                names.push_back(trimmed(std::string(reinterpret_cast<const char*>(&more[20]),
                                                    strnlen(reinterpret_cast<const char*>(&more[20]), 30))));
                const auto mx = little_endian<std::int32_t>(&more[108]), my = little_endian<std::int32_t>(&more[112]);
                const int mb = little_endian<std::int16_t>(&more[98]);
                if (mx <= 0 || my <= 0 || (mb != 16 && mb != 32)) break;
                next += kHeader + little_endian<std::uint16_t>(&more[334]) + little_endian<std::uint16_t>(&more[336]) +
                        static_cast<std::uint64_t>(mx) * static_cast<std::uint64_t>(my) * (mb / 8);
            }
            topography.channels = names;
            return topography;
        }
        offset = data_offset + data_bytes;
    }
    std::string list;
    for (std::size_t k = 0; k < names.size(); ++k) list += (k ? ", " : "") + std::to_string(k) + " '" + names[k] + "'";
    throw InputError(path, "no object '" + channel + "' (objects: " + list + ")");
}

// --- GWY (Gwyddion native container) ---------------------------------------------------------
namespace {

// A serialised GWY object: type name, then a uint32 byte count, then components, each a
// NUL-terminated name, a type character and a value (b c: 1 byte; i: int32; q: int64; d:
// double; s: NUL-terminated string; o: object; upper case: a uint32 count then that many).
struct GwyComponent {
    std::string name;
    char type = 0;
    std::uint64_t offset = 0;                  // of the value (arrays: of the first element)
    std::uint64_t count = 0;                   // arrays
    std::string text;                          // s
    std::unique_ptr<struct GwyObject> object;  // o
};
struct GwyObject {
    std::string type;
    std::vector<GwyComponent> components;
    const GwyComponent* find(const std::string& name) const {
        for (const auto& component : components)
            if (component.name == name) return &component;
        return nullptr;
    }
};

class GwyParser {
public:
    GwyParser(const std::vector<unsigned char>& bytes, const std::string& path) : bytes_(bytes), path_(path) {}

    GwyObject object(std::uint64_t& at, int depth) {
        if (depth > 16) throw InputError(at_offset(path_, at), "objects nested deeper than 16");
        GwyObject result;
        result.type = string(at);
        const std::uint64_t size = u32(at);
        if (size > bytes_.size() - at)
            throw InputError(at_offset(path_, at - 4), "object '" + result.type + "' declares " + std::to_string(size) +
                                                           " bytes, " + std::to_string(bytes_.size() - at) + " remain");
        const std::uint64_t end = at + size;
        while (at < end) {
            GwyComponent component;
            component.name = string(at);
            need(at, 1);
            component.type = static_cast<char>(bytes_[at++]);
            const char type = component.type;
            const auto scalar = [&](char t) -> std::uint64_t {
                switch (t) {
                    case 'b':
                    case 'c': return 1;
                    case 'i': return 4;
                    case 'q':
                    case 'd': return 8;
                    default: return 0;
                }
            };
            if (scalar(type) != 0) {
                component.offset = at;
                need(at, scalar(type));
                at += scalar(type);
            } else if (type == 's') {
                component.text = string(at);
            } else if (type == 'o') {
                component.object = std::make_unique<GwyObject>(object(at, depth + 1));
            } else if (scalar(static_cast<char>(type + ('a' - 'A'))) != 0) {
                component.count = u32(at);
                const std::uint64_t element = scalar(static_cast<char>(type + ('a' - 'A')));
                if (component.count > (bytes_.size() - at) / element)
                    throw InputError(at_offset(path_, at - 4), "array '" + component.name + "' of " +
                                                                   std::to_string(component.count) +
                                                                   " elements runs past the end of the file");
                component.offset = at;
                at += component.count * element;
            } else if (type == 'S' || type == 'O') {
                component.count = u32(at);
                for (std::uint64_t k = 0; k < component.count; ++k) {
                    if (type == 'S')
                        string(at);
                    else
                        object(at, depth + 1);
                }
            } else {
                throw InputError(at_offset(path_, at - 1),
                                 std::string("unknown component type '") + type + "' of '" + component.name + "'");
            }
            if (at > end)
                throw InputError(at_offset(path_, at), "component '" + component.name + "' overruns its object");
            result.components.push_back(std::move(component));
        }
        return result;
    }

    template <typename T>
    T value(const GwyComponent& component) const {
        return little_endian<T>(bytes_.data() + component.offset);
    }
    const unsigned char* data(const GwyComponent& component) const { return bytes_.data() + component.offset; }

private:
    void need(std::uint64_t at, std::uint64_t count) const {
        if (count > bytes_.size() || at > bytes_.size() - count)
            throw InputError(at_offset(path_, at), "file truncated");
    }
    std::uint32_t u32(std::uint64_t& at) const {
        need(at, 4);
        const auto value = little_endian<std::uint32_t>(bytes_.data() + at);
        at += 4;
        return value;
    }
    std::string string(std::uint64_t& at) const {
        const auto begin = bytes_.begin() + static_cast<std::ptrdiff_t>(at);
        const auto nul = std::find(begin, bytes_.end(), '\0');
        if (nul == bytes_.end()) throw InputError(at_offset(path_, at), "string not terminated (file truncated)");
        std::string text(begin, nul);
        at += text.size() + 1;
        return text;
    }

    const std::vector<unsigned char>& bytes_;
    const std::string& path_;
};

}  // namespace

Topography read_gwy(const std::string& path, const std::string& channel) {
    const auto size = file_size(path);
    // a field of kMaxTopographyPoints doubles plus room for metadata
    if (size > 8 * kMaxTopographyPoints + (std::uint64_t{64} << 20))
        throw InputError(path, std::to_string(size) + " bytes exceed the limit of a .gwy file of " +
                                   std::to_string(kMaxTopographyPoints) + " points");
    auto stream = open_binary(path);
    const auto bytes = read_bytes(stream, 0, static_cast<std::size_t>(size), path);
    if (size < 4 || std::memcmp(bytes.data(), "GWYP", 4) != 0)
        throw InputError(at_offset(path, 0), "does not start with GWYP (Gwyddion 2 native file)");
    GwyParser parser(bytes, path);
    std::uint64_t at = 4;
    const GwyObject root = parser.object(at, 0);
    if (root.type != "GwyContainer") throw InputError(at_offset(path, 4), "top object is not a GwyContainer");
    // channels: components "/N/data" holding a GwyDataField; their titles "/N/data/title"
    std::vector<std::pair<int, std::string>> found;
    for (const auto& component : root.components) {
        const auto& name = component.name;
        if (name.size() < 7 || name[0] != '/' || name.compare(name.size() - 5, 5, "/data") != 0) continue;
        const std::string number = name.substr(1, name.size() - 6);
        if (number.empty() || number.size() > 6 || number.find_first_not_of("0123456789") != std::string::npos)
            continue;
        if (!component.object || component.object->type != "GwyDataField") continue;
        const auto* title = root.find(name + "/title");
        found.emplace_back(std::stoi(number), title != nullptr && title->type == 's' ? title->text : "");
    }
    if (found.empty()) throw InputError(path, "holds no data channel (/N/data)");
    std::sort(found.begin(), found.end());
    const std::pair<int, std::string>* selected = nullptr;
    for (const auto& candidate : found)
        if (channel.empty() ? &candidate == &found.front()
                            : (channel == candidate.second || channel == std::to_string(candidate.first)))
            selected = selected == nullptr ? &candidate : selected;
    if (selected == nullptr) {
        std::string list;
        for (const auto& [number, title] : found)
            list += (list.empty() ? "" : ", ") + std::to_string(number) + " '" + title + "'";
        throw InputError(path, "no channel '" + channel + "' (channels: " + list + ")");
    }
    const std::string key = "/" + std::to_string(selected->first) + "/data";
    const GwyObject& field = *root.find(key)->object;
    const auto require = [&](const char* name, char type) -> const GwyComponent& {
        const auto* component = field.find(name);
        if (component == nullptr || component->type != type)
            throw InputError(path + ":" + key + "/" + name, std::string("missing or not of type '") + type + "'");
        return *component;
    };
    const auto x_res = parser.value<std::int32_t>(require("xres", 'i'));
    const auto y_res = parser.value<std::int32_t>(require("yres", 'i'));
    if (x_res <= 0 || y_res <= 0) throw InputError(path + ":" + key + "/xres", "dimensions must be positive");
    const auto nx = static_cast<std::size_t>(x_res), ny = static_cast<std::size_t>(y_res);
    check_points(nx, ny, path + ":" + key + "/xres");
    const auto unit = [&](const char* name) {
        const auto& component = require(name, 'o');
        const auto* text = component.object->find("unitstr");
        return length_unit_in_metres(text != nullptr && text->type == 's' ? text->text : "",
                                     path + ":" + key + "/" + name);
    };
    const double xy_unit = unit("si_unit_xy"), z_unit = unit("si_unit_z");
    const double x_real = parser.value<double>(require("xreal", 'd')) * xy_unit;
    const double y_real = parser.value<double>(require("yreal", 'd')) * xy_unit;
    const auto& data = require("data", 'D');
    if (data.count != nx * ny)
        throw InputError(path + ":" + key + "/data", std::to_string(data.count) + " values for xres x yres = " +
                                                         std::to_string(nx) + " x " + std::to_string(ny));
    Topography topography = empty_topography(nx, ny, x_real / nx, y_real / ny, "gwy", path + ":" + key + "/xreal");
    topography.channel = selected->second.empty() ? std::to_string(selected->first) : selected->second;
    for (const auto& [number, title] : found)
        topography.channels.push_back(title.empty() ? std::to_string(number) : title);
    const unsigned char* values = parser.data(data);
    for (std::size_t k = 0; k < nx * ny; ++k)  // row by row, x fastest
        store(topography, static_cast<Eigen::Index>(k % nx), static_cast<Eigen::Index>(k / nx),
              little_endian<double>(values + 8 * k) * z_unit, path);
    return topography;
}

// --- OPD (Wyko / Veeco Vision) -----------------------------------------------------------------

Topography read_opd(const std::string& path, const std::string& channel) {
    // 2 bytes, then a directory of 24-byte entries (name 16, type u16, size u32, flags u16), the
    // first being "Directory" itself (type 1, size = 24 x entries, flags 0xffff); the data of the
    // entries follow the directory in entry order.
    constexpr std::size_t kEntry = 24;
    const auto size = file_size(path);
    auto stream = open_binary(path);
    if (size < 2 + kEntry) throw InputError(path, "file truncated: no directory");
    const auto first = read_bytes(stream, 2, kEntry, path);
    const auto entry_name = [](const unsigned char* bytes) {
        return trimmed(
            std::string(reinterpret_cast<const char*>(bytes), strnlen(reinterpret_cast<const char*>(bytes), 16)));
    };
    if (entry_name(first.data()) != "Directory" || little_endian<std::uint16_t>(&first[16]) != 1 ||
        little_endian<std::uint16_t>(&first[22]) != 0xffff)
        throw InputError(at_offset(path, 2), "no Wyko OPD directory entry");
    const std::uint32_t directory_size = little_endian<std::uint32_t>(&first[18]);
    if (directory_size % kEntry != 0 || directory_size < kEntry || directory_size > size - 2)
        throw InputError(at_offset(path, 20), "directory size " + std::to_string(directory_size) +
                                                  " is not a multiple of 24 within the file");
    const auto directory = read_bytes(stream, 2, directory_size, path);
    struct Block {
        std::string name;
        unsigned type;
        std::uint64_t offset, size;
    };
    std::vector<Block> blocks;
    std::uint64_t offset = 2 + std::uint64_t{directory_size};
    for (std::size_t k = 1; k < directory_size / kEntry; ++k) {
        const unsigned char* entry = directory.data() + k * kEntry;
        Block block{entry_name(entry), little_endian<std::uint16_t>(entry + 16), offset,
                    little_endian<std::uint32_t>(entry + 18)};
        if (block.size > size - offset)
            throw InputError(at_offset(path, 2 + k * kEntry + 18),
                             "item '" + block.name + "' of " + std::to_string(block.size) + " bytes runs past the end");
        offset += block.size;
        if (block.size != 0) blocks.push_back(block);
    }
    const auto find = [&](const std::string& name) -> const Block* {
        for (const auto& block : blocks)
            if (block.name == name) return &block;
        return nullptr;
    };
    // a float (type 7) or, for Mult and Aspect, also a short (type 6)
    const auto number = [&](const std::string& name, bool required, double fallback) {
        const Block* block = find(name);
        if (block == nullptr) {
            if (required) throw InputError(path + ":" + name, "item missing");
            return fallback;
        }
        const auto bytes =
            read_bytes(stream, block->offset, static_cast<std::size_t>(std::min<std::uint64_t>(block->size, 8)), path);
        if (block->type == 7 && block->size == 4) return static_cast<double>(little_endian<float>(bytes.data()));
        if (!required && block->type == 6 && block->size == 2)
            return static_cast<double>(little_endian<std::int16_t>(bytes.data()));
        throw InputError(path + ":" + name, "is not a 4-byte float item");
    };
    static const char* heights[] = {"OPD", "SAMPLE_DATA", "RAW_DATA", "RAW DATA"};
    std::vector<std::string> channels;
    const Block* selected = nullptr;
    for (const auto& block : blocks)
        for (const char* name : heights)
            if (block.name == name && block.type == 3) {
                channels.push_back(block.name);
                if (selected == nullptr && (channel.empty() || channel == block.name)) selected = &block;
            }
    if (selected == nullptr) {
        std::string list;
        for (const auto& name : channels) list += (list.empty() ? "" : ", ") + name;
        throw InputError(path, channel.empty() ? "holds no height array (OPD, SAMPLE_DATA, RAW_DATA)"
                                               : "no height array '" + channel + "' (arrays: " + list + ")");
    }
    const double pixel = number("Pixel_size", true, 0.0) * 1e-3;  // mm
    const double mult = number("Mult", false, 1.0), aspect = number("Aspect", false, 1.0);
    if (!(mult > 0.0)) throw InputError(path + ":Mult", "must be positive");
    const double wavelength = number("Wavelength", true, 0.0) * 1e-9;  // nm
    if (selected->size < 6) throw InputError(at_offset(path, selected->offset), "array header truncated");
    const auto head = read_bytes(stream, selected->offset, 6, path);
    const std::size_t nx = little_endian<std::uint16_t>(&head[0]), ny = little_endian<std::uint16_t>(&head[2]);
    const unsigned element = little_endian<std::uint16_t>(&head[4]);
    if (element != 1 && element != 2 && element != 4)
        throw InputError(at_offset(path, selected->offset + 4),
                         "array element size " + std::to_string(element) + " is not 1, 2 or 4");
    check_points(nx, ny, at_offset(path, selected->offset));
    if (6 + std::uint64_t{nx} * ny * element > selected->size)
        throw InputError(at_offset(path, selected->offset), std::to_string(nx) + " x " + std::to_string(ny) +
                                                                " elements exceed the item of " +
                                                                std::to_string(selected->size) + " bytes");
    Topography topography = empty_topography(nx, ny, pixel, aspect * pixel, "opd", path + ":Pixel_size");
    topography.channel = selected->name;
    topography.channels = channels;
    const auto data = read_bytes(stream, selected->offset + 6, nx * ny * element, path);
    const double scale = wavelength / mult;  // heights in wavelengths / Mult
    for (std::size_t k = 0; k < nx * ny; ++k) {
        // column by column (x outer), each from y = ny - 1 down to 0, as Gwyddion's opdfile.c
        const auto i = static_cast<Eigen::Index>(k / ny), j = static_cast<Eigen::Index>(ny - 1 - k % ny);
        double value = 0.0;
        if (element == 4) {
            const float code = little_endian<float>(data.data() + 4 * k);
            value = code < 1e38f ? code * scale : std::numeric_limits<double>::quiet_NaN();  // 1e38: bad
        } else if (element == 2) {
            const std::uint16_t code = little_endian<std::uint16_t>(data.data() + 2 * k);
            value = code < 32766 ? code * scale : std::numeric_limits<double>::quiet_NaN();  // >= 32766: bad
        } else {
            value = data[k] * scale;
        }
        store(topography, i, j, value, path);
    }
    return topography;
}

// --- PLU (Sensofar PLu, classic binary; not the zip-based PLUx) ---------------------------------

namespace {

// Layout as Gwyddion's modules/file/sensofar.c reads it (little endian): date text 128 bytes @0,
// time u32 @128, comment 256 @132; calibration block @388: yres, xres, N_tall (u32), dy_multip,
// mppx @404, mppy @408 (float32, um per pixel), x_0, y_0, mpp_tall, z_0; measurement block @428:
// type u32 @428 (3 = topography), ..., num_layers u8 @489, version u8 @490 (0 = 2000, 0xf0..0xff =
// 2006..2013), ...; 500 bytes in all. Each layer: rows u32 @500, columns u32 @504, then rows x
// columns float32 heights in um, row by row (columns along x), 1000001 where not measured.
constexpr std::uint64_t kPluHeader = 500;
constexpr std::uint64_t kPluHeights = kPluHeader + 8;
constexpr float kPluNotMeasured = 1000001.0f;

bool plu_version_known(unsigned char version) {
    return version == 0 || version >= 0xf0;
}

}  // namespace

Topography read_plu(const std::string& path) {
    const auto size = file_size(path);
    auto stream = open_binary(path);
    if (size < kPluHeights)
        throw InputError(path, "file truncated: " + std::to_string(size) +
                                   " bytes, a Sensofar PLu header and the data dimensions take 508");
    const auto header = read_bytes(stream, 0, static_cast<std::size_t>(kPluHeights), path);
    const auto field = [&](std::uint64_t at) { return at_offset(path, at); };
    if (!plu_version_known(header[490]))
        throw InputError(field(490), "format version byte " + std::to_string(header[490]) +
                                         " is neither 0 (PLu 2000) nor 240..255 (PLu 2006 and later)");
    const std::uint32_t type = little_endian<std::uint32_t>(&header[428]);
    if (type != 3)
        throw InputError(field(428), "measurement type " + std::to_string(type) +
                                         " is not a topography (3); images, profiles and thickness maps are not read");
    if (header[489] == 0) throw InputError(field(489), "the file holds no data layer");
    const std::size_t ny = little_endian<std::uint32_t>(&header[500]);
    const std::size_t nx = little_endian<std::uint32_t>(&header[504]);
    check_points(nx, ny, field(500));
    const std::uint64_t data_bytes = std::uint64_t{nx} * ny * 4;
    if (data_bytes > size - kPluHeights)
        throw InputError(field(kPluHeights), "file truncated: " + std::to_string(ny) + " rows x " + std::to_string(nx) +
                                                 " columns need " + std::to_string(data_bytes) + " bytes of heights, " +
                                                 std::to_string(size - kPluHeights) + " present");
    // the sign of the pixel size is ignored, as Gwyddion does; zero is an error
    const double dx = std::abs(static_cast<double>(little_endian<float>(&header[404]))) * 1e-6;  // um
    const double dy = std::abs(static_cast<double>(little_endian<float>(&header[408]))) * 1e-6;
    Topography topography = empty_topography(nx, ny, dx, dy, "plu", field(404));
    const auto data = read_bytes(stream, kPluHeights, static_cast<std::size_t>(data_bytes), path);
    for (std::size_t k = 0; k < nx * ny; ++k) {  // row by row, the points of a row along x
        const float code = little_endian<float>(data.data() + 4 * k);
        store(topography, static_cast<Eigen::Index>(k % nx), static_cast<Eigen::Index>(k / nx),
              code == kPluNotMeasured ? std::numeric_limits<double>::quiet_NaN() : static_cast<double>(code) * 1e-6,
              path);
    }
    return topography;
}

// --- detection and dispatch ------------------------------------------------------------------

namespace {

// A Sensofar PLu file has no magic bytes: the extension .plu (any case), a known version byte and
// data dimensions that fit the file length.
bool plu_plausible(const std::string& path) {
    std::string extension = std::filesystem::path(path).extension().string();
    std::transform(extension.begin(), extension.end(), extension.begin(),
                   [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    if (extension != ".plu") return false;
    std::error_code error;
    const auto size = std::filesystem::file_size(path, error);
    if (error || size < kPluHeights) return false;
    std::ifstream stream(path, std::ios::binary);
    unsigned char header[kPluHeights];
    if (!stream.read(reinterpret_cast<char*>(header), sizeof header)) return false;
    const std::uint64_t ny = little_endian<std::uint32_t>(&header[500]);
    const std::uint64_t nx = little_endian<std::uint32_t>(&header[504]);
    return plu_version_known(header[490]) && nx > 0 && ny > 0 && nx * ny * 4 <= size - kPluHeights;
}

}  // namespace

std::string detect_topography_format(const std::string& path) {
    std::ifstream stream(path, std::ios::binary);
    if (!stream) return "";  // the reader chosen by extension reports it
    char head[32] = {};
    stream.read(head, sizeof head);
    const std::string start(head, static_cast<std::size_t>(stream.gcount()));
    const auto starts = [&](const std::string& magic) { return start.compare(0, magic.size(), magic) == 0; };
    if (starts("PK\x03\x04")) {
        int error = 0;
        zip_t* archive = zip_open(path.c_str(), ZIP_RDONLY, &error);
        if (archive != nullptr) {
            const bool x3p = zip_name_locate(archive, "main.xml", 0) >= 0;
            zip_discard(archive);
            if (x3p) return "x3p";
        }
        return "";
    }
    if (starts("Gwyddion Simple Field")) return "gsf";
    if (starts("\x89HDF\r\n\x1a\n")) return "datx";
    if (starts("DIGITAL SURF") || starts("DSCOMPRESSED")) return "sur";
    if (starts("GWYP")) return "gwy";
    if (starts(std::string("\x01\x00"
                           "Directory",
                           11)))
        return "opd";
    if (starts("\x93NUMPY")) return "npy";
    return plu_plausible(path) ? "plu" : "";
}

Topography read_topography(const std::string& path, const std::string& format, const std::string& channel) {
    if (format != "datx" && format != "sur" && format != "gwy" && format != "opd" && !channel.empty())
        throw InputError(path, "a " + format + " file holds one channel; channel '" + channel + "' cannot be chosen");
    if (format == "x3p") return read_x3p(path);
    if (format == "gsf") return read_gsf(path);
    if (format == "datx") return read_datx(path, channel);
    if (format == "sur") return read_sur(path, channel);
    if (format == "gwy") return read_gwy(path, channel);
    if (format == "opd") return read_opd(path, channel);
    if (format == "plu") return read_plu(path);
    throw InputError(path, "format '" + format + "' is not a topography format");
}

double length_unit_in_metres(const std::string& unit_text, const std::string& where) {
    const std::string unit = trimmed(unit_text);
    static const std::pair<const char*, double> units[] = {{"m", 1.0},
                                                           {"mm", 1e-3},
                                                           {"um", 1e-6},
                                                           {"\xC2\xB5m", 1e-6},
                                                           {"\xCE\xBCm", 1e-6},
                                                           {"\xB5m", 1e-6},
                                                           {"nm", 1e-9},
                                                           {"pm", 1e-12},
                                                           {"A", 1e-10},
                                                           {"\xC3\x85", 1e-10},
                                                           {"\xC5", 1e-10},
                                                           {"Meters", 1.0},
                                                           {"MilliMeters", 1e-3},
                                                           {"MicroMeters", 1e-6},
                                                           {"NanoMeters", 1e-9},
                                                           {"PicoMeters", 1e-12},
                                                           {"Angstroms", 1e-10}};
    for (const auto& [name, metres] : units)
        if (unit == name) return metres;
    throw InputError(where, "unknown length unit '" + unit + "' (m, mm, um, nm, pm, A; datx: Meters ... NanoMeters)");
}

}  // namespace tribosim::numerics
