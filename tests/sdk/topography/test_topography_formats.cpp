// Requirements (plugins/surface/measured/README.md, "Formats"): X3P, GSF, Zygo .datx, Digital
// Surf .sur, Gwyddion .gwy, Wyko .opd and Sensofar .plu files written by another program
// (write_topography_files.py: Python zipfile/xml.etree, h5py, struct, by the published layouts)
// are read with the same heights (m), pixel sizes (m) and missing points, value by value; `auto`
// detection recognises each by its first bytes (.plu, which has none, by its extension and a
// header that fits the file); damaged files are InputErrors naming the file and the key or byte
// offset.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>

#include "tribosim/errors.hpp"
#include "tribosim/numerics/npy.hpp"
#include "tribosim/numerics/topography_formats.hpp"

using namespace tribosim;
using namespace tribosim::numerics;
namespace fs = std::filesystem;

namespace {

const fs::path kFiles = TRIBOSIM_TOPOGRAPHY_FILES;

std::string file(const std::string& name) {
    return (kFiles / name).string();
}

std::vector<char> bytes_of(const std::string& path) {
    std::ifstream stream(path, std::ios::binary);
    return {std::istreambuf_iterator<char>(stream), std::istreambuf_iterator<char>()};
}

std::string write_bytes(const std::string& name, const std::vector<char>& bytes) {
    const auto path = (fs::temp_directory_path() / ("tribosim_topography_" + std::to_string(::getpid()) + "_" + name));
    std::ofstream(path, std::ios::binary).write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    return path.string();
}

template <typename T>
void poke(std::vector<char>& bytes, std::size_t offset, T value) {
    std::memcpy(bytes.data() + offset, &value, sizeof value);
}

// The InputError message of reading `path` as `format`.
std::string read_error(const std::string& path, const std::string& format, const std::string& channel = "") {
    try {
        read_topography(path, format, channel);
    } catch (const InputError& error) {
        return error.what();
    }
    FAIL("no InputError for " << path);
    return "";
}

void compare_with_expected(const Topography& topography, const std::string& expected_name) {
    const Field expected = read_npy_field(file(expected_name + ".expected.npy"));
    double dx = 0.0, dy = 0.0;
    std::ifstream(file(expected_name + ".pixel")) >> dx >> dy;
    CHECK(topography.dx == dx);
    CHECK(topography.dy == dy);
    REQUIRE(topography.height.rows() == expected.rows());
    REQUIRE(topography.height.cols() == expected.cols());
    std::size_t mismatched = 0, missing = 0;
    for (Eigen::Index i = 0; i < expected.rows(); ++i)
        for (Eigen::Index j = 0; j < expected.cols(); ++j) {
            const bool expected_missing = std::isnan(expected(i, j));
            missing += expected_missing;
            if (topography.missing(i, j) != expected_missing ||
                (!expected_missing && topography.height(i, j) != expected(i, j)))
                ++mismatched;
            if (expected_missing) CHECK(std::isnan(topography.height(i, j)));
        }
    CHECK(mismatched == 0);
    CHECK(topography.missing_count() == missing);
}

}  // namespace

TEST_CASE("files written by Python read value by value, with units, pixel and missing points", "[topography]") {
    struct Case {
        const char* file;
        const char* format;
        const char* channel;
        const char* expected;
        std::size_t missing;
    };
    const Case cases[] = {
        {"double.x3p", "x3p", "", "double.x3p", 2},  // NaN in float64 data
        {"single.x3p", "x3p", "", "single.x3p", 0},  // valid.bin mask (count checked below)
        {"int16.x3p", "x3p", "", "int16.x3p", 0},    // z = offset + increment * code
        {"int32.x3p", "x3p", "", "int32.x3p", 0},
        {"field.gsf", "gsf", "", "field.gsf", 2},   // ZUnits um, XReal / XRes
        {"zygo.datx", "datx", "", "zygo.datx", 2},  // No Data, NanoMeters
        {"zygo.datx", "datx", "Intensity", "zygo_intensity.datx", 0},
        {"layers.sur", "sur", "", "layers.sur", 0},                     // 32-bit, latin-1 µm, comment + private zones
        {"layers.sur", "sur", "ROUGHNESS", "layers_roughness.sur", 0},  // 16-bit, min_point - 2
        {"layers.sur", "sur", "1", "layers_roughness.sur", 0},
        {"container.gwy", "gwy", "", "container.gwy", 1},             // /0/data, NaN
        {"container.gwy", "gwy", "Phase", "container_phase.gwy", 0},  // by title
        {"container.gwy", "gwy", "3", "container_phase.gwy", 0},      // by number
        {"wyko.opd", "opd", "", "wyko.opd", 2},                       // float, 1e38 bad, Mult short
        {"wyko.opd", "opd", "RAW_DATA", "wyko.opd", 2},
        {"sensofar.plu", "plu", "", "sensofar.plu", 3},            // 1000001 not measured, 2011B
        {"SENSOFAR_2000.PLU", "plu", "", "SENSOFAR_2000.PLU", 1},  // version 0, mppx < 0
    };
    for (const auto& c : cases) {
        INFO(c.file << " channel '" << c.channel << "'");
        CHECK(detect_topography_format(file(c.file)) == c.format);
        const Topography topography = read_topography(file(c.file), c.format, c.channel);
        CHECK(topography.format == c.format);
        compare_with_expected(topography, c.expected);
        if (c.missing != 0) CHECK(topography.missing_count() == c.missing);
    }
    // the masks were drawn with probabilities 0.05, 0.1, 0.1, 0.08: some points are missing
    CHECK(read_x3p(file("single.x3p")).missing_count() > 10);
    CHECK(read_sur(file("layers.sur"), "ROUGHNESS").missing_count() > 10);
    const auto datx = read_datx(file("zygo.datx"));
    CHECK(datx.channel == "Surface");
    CHECK(datx.channels == std::vector<std::string>{"Intensity", "Surface"});
    CHECK(read_sur(file("layers.sur")).channels == std::vector<std::string>{"HEIGHT", "ROUGHNESS"});
}

TEST_CASE("content, not the extension, decides the format", "[topography]") {
    const auto renamed = write_bytes("surface.txt", bytes_of(file("layers.sur")));
    CHECK(detect_topography_format(renamed) == "sur");
    CHECK(detect_topography_format(write_bytes("s.dat", bytes_of(file("double.x3p")))) == "x3p");
    CHECK(detect_topography_format(write_bytes("s.bin", bytes_of(file("zygo.datx")))) == "datx");
    CHECK(detect_topography_format(write_bytes("plain.txt", {'1', ' ', '2', '\n'})) == "");
    CHECK(detect_topography_format(write_bytes("g.bin", bytes_of(file("container.gwy")))) == "gwy");
    // PLu has no magic bytes: the extension, then the header must fit the file
    CHECK(detect_topography_format(write_bytes("p.bin", bytes_of(file("sensofar.plu")))) == "");
    CHECK(detect_topography_format(write_bytes("copy.Plu", bytes_of(file("sensofar.plu")))) == "plu");
    CHECK(detect_topography_format(write_bytes("text.plu", {'1', ' ', '2', '\n'})) == "");
    auto plu = bytes_of(file("sensofar.plu"));
    plu.resize(plu.size() - 20);  // 12 bytes short of the heights
    CHECK(detect_topography_format(write_bytes("short.plu", plu)) == "");
}

TEST_CASE("damaged files are InputErrors with the file and the key or offset", "[topography]") {
    using Catch::Contains;
    SECTION("sur") {
        const auto good = bytes_of(file("layers.sur"));
        auto bytes = good;
        poke<std::int32_t>(bytes, 108, 1 << 20);  // points per line
        poke<std::int32_t>(bytes, 112, 1 << 20);  // lines: 2^40 points, refused before allocation
        CHECK_THAT(read_error(write_bytes("huge.sur", bytes), "sur"),
                   Contains("huge.sur@108") && Contains("exceed the limit"));
        bytes = good;
        bytes.resize(3000);
        CHECK_THAT(read_error(write_bytes("cut.sur", bytes), "sur"), Contains("cut.sur@528") && Contains("truncated"));
        bytes = good;
        poke<std::uint16_t>(bytes, 334, 60000);  // comment zone beyond the end
        CHECK_THAT(read_error(write_bytes("comment.sur", bytes), "sur"), Contains("truncated"));
        bytes = good;
        std::memcpy(bytes.data(), "DIGITAL SURX", 12);
        CHECK_THAT(read_error(write_bytes("magic.sur", bytes), "sur"),
                   Contains("magic.sur@0") && Contains("signature"));
        bytes = good;
        std::memcpy(bytes.data() + 212, "furlong\0", 8);
        CHECK_THAT(read_error(write_bytes("unit.sur", bytes), "sur"),
                   Contains("unit.sur@212") && Contains("unknown length unit 'furlong'"));
        bytes = good;
        poke<std::int16_t>(bytes, 98, 12);
        CHECK_THAT(read_error(write_bytes("bits.sur", bytes), "sur"), Contains("bits.sur@98"));
        CHECK_THAT(read_error(file("layers.sur"), "sur", "PHASE"),
                   Contains("no object 'PHASE'") && Contains("1 'ROUGHNESS'"));
    }
    SECTION("gsf") {
        auto bytes = bytes_of(file("field.gsf"));
        bytes.pop_back();
        CHECK_THAT(read_error(write_bytes("short.gsf", bytes), "gsf"),
                   Contains("short.gsf") && Contains("bytes; XRes x YRes"));
        std::string text(bytes.begin(), bytes.end());
        text.replace(text.find("XRes = 40"), 9, "XRes = 99999999999");
        CHECK_THAT(read_error(write_bytes("lying.gsf", {text.begin(), text.end()}), "gsf"), Contains("lying.gsf:XRes"));
        text = std::string(bytes.begin(), bytes.end());
        text.replace(text.find("ZUnits = um"), 11, "ZUnits = V ");
        CHECK_THAT(read_error(write_bytes("volt.gsf", {text.begin(), text.end()}), "gsf"),
                   Contains("volt.gsf:ZUnits") && Contains("unknown length unit 'V'"));
    }
    SECTION("x3p") {
        auto bytes = bytes_of(file("double.x3p"));
        bytes.resize(bytes.size() / 2);
        CHECK_THAT(read_error(write_bytes("cut.x3p", bytes), "x3p"), Contains("cut.x3p") && Contains("zip"));
        CHECK_THAT(read_error(write_bytes("nozip.x3p", {'P', 'K', 3, 4, 0}), "x3p"), Contains("nozip.x3p"));
    }
    SECTION("gwy") {
        const auto good = bytes_of(file("container.gwy"));
        auto bytes = good;
        bytes.resize(bytes.size() - 100);
        CHECK_THAT(read_error(write_bytes("cut.gwy", bytes), "gwy"), Contains("cut.gwy@") && Contains("remain"));
        bytes = good;
        poke<std::uint32_t>(bytes, 4 + 13, 0xFFFFFFF0u);  // the container's byte count
        CHECK_THAT(read_error(write_bytes("size.gwy", bytes), "gwy"), Contains("size.gwy@17") && Contains("declares"));
        bytes = good;
        const std::string text(good.begin(), good.end());
        const auto xres = text.find("xres");
        poke<std::int32_t>(bytes, xres + 6, 1 << 30);  // xres: 2^30 x 30 points
        CHECK_THAT(read_error(write_bytes("huge.gwy", bytes), "gwy"),
                   Contains("huge.gwy:/0/data/xres") && Contains("exceed the limit"));
        bytes = good;
        const auto unit = text.find("unitstr");
        bytes[unit + 9] = 'V';  // "m" -> "V" in si_unit_xy
        CHECK_THAT(read_error(write_bytes("volt.gwy", bytes), "gwy"),
                   Contains("volt.gwy:/0/data/si_unit_xy") && Contains("unknown length unit 'V'"));
        bytes = good;
        bytes[3] = 'O';
        CHECK_THAT(read_error(write_bytes("old.gwy", bytes), "gwy"), Contains("old.gwy@0") && Contains("GWYP"));
        CHECK_THAT(read_error(file("container.gwy"), "gwy", "Amplitude"),
                   Contains("no channel 'Amplitude'") && Contains("3 'Phase'"));
    }
    SECTION("opd") {
        const auto good = bytes_of(file("wyko.opd"));
        auto bytes = good;
        bytes.resize(bytes.size() - 10);
        CHECK_THAT(read_error(write_bytes("cut.opd", bytes), "opd"),
                   Contains("cut.opd@") && Contains("runs past the end"));
        bytes = good;
        poke<std::uint32_t>(bytes, 2 + 18, 0xFFFFFF00u);  // directory size
        CHECK_THAT(read_error(write_bytes("dir.opd", bytes), "opd"), Contains("dir.opd@20"));
        bytes = good;
        std::memcpy(bytes.data() + 2, "Catalogue", 9);
        CHECK_THAT(read_error(write_bytes("magic.opd", bytes), "opd"),
                   Contains("magic.opd@2") && Contains("no Wyko OPD directory"));
        CHECK_THAT(read_error(file("wyko.opd"), "opd", "Intensity"),
                   Contains("no height array 'Intensity'") && Contains("RAW_DATA"));
        bytes = good;
        const std::string text(good.begin(), good.end());
        poke<std::uint16_t>(bytes, text.find("Wavelength") + 16, 6);  // Wavelength declared a short
        CHECK_THAT(read_error(write_bytes("wave.opd", bytes), "opd"),
                   Contains("wave.opd:Wavelength") && Contains("float"));
    }
    SECTION("plu") {
        const auto good = bytes_of(file("sensofar.plu"));
        auto bytes = good;
        bytes.resize(good.size() - 20);  // the 8-byte trailer and 3 heights gone
        CHECK_THAT(read_error(write_bytes("cut.plu", bytes), "plu"),
                   Contains("cut.plu@508") && Contains("truncated") && Contains("4800 bytes of heights, 4788"));
        bytes.resize(300);
        CHECK_THAT(read_error(write_bytes("head.plu", bytes), "plu"), Contains("head.plu") && Contains("508"));
        bytes = good;
        poke<std::uint32_t>(bytes, 500, 31);  // rows: one more than the file holds
        CHECK_THAT(read_error(write_bytes("lying.plu", bytes), "plu"),
                   Contains("lying.plu@508") && Contains("31 rows x 40 columns need 4960"));
        bytes = good;
        poke<std::uint32_t>(bytes, 500, 1u << 20);
        poke<std::uint32_t>(bytes, 504, 1u << 20);  // 2^40 points, refused before allocation
        CHECK_THAT(read_error(write_bytes("huge.plu", bytes), "plu"),
                   Contains("huge.plu@500") && Contains("exceed the limit"));
        bytes = good;
        poke<std::uint32_t>(bytes, 504, 0);
        CHECK_THAT(read_error(write_bytes("zero.plu", bytes), "plu"), Contains("zero.plu@500") && Contains("is 0"));
        bytes = good;
        poke<std::uint32_t>(bytes, 428, 1);  // a profile
        CHECK_THAT(read_error(write_bytes("profile.plu", bytes), "plu"),
                   Contains("profile.plu@428") && Contains("not a topography"));
        bytes = good;
        bytes[490] = 7;
        CHECK_THAT(read_error(write_bytes("version.plu", bytes), "plu"), Contains("version.plu@490"));
        bytes = good;
        bytes[489] = 0;
        CHECK_THAT(read_error(write_bytes("layers.plu", bytes), "plu"),
                   Contains("layers.plu@489") && Contains("no data layer"));
        bytes = good;
        poke<float>(bytes, 408, 0.0f);  // mppy
        CHECK_THAT(read_error(write_bytes("pixel.plu", bytes), "plu"),
                   Contains("pixel.plu@404") && Contains("not positive"));
        bytes = good;
        poke<float>(bytes, 508 + 4 * 7, INFINITY);
        CHECK_THAT(read_error(write_bytes("inf.plu", bytes), "plu"), Contains("inf.plu") && Contains("infinite"));
    }
    SECTION("datx") {
        auto bytes = bytes_of(file("zygo.datx"));
        bytes.resize(bytes.size() / 2);
        CHECK_THAT(read_error(write_bytes("cut.datx", bytes), "datx"), Contains("cut.datx"));
        CHECK_THAT(read_error(file("zygo.datx"), "datx", "Phase"),
                   Contains("/Measurement/Phase") && Contains("Intensity, Surface"));
    }
}
