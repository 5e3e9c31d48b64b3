// Requirements (README "Validation"): measured surfaces import from a text matrix (whitespace
// or CSV), x-y-z columns and .npy (float64/float32, C/Fortran order) and round-trip exactly
// (float32: to its rounding); levelling removes a least-squares plane; moving-average
// resampling averages the covered pixels (1 um -> 2 um as in Papers C, D); every malformed
// file is an InputError naming the file and line (and column).
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <sstream>

#include "tribosim/numerics/npy.hpp"
#include "tribosim/numerics/random_surface.hpp"
#include "tribosim/numerics/surface_processing.hpp"
#include "tribosim/testing.hpp"

using namespace tribosim;
using namespace tribosim::testing;
namespace fs = std::filesystem;

namespace {

fs::path scratch_dir() {
    static const fs::path dir = [] {
        fs::path path = fs::temp_directory_path() / ("tribosim_measured_" + std::to_string(::getpid()));
        fs::create_directories(path);
        return path;
    }();
    return dir;
}

std::string write_text(const std::string& name, const std::string& content) {
    const auto path = (scratch_dir() / name).string();
    std::ofstream(path) << content;
    return path;
}

Field rough_field(int nx, int ny, double spacing, std::uint64_t seed) {
    numerics::RandomSurfaceSpec spec;
    spec.rq = 0.3e-6;
    spec.correlation_length_x = spec.correlation_length_y = 5 * spacing;
    spec.seed = seed;
    return numerics::random_surface(Grid{nx, ny, spacing, spacing, Boundary::periodic}, spec);
}

std::string matrix_text(const Field& field, double unit, const char* separator) {
    std::string text;
    char buffer[64];
    for (Eigen::Index i = 0; i < field.rows(); ++i) {
        for (Eigen::Index j = 0; j < field.cols(); ++j) {
            std::snprintf(buffer, sizeof buffer, "%.17g", field(i, j) / unit);
            text += (j ? separator : "") + std::string(buffer);
        }
        text += "\n";
    }
    return text;
}

Field import(const Scene& scene, std::map<std::string, ParamValue> values, TestContext* out = nullptr) {
    values.emplace("body", std::string("upper"));
    auto node = configured_plugin<SurfaceModel>(values, scene);
    TestContext context(scene);
    node->run(context);
    if (out != nullptr) *out = context;
    return context.field("height.upper");
}

// The InputError of importing `path` with `values`.
InputError import_error(const Scene& scene, std::map<std::string, ParamValue> values) {
    try {
        import(scene, values);
    } catch (const InputError& error) {
        return error;
    }
    FAIL("no InputError");
    return InputError("", "");
}

bool identical(const Field& a, const Field& b) {
    return a.rows() == b.rows() && a.cols() == b.cols() &&
           std::memcmp(a.data(), b.data(), sizeof(double) * a.size()) == 0;
}

// An .npy file written byte by byte (version `major`, any dtype/order) for reader tests.
std::string write_raw_npy(const std::string& name, int major, const std::string& descr, bool fortran, int rows,
                          int cols, const std::vector<char>& payload) {
    std::string header = "{'descr': '" + descr + "', 'fortran_order': " + (fortran ? "True" : "False") +
                         ", 'shape': (" + std::to_string(rows) + ", " + std::to_string(cols) + "), }";
    const std::size_t prefix = major == 1 ? 10 : 12;
    header.append((64 - (prefix + header.size() + 1) % 64) % 64, ' ');
    header.push_back('\n');
    const auto path = (scratch_dir() / name).string();
    std::ofstream file(path, std::ios::binary);
    file.write("\x93NUMPY", 6);
    file.put(static_cast<char>(major));
    file.put(0);
    const auto length = static_cast<std::uint32_t>(header.size());
    file.put(static_cast<char>(length & 0xff));
    file.put(static_cast<char>((length >> 8) & 0xff));
    if (major != 1) {
        file.put(static_cast<char>((length >> 16) & 0xff));
        file.put(static_cast<char>((length >> 24) & 0xff));
    }
    file << header;
    file.write(payload.data(), static_cast<std::streamsize>(payload.size()));
    return path;
}

}  // namespace

TEST_CASE("import round trips: whitespace matrix, CSV, x-y-z, npy") {
    const double spacing = 2e-6;
    const Scene scene = make_scene(24, 20, spacing, Boundary::non_periodic, steel(), steel());
    const Field original = rough_field(24, 20, spacing, 5);
    const std::map<std::string, ParamValue> exact{{"levelling", std::string("none")},
                                                  {"pixel_size", std::vector<double>{spacing}}};

    SECTION("whitespace matrix in metres, exact") {
        auto values = exact;
        values["file"] = write_text("plain.txt", "# exported heights\n\n" + matrix_text(original, 1.0, " \t"));
        REQUIRE(identical(import(scene, values), original));
    }
    SECTION("CSV in um, rows along y, within the two roundings of the unit scale (2 ulp)") {
        auto values = exact;
        values["file"] = write_text("heights.csv", matrix_text(Field(original.transpose()), 1e-6, ","));
        values["height_unit"] = 1e-6;
        values["rows_along"] = std::string("y");
        REQUIRE(((import(scene, values) - original).abs() <= 4.5e-16 * original.abs()).all());
    }
    SECTION("x-y-z columns in um, shuffled order, pixel from the coordinates") {
        std::string text = "x y z\n";
        char buffer[128];
        for (int j = 19; j >= 0; --j)
            for (int i = 0; i < 24; ++i) {
                std::snprintf(buffer, sizeof buffer, "%.17g %.17g %.17g\n", 100.0 + i * 2.0, -7.0 + j * 2.0,
                              original(i, j) / 1e-6);
                text += buffer;
            }
        std::map<std::string, ParamValue> values{{"levelling", std::string("none")},
                                                 {"height_unit", 1e-6},
                                                 {"lateral_unit", 1e-6},
                                                 {"skip_lines", 1LL},
                                                 {"file", write_text("points.xyz", text)}};
        REQUIRE(((import(scene, values) - original).abs() <= 4.5e-16 * original.abs()).all());
    }
    SECTION("npy float64 written by the sdk writer, exact") {
        const auto path = (scratch_dir() / "field.npy").string();
        numerics::write_npy(path, original);
        auto values = exact;
        values["file"] = path;
        REQUIRE(identical(import(scene, values), original));
        const auto array = numerics::read_npy(path);
        REQUIRE(array.shape == std::vector<std::size_t>{24, 20});
        REQUIRE_FALSE(array.single_precision);
        // header padded so that the data start on a 64-byte boundary
        REQUIRE((fs::file_size(path) - 24 * 20 * 8) % 64 == 0);
    }
    SECTION("npy float32, Fortran order, format 2.0: within float32 rounding") {
        std::vector<char> payload;
        for (int j = 0; j < 20; ++j)
            for (int i = 0; i < 24; ++i) {  // column-major
                const float value = static_cast<float>(original(i, j) / 1e-6);
                const char* bytes = reinterpret_cast<const char*>(&value);
                payload.insert(payload.end(), bytes, bytes + 4);
            }
        auto values = exact;
        values["file"] = write_raw_npy("fortran.npy", 2, "<f4", true, 24, 20, payload);
        values["height_unit"] = 1e-6;
        const Field imported = import(scene, values);
        REQUIRE(((imported - original).abs() <= 6e-8 * original.abs() + 1e-22).all());
        REQUIRE(((imported - original).abs() > 0).any());  // it really went through float32
    }
}

TEST_CASE("npy writer: 3-D volume and the reader's errors") {
    VolumeField volume;
    volume.depths = {1e-6, 2e-6};
    volume.layers = {Field::Constant(3, 2, 1.5), Field::Constant(3, 2, -2.5)};
    const auto path = (scratch_dir() / "volume.npy").string();
    numerics::write_npy(path, volume);
    const auto array = numerics::read_npy(path);
    REQUIRE(array.shape == std::vector<std::size_t>{2, 3, 2});
    REQUIRE(array.values[5] == 1.5);
    REQUIRE(array.values[6] == -2.5);
    REQUIRE_THROWS_WITH(numerics::read_npy_field(path), Catch::Contains("2-D"));

    const auto bad_magic = write_text("bad.npy", "NUMPY not really");
    REQUIRE_THROWS_WITH(numerics::read_npy(bad_magic), Catch::Contains("bad.npy") && Catch::Contains("magic"));
    const auto truncated = write_raw_npy("short.npy", 1, "<f8", false, 4, 4, std::vector<char>(8 * 10, 0));
    REQUIRE_THROWS_WITH(numerics::read_npy(truncated), Catch::Contains("truncated") && Catch::Contains("16"));
    const auto integers = write_raw_npy("int.npy", 1, "<i8", false, 2, 2, std::vector<char>(32, 0));
    REQUIRE_THROWS_WITH(numerics::read_npy(integers), Catch::Contains("'<i8'"));
    const auto big_endian = write_raw_npy("big.npy", 1, ">f8", false, 2, 2, std::vector<char>(32, 0));
    REQUIRE_THROWS_WITH(numerics::read_npy(big_endian), Catch::Contains("big-endian"));
    // NaN in an npy surface names the element
    std::vector<char> payload(32, 0);
    const double nan = NAN;
    std::memcpy(payload.data() + 8 * 3, &nan, 8);
    const Scene scene = make_scene(2, 2, 1e-6, Boundary::non_periodic, steel(), steel());
    const auto with_nan = write_raw_npy("nan.npy", 1, "<f8", false, 2, 2, payload);
    const auto error = import_error(scene, {{"file", with_nan}, {"pixel_size", std::vector<double>{1e-6}}});
    REQUIRE(error.where() == with_nan);
    REQUIRE_THAT(error.message(), Catch::Contains("(1, 1)"));
}

TEST_CASE("bad text files give file:line (and column)") {
    const Scene scene = make_scene(2, 2, 1e-6, Boundary::non_periodic, steel(), steel());
    const std::map<std::string, ParamValue> base{{"pixel_size", std::vector<double>{1e-6}}};
    auto error_of = [&](const std::string& name, const std::string& content) {
        auto values = base;
        values["file"] = write_text(name, content);
        return import_error(scene, values);
    };
    auto path = [](const std::string& name) { return (scratch_dir() / name).string(); };

    auto error = error_of("nan.txt", "1 2 3\n4 5 6\n7 NaN 9\n");
    REQUIRE(error.where() == path("nan.txt") + ":3:3");
    REQUIRE_THAT(error.message(), Catch::Contains("not finite"));

    error = error_of("ragged.csv", "1,2,3\n4,5,6\n# comment\n7,8\n");
    REQUIRE(error.where() == path("ragged.csv") + ":4");
    REQUIRE_THAT(error.message(), Catch::Contains("2 values, expected 3") && Catch::Contains("line 1"));

    error = error_of("word.txt", "1 2 3\n4 5 x6\n");
    REQUIRE(error.where() == path("word.txt") + ":2:5");
    REQUIRE_THAT(error.message(), Catch::Contains("'x6' is not a number"));

    error = error_of("empty_cell.csv", "1,2,3\n4,,6\n");
    REQUIRE(error.where() == path("empty_cell.csv") + ":2:3");

    error = error_of("header.csv", "height_um,b\n1,2\n");
    REQUIRE(error.where() == path("header.csv") + ":1:1");

    error = error_of("nothing.txt", "# only a comment\n");
    REQUIRE(error.where() == path("nothing.txt"));

    // x-y-z: wrong column count, duplicate point, missing point, off-grid coordinate
    error = error_of("cols.xyz", "0 0 1\n1 0 2\n0 1\n");
    REQUIRE(error.where() == path("cols.xyz") + ":3");
    REQUIRE_THAT(error.message(), Catch::Contains("found 2"));
    error = error_of("dup.xyz", "0 0 1\n1 0 2\n0 1 3\n1 1 4\n1 0 5\n");
    REQUIRE(error.where() == path("dup.xyz") + ":5");
    REQUIRE_THAT(error.message(), Catch::Contains("line 2"));
    error = error_of("missing.xyz", "0 0 1\n1 0 2\n0 1 3\n");
    REQUIRE(error.where() == path("missing.xyz"));
    REQUIRE_THAT(error.message(), Catch::Contains("missing") && Catch::Contains("3 points for a 2 x 2 grid"));
    error = error_of("offgrid.xyz", "0 0 1\n1 0 2\n0.3 0 2\n0 1 3\n1 1 4\n");
    REQUIRE(error.where() == path("offgrid.xyz") + ":3");

    // a surface smaller than the grid names the file and both sizes
    const Scene large = make_scene(4, 3, 1e-6, Boundary::non_periodic, steel(), steel());
    auto values = base;
    values["file"] = write_text("small.txt", "1 2 3\n4 5 6\n7 8 9\n");
    error = import_error(large, values);
    REQUIRE(error.where() == path("small.txt"));
    REQUIRE_THAT(error.message(), Catch::Contains("3 x 3") && Catch::Contains("4 x 3 grid"));
    REQUIRE_THROWS_WITH(import(large, {{"file", path("missing_file.txt")}, {"pixel_size", std::vector<double>{1e-6}}}),
                        Catch::Contains("cannot open"));
}

TEST_CASE("levelling removes a known plane") {
    // roughness orthogonal to 1, x and y (whole periods of a cosine product) plus a plane
    const int nx = 40, ny = 30;
    const double dx = 1e-6, dy = 1.5e-6;
    Field roughness(nx, ny), tilted(nx, ny);
    for (int i = 0; i < nx; ++i)
        for (int j = 0; j < ny; ++j) {
            roughness(i, j) =
                1e-7 * std::cos(2 * std::numbers::pi * 3 * i / nx) * std::cos(2 * std::numbers::pi * 2 * j / ny);
            tilted(i, j) = roughness(i, j) + 5e-6 + 2e-3 * i * dx - 4e-3 * j * dy;
        }
    Field levelled = tilted;
    const auto plane = numerics::remove_plane(levelled, dx, dy);
    REQUIRE(plane[0] == Approx(5e-6).epsilon(1e-9));
    REQUIRE(plane[1] == Approx(2e-3).epsilon(1e-9));
    REQUIRE(plane[2] == Approx(-4e-3).epsilon(1e-9));
    REQUIRE((levelled - roughness).abs().maxCoeff() < 1e-18);

    // the same through the plugin from a file
    Scene scene = make_scene(nx, ny, dx, Boundary::non_periodic, steel(), steel());
    scene.grid.dy = dy;
    std::string text;
    char buffer[40];
    for (int i = 0; i < nx; ++i) {
        for (int j = 0; j < ny; ++j) {
            std::snprintf(buffer, sizeof buffer, "%.17g ", tilted(i, j));
            text += buffer;
        }
        text += "\n";
    }
    const auto path = write_text("tilted.txt", text);
    const Field imported = import(scene,
                                  {{"file", path},
                                   {"pixel_size", std::vector<double>{dx, dy}},
                                   {"resample", false},
                                   {"levelling", std::string("plane")}},
                                  nullptr);
    REQUIRE((imported - roughness).abs().maxCoeff() < 1e-18);
    const Field mean_only = import(
        scene, {{"file", path}, {"pixel_size", std::vector<double>{dx, dy}}, {"levelling", std::string("mean")}});
    REQUIRE(std::abs(mean_only.mean()) < 1e-20);
    REQUIRE((mean_only - roughness).abs().maxCoeff() > 1e-8);  // the tilt is still there
}

TEST_CASE("moving-average resampling of known functions") {
    // integer ratio: 2 x 2 block means (the thesis 1 um -> 2 um filter)
    const Field fine = rough_field(48, 36, 1e-6, 9);
    const Field coarse = numerics::moving_average_resample(fine, 1e-6, 1e-6, 2e-6, 2e-6);
    REQUIRE(coarse.rows() == 24);
    REQUIRE(coarse.cols() == 18);
    for (int i = 0; i < 24; ++i)
        for (int j = 0; j < 18; ++j)
            REQUIRE(coarse(i, j) == Approx(fine.block(2 * i, 2 * j, 2, 2).mean()).epsilon(1e-13).margin(1e-21));
    // non-integer ratio 0.8 um -> 2 um in x, 0.95 um -> 1.9 um in y (about the pixels of Paper C's
    // measurement): a constant stays exact; the volume over the covered area is conserved; a
    // linear function lands on its cell-centre value within half a pixel's rise (the partial
    // pixels at the cell edges are taken as constant)
    const double a = 1e-7, b = 3e-3, c = -2e-3, dx_in = 0.8e-6, dy_in = 0.95e-6, dx_out = 2e-6, dy_out = 1.9e-6;
    Field linear(50, 40);
    for (int i = 0; i < 50; ++i)
        for (int j = 0; j < 40; ++j) linear(i, j) = a + b * (i + 0.5) * dx_in + c * (j + 0.5) * dy_in;
    const Field averaged = numerics::moving_average_resample(linear, dx_in, dy_in, dx_out, dy_out);
    REQUIRE(averaged.rows() == 20);  // 50 x 0.8 = 20 x 2
    REQUIRE(averaged.cols() == 20);  // 40 x 0.95 = 20 x 1.9
    REQUIRE(averaged.sum() * dx_out * dy_out == Approx(linear.sum() * dx_in * dy_in).epsilon(1e-13));
    const double half_pixel_rise = 0.5 * (std::abs(b) * dx_in + std::abs(c) * dy_in);
    double worst = 0.0;
    for (int i = 0; i < 20; ++i)
        for (int j = 0; j < 20; ++j)
            worst = std::max(worst, std::abs(averaged(i, j) - (a + b * (i + 0.5) * dx_out + c * (j + 0.5) * dy_out)));
    REQUIRE(worst <= half_pixel_rise);
    REQUIRE((numerics::moving_average_resample(Field::Constant(50, 40, 3e-7), dx_in, dy_in, dx_out, dy_out) - 3e-7)
                .abs()
                .maxCoeff() < 1e-21);
    // a sinusoid of wavelength 4 output cells is attenuated by the box filter's sinc
    Field wave(400, 1);
    const double wavelength = 8e-6, fine_dx = 0.1e-6;
    for (int i = 0; i < 400; ++i) wave(i, 0) = std::sin(2 * std::numbers::pi * (i + 0.5) * fine_dx / wavelength);
    const Field filtered = numerics::moving_average_resample(wave, fine_dx, 1e-6, 2e-6, 1e-6);
    const double k = 2 * std::numbers::pi / wavelength;
    for (int i = 0; i < filtered.rows(); ++i)
        REQUIRE(filtered(i, 0) ==
                Approx(std::sin(k * (i + 0.5) * 2e-6) * std::sin(k * 1e-6) / (k * 1e-6)).margin(2e-3));
    REQUIRE_THROWS_AS(numerics::moving_average_resample(fine, 1e-6, 1e-6, 0.5e-6, 1e-6), std::invalid_argument);

    // through the plugin: 480 x 480 pixels of 1 um onto a 240 x 240 grid of 2 um (Paper C)
    const Field measured = rough_field(480, 480, 1e-6, 21);
    const auto path = (scratch_dir() / "measured_1um.npy").string();
    numerics::write_npy(path, measured);
    const Scene scene = make_scene(240, 240, 2e-6, Boundary::line_contact, steel(), steel());
    TestContext context(scene);
    const Field imported =
        import(scene, {{"file", path}, {"pixel_size", std::vector<double>{1e-6}}, {"levelling", std::string("none")}},
               &context);
    REQUIRE((imported - numerics::moving_average_resample(measured, 1e-6, 1e-6, 2e-6, 2e-6)).abs().maxCoeff() == 0.0);
    REQUIRE(context.scalar("rq") < std::sqrt(measured.square().mean()));  // the filter smooths
    REQUIRE(context.scalars.count("skewness") == 1);
    REQUIRE(context.scalars.count("max_valley_depth") == 1);
    // a grid finer than the pixel is refused
    const Scene fine_grid = make_scene(240, 240, 0.5e-6, Boundary::non_periodic, steel(), steel());
    REQUIRE_THROWS_AS(import(fine_grid, {{"file", path}, {"pixel_size", std::vector<double>{1e-6}}}), ParameterError);
}

TEST_CASE("cropping, placement offset and periodic tiling") {
    const Field measured = rough_field(30, 26, 1e-6, 4);
    const auto path = (scratch_dir() / "crop.npy").string();
    numerics::write_npy(path, measured);
    const std::map<std::string, ParamValue> base{
        {"file", path}, {"pixel_size", std::vector<double>{1e-6}}, {"levelling", std::string("none")}};
    const Scene scene = make_scene(10, 8, 1e-6, Boundary::non_periodic, steel(), steel());

    auto values = base;
    values["crop_indices"] = std::vector<double>{5, 15, 3, 11};
    REQUIRE(identical(import(scene, values), Field(measured.block(5, 3, 10, 8))));

    values = base;
    values["crop_size"] = std::vector<double>{10e-6, 8e-6};
    REQUIRE(identical(import(scene, values), Field(measured.block(10, 9, 10, 8))));
    // no crop: the grid takes the centred window; an offset moves it by whole cells
    values = base;
    REQUIRE(identical(import(scene, values), Field(measured.block(10, 9, 10, 8))));
    values["offset"] = std::vector<double>{-3e-6, 2e-6};
    REQUIRE(identical(import(scene, values), Field(measured.block(7, 11, 10, 8))));
    values["offset"] = std::vector<double>{20e-6, 0.0};
    REQUIRE_THROWS_WITH(import(scene, values), Catch::Contains("offset"));

    values = base;
    values["crop_indices"] = std::vector<double>{0, 40, 0, 5};
    REQUIRE_THROWS_AS(import(scene, values), ParameterError);

    // tiling: a 6 x 5 patch repeated over a 10 x 8 grid (centred: starts at ((6 - 10) / 2) = -2)
    values = base;
    values["crop_indices"] = std::vector<double>{0, 6, 0, 5};
    REQUIRE_THROWS_AS(import(scene, values), InputError);
    values["tiling"] = true;
    const Field tiled = import(scene, values);
    for (int i = 0; i < 10; ++i)
        for (int j = 0; j < 8; ++j) REQUIRE(tiled(i, j) == measured(((i - 2) % 6 + 6) % 6, ((j - 1) % 5 + 5) % 5));
    values["tiling"] = false;
    values["invert"] = true;
    values["crop_indices"] = std::vector<double>{0, 10, 0, 8};
    REQUIRE(identical(import(scene, values), Field(-measured.block(0, 0, 10, 8))));
}

TEST_CASE("example data file of workflows/examples/measured_surface.json") {
    // the workflow: 32 x 32 pixels of 1 um in um, plane levelling, onto 16 x 16 cells of 2 um
    const fs::path data = fs::path(TRIBOSIM_SOURCE_DIR) / "workflows/examples/data/ground_disk_1um.csv";
    REQUIRE(fs::exists(data));
    const Scene scene = make_scene(16, 16, 2e-6, Boundary::non_periodic, steel(), steel());
    TestContext context(scene);
    const Field imported = import(scene,
                                  {{"file", data.string()},
                                   {"height_unit", 1e-6},
                                   {"pixel_size", std::vector<double>{1e-6, 1e-6}},
                                   {"levelling", std::string("plane")}},
                                  &context);
    Field raw = tribosim::numerics::read_npy_field(  // reference: the same steps by hand
        [&] {
            // read through the matrix path with levelling off, then level and block-average here
            const Scene full = make_scene(32, 32, 1e-6, Boundary::non_periodic, steel(), steel());
            const Field heights = import(full, {{"file", data.string()},
                                                {"height_unit", 1e-6},
                                                {"pixel_size", std::vector<double>{1e-6}},
                                                {"levelling", std::string("none")}});
            const auto path = (scratch_dir() / "example_raw.npy").string();
            numerics::write_npy(path, heights);
            return path;
        }());
    numerics::remove_plane(raw, 1e-6, 1e-6);
    Field refit = raw;  // levelled: a second fit finds no plane
    const auto residual_plane = numerics::remove_plane(refit, 1e-6, 1e-6);
    REQUIRE(std::abs(residual_plane[1]) < 1e-15);
    REQUIRE(std::abs(residual_plane[2]) < 1e-15);
    for (int i = 0; i < 16; ++i)
        for (int j = 0; j < 16; ++j)
            REQUIRE(imported(i, j) == Approx(raw.block(2 * i, 2 * j, 2, 2).mean()).margin(1e-20));
    INFO("ra " << context.scalar("ra") << " rq " << context.scalar("rq") << " sk " << context.scalar("skewness"));
    REQUIRE(context.scalar("ra") > 0.1e-6);
    REQUIRE(context.scalar("ra") < 0.3e-6);
}

namespace {

// A Gwyddion Simple Field file written byte by byte: header, NUL padding to 4n bytes,
// float32 little endian row by row (x fastest); heights in `z_unit`.
std::string write_gsf(const std::string& name, const Field& height, double dx, double dy, const std::string& z_unit,
                      double per_unit) {
    const auto nx = height.rows(), ny = height.cols();
    std::ostringstream header;
    header.precision(17);
    header << "Gwyddion Simple Field 1.0\nXRes = " << nx << "\nYRes = " << ny << "\nXReal = " << nx * dx
           << "\nYReal = " << ny * dy << "\nXYUnits = m\nZUnits = " << z_unit << "\n";
    std::string bytes = header.str();
    bytes.append(4 - bytes.size() % 4, '\0');
    for (Eigen::Index j = 0; j < ny; ++j)
        for (Eigen::Index i = 0; i < nx; ++i) {
            const float value = static_cast<float>(height(i, j) / per_unit);
            bytes.append(reinterpret_cast<const char*>(&value), sizeof value);
        }
    const auto path = (scratch_dir() / name).string();
    std::ofstream(path, std::ios::binary) << bytes;
    return path;
}

}  // namespace

TEST_CASE("instrument file: units and pixel from the file, missing points an error or filled") {
    const double pixel = 2e-6;
    const Scene scene = make_scene(16, 12, pixel, Boundary::non_periodic, steel(), steel());
    Field measured(16, 12);
    for (int i = 0; i < 16; ++i)
        for (int j = 0; j < 12; ++j) measured(i, j) = 1e-6 * (0.25 * i - 0.5 * j);  // a plane: harmonic
    Field stored = measured;
    stored(5, 6) = stored(9, 3) = std::nan("");
    // heights in um; float32 of these quarter-steps is exact, so are the values back in metres
    const auto path = write_gsf("plane.gsf", stored, pixel, pixel, "um", 1e-6);
    const std::map<std::string, ParamValue> base{{"file", path}, {"levelling", std::string("none")}};

    SECTION("missing points without fill: the file and the count") {
        CHECK_THAT(import_error(scene, base).what(),
                   Catch::Contains("plane.gsf") && Catch::Contains("2 of 192 points are not measured"));
    }
    SECTION("harmonic fill restores the plane; filled fraction reported") {
        auto values = base;
        values["fill"] = std::string("harmonic");
        TestContext context(scene);
        const Field height = import(scene, values, &context);
        CHECK((height - measured).cwiseAbs().maxCoeff() < 1e-12 * 1e-6);
        CHECK(context.scalars.at("filled_fraction") == 2.0 / 192.0);
    }
    SECTION("mean and nearest fills") {
        auto values = base;
        values["fill"] = std::string("nearest");
        const Field nearest = import(scene, values);
        CHECK((nearest(5, 6) == measured(4, 6) || nearest(5, 6) == measured(6, 6) || nearest(5, 6) == measured(5, 5) ||
               nearest(5, 6) == measured(5, 7)));
        values["fill"] = std::string("mean");
        const Field mean = import(scene, values);
        CHECK(mean(5, 6) == Approx((measured.sum() - measured(5, 6) - measured(9, 3)) / 190).epsilon(1e-12));
    }
    SECTION("the file states the units and pixel: contradicting parameters are refused") {
        auto values = base;
        values["fill"] = std::string("mean");
        values["height_unit"] = 1e-6;
        CHECK_THAT(import_error(scene, values).what(),
                   Catch::Contains("height_unit") && Catch::Contains("states its units"));
        values.erase("height_unit");
        values["pixel_size"] = std::vector<double>{1e-6};
        CHECK_THAT(import_error(scene, values).what(), Catch::Contains("pixel_size") && Catch::Contains("disagrees"));
        values.erase("pixel_size");
        values["channel"] = std::string("Intensity");
        CHECK_THAT(import_error(scene, values).what(), Catch::Contains("channel") && Catch::Contains("one channel"));
    }
    SECTION("format auto recognises the content under any extension") {
        auto values = base;
        values["fill"] = std::string("harmonic");
        fs::copy_file(path, scratch_dir() / "plane.txt", fs::copy_options::overwrite_existing);
        values["file"] = (scratch_dir() / "plane.txt").string();
        CHECK((import(scene, values) - measured).cwiseAbs().maxCoeff() < 1e-12 * 1e-6);
    }
}

TEST_CASE("NaN in a .npy file is a missing point once a fill is chosen; text matrices refuse NaN") {
    const Scene scene = make_scene(6, 5, 1e-6, Boundary::non_periodic, steel(), steel());
    Field plane(6, 5);
    for (int i = 0; i < 6; ++i)
        for (int j = 0; j < 5; ++j) plane(i, j) = 1e-7 * i + 2e-7 * j;
    Field with_hole = plane;
    with_hole(2, 2) = std::nan("");
    const auto path = (scratch_dir() / "hole.npy").string();
    numerics::write_npy(path, with_hole);
    std::map<std::string, ParamValue> values{
        {"file", path}, {"pixel_size", std::vector<double>{1e-6}}, {"levelling", std::string("none")}};
    CHECK_THAT(import_error(scene, values).what(), Catch::Contains("hole.npy") && Catch::Contains("not finite"));
    values["fill"] = std::string("harmonic");
    CHECK((import(scene, values) - plane).cwiseAbs().maxCoeff() < 1e-12 * 1e-6);
    values["file"] = write_text("hole.txt", matrix_text(with_hole, 1.0, " "));
    CHECK_THAT(import_error(scene, values).what(), Catch::Contains("hole.txt:3") && Catch::Contains("not finite"));
}

TEST_CASE("form removal through the plugin: sphere radius reported, roughness left") {
    const int n = 64;
    const double pixel = 1e-6, radius = 3e-3, amplitude = 20e-9;
    const Scene scene = make_scene(n, n, pixel, Boundary::non_periodic, steel(), steel());
    Field sphere(n, n), rough(n, n);
    for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j) {
            const double x = (i - 0.5 * (n - 1)) * pixel, y = (j - 0.5 * (n - 1)) * pixel;
            // odd in x and y about the centre with whole periods: orthogonal to the fit
            rough(i, j) = amplitude * std::sin(2 * std::numbers::pi * 3 * x / (n * pixel)) *
                          std::sin(2 * std::numbers::pi * 4 * y / (n * pixel));
            sphere(i, j) = std::sqrt(radius * radius - x * x - y * y) - radius + rough(i, j);
        }
    const auto path = write_raw_npy("sphere.npy", 1, "<f8", false, n, n,
                                    std::vector<char>(reinterpret_cast<const char*>(sphere.data()),
                                                      reinterpret_cast<const char*>(sphere.data() + sphere.size())));
    std::map<std::string, ParamValue> values{{"file", path},
                                             {"pixel_size", std::vector<double>{pixel}},
                                             {"form", std::string("sphere")},
                                             {"levelling", std::string("none")}};
    TestContext context(scene);
    const Field height = import(scene, values, &context);
    CHECK(std::abs(context.scalars.at("form_radius") / radius - 1.0) < 1e-6);
    CHECK((height - rough).cwiseAbs().maxCoeff() < 1e-6 * amplitude);
    CHECK(context.scalars.at("filled_fraction") == 0.0);
    // the plane alone leaves the sphere's sag (r^2 / 2R ~ 0.17 um at the corners)
    values["form"] = std::string("plane");
    TestContext plane_context(scene);
    CHECK((import(scene, values, &plane_context) - rough).cwiseAbs().maxCoeff() > 0.1e-6);
    CHECK(plane_context.scalars.count("form_radius") == 0);
}
