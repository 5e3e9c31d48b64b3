// Requirements (docs/workflows.md, "Comparing runs", "Field figures"): the PNG encoder writes a
// file that zlib decodes back to the same pixels; field images put x to the right and y up;
// `tribosim compare` writes every scalar's difference to the base (absolute and relative), the
// histories in long format and overlaid, the fields side by side with their difference to the
// base; --noise-floor reruns the base at a 10x tighter tolerance and reports the change that the
// tolerance alone causes; a variants run compares its variants with the base and draws their
// fields on one colour scale; compare never overwrites without --force.
#include <zlib.h>
#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "cli.hpp"
#include "figures.hpp"
#include "png.hpp"

using namespace tribosim::testing;
using json = nlohmann::json;
namespace fs = std::filesystem;

namespace {

const std::string kWorkflows = TRIBOSIM_TEST_WORKFLOWS;
const std::string kPlugins = TRIBOSIM_TEST_PLUGIN_DIR;

std::string workflow(const std::string& name) {
    return shell_quote(kWorkflows + "/" + name);
}

unsigned long u32(const std::string& bytes, std::size_t at) {
    return (static_cast<unsigned long>(static_cast<unsigned char>(bytes[at])) << 24) |
           (static_cast<unsigned long>(static_cast<unsigned char>(bytes[at + 1])) << 16) |
           (static_cast<unsigned long>(static_cast<unsigned char>(bytes[at + 2])) << 8) |
           static_cast<unsigned long>(static_cast<unsigned char>(bytes[at + 3]));
}

// An independent reading of an 8-bit RGB PNG: signature, chunk CRCs, IHDR, the IDAT stream
// inflated with zlib, filter type 0 rows. Returns the image.
tribosim::kernel::RgbImage decode_png(const std::string& bytes) {
    REQUIRE(bytes.substr(0, 8) == std::string("\x89PNG\r\n\x1a\n", 8));
    tribosim::kernel::RgbImage image;
    std::string idat;
    for (std::size_t at = 8; at < bytes.size();) {
        const unsigned long length = u32(bytes, at);
        const std::string type = bytes.substr(at + 4, 4);
        const std::string data = bytes.substr(at + 8, length);
        const std::string body = bytes.substr(at + 4, 4 + length);
        CHECK(u32(bytes, at + 8 + length) ==
              crc32(0L, reinterpret_cast<const Bytef*>(body.data()), static_cast<uInt>(body.size())));
        if (type == "IHDR") {
            image.width = static_cast<int>(u32(data, 0));
            image.height = static_cast<int>(u32(data, 4));
            CHECK(data[8] == 8);  // bit depth
            CHECK(data[9] == 2);  // RGB
        }
        if (type == "IDAT") idat += data;
        at += 12 + length;
        if (type == "IEND") break;
    }
    const std::size_t row = 1 + 3 * static_cast<std::size_t>(image.width);
    std::string raw(row * image.height, '\0');
    uLongf size = raw.size();
    REQUIRE(uncompress(reinterpret_cast<Bytef*>(raw.data()), &size, reinterpret_cast<const Bytef*>(idat.data()),
                       idat.size()) == Z_OK);
    REQUIRE(size == raw.size());
    for (int r = 0; r < image.height; ++r) {
        CHECK(raw[r * row] == 0);  // filter: none
        image.rgb.insert(image.rgb.end(), raw.begin() + r * row + 1, raw.begin() + (r + 1) * row);
    }
    return image;
}

std::array<int, 3> pixel(const tribosim::kernel::RgbImage& image, int column, int row) {
    const std::size_t at = 3 * (static_cast<std::size_t>(row) * image.width + column);
    return {image.rgb[at], image.rgb[at + 1], image.rgb[at + 2]};
}

std::vector<std::map<std::string, std::string>> text_rows(const fs::path& file) {
    return read_csv_text_rows(file.string());
}

// The comparison.csv row of `scalar` for `run`.
std::map<std::string, std::string> row_of(const fs::path& file, const std::string& scalar, const std::string& run) {
    for (const auto& row : text_rows(file))
        if (row.at("scalar") == scalar && row.at("run") == run) return row;
    FAIL("no row " << scalar << " / " << run << " in " << file);
    return {};
}

std::vector<double> npy_values(const fs::path& file) {
    const std::string bytes = read_file(file.string());
    const unsigned length = static_cast<unsigned char>(bytes[8]) | (static_cast<unsigned char>(bytes[9]) << 8);
    std::vector<double> values((bytes.size() - 10 - length) / 8);
    std::memcpy(values.data(), bytes.data() + 10 + length, values.size() * 8);
    return values;
}

std::size_t count(const std::string& text, const std::string& what) {
    std::size_t n = 0;
    for (auto at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
    return n;
}

}  // namespace

TEST_CASE("the PNG encoder's file decodes with zlib to the same pixels") {
    tribosim::kernel::RgbImage image;
    image.width = 5;
    image.height = 3;
    for (int i = 0; i < image.width * image.height * 3; ++i)
        image.rgb.push_back(static_cast<unsigned char>((i * 37 + 11) % 256));
    const auto decoded = decode_png(tribosim::kernel::encode_png(image));
    CHECK(decoded.width == 5);
    CHECK(decoded.height == 3);
    CHECK(decoded.rgb == image.rgb);
    CHECK_THROWS_AS(tribosim::kernel::encode_png(tribosim::kernel::RgbImage{}), std::invalid_argument);
    CHECK(tribosim::kernel::base64("any carnal pleas") == "YW55IGNhcm5hbCBwbGVhcw==");
    CHECK(tribosim::kernel::base64("any carnal pleasu") == "YW55IGNhcm5hbCBwbGVhc3U=");
}

TEST_CASE("field images: x to the right, y upwards, the colour scale as given, grey where no value") {
    tribosim::Field field(4, 2);  // nx = 4, ny = 2
    field << 0, 1, 2, 3, 4, 5, 6, NAN;
    // on the scale [0, 6]: 0 is the first viridis colour, 6 the last
    const auto image = tribosim::kernel::field_image(field, 0.0, 6.0);
    const int scale = 256 / 2;  // the shorter side enlarged to 256 pixels
    REQUIRE(image.width == 4 * scale);
    REQUIRE(image.height == 2 * scale);
    const auto decoded = decode_png(tribosim::kernel::encode_png(image));
    // field(0, 0) = 0: bottom left; field(3, 0) = 6: bottom right; field(3, 1) NaN: top right
    CHECK(pixel(decoded, 0, decoded.height - 1) == std::array<int, 3>{68, 1, 84});
    CHECK(pixel(decoded, decoded.width - 1, decoded.height - 1) == std::array<int, 3>{253, 231, 37});
    CHECK(pixel(decoded, decoded.width - 1, 0) == std::array<int, 3>{128, 128, 128});
    // field(1, 1) = 3, the middle of the scale: viridis at 0.5
    CHECK(pixel(decoded, scale + 1, 1) == std::array<int, 3>{33, 145, 140});
    // a shared scale [0, 12] puts 6 at the middle colour
    const auto shared = tribosim::kernel::field_image(field, 0.0, 12.0);
    CHECK(pixel(shared, shared.width - 1, shared.height - 1) == std::array<int, 3>{33, 145, 140});
}

TEST_CASE("tribosim compare: differences to the base, histories, fields side by side and their difference") {
    const fs::path dir = fresh_directory("compare_runs");
    const std::string series = " --set " + shell_quote("outputs.series=[\"contact.*\", \"wear.depth\"]");
    for (const auto& [name, load] : {std::pair{"light", 100}, {"heavy", 150}})
        REQUIRE(run_tribosim("run " + workflow("base.json") + " --quiet --out " + shell_quote((dir / name).string()) +
                                 " --set parameters.load=" + std::to_string(load) + series,
                             kPlugins)
                    .exit_code == 0);
    const fs::path out = dir / "cmp";
    CliResult result =
        run_tribosim("compare " + shell_quote((dir / "light").string()) + " " + shell_quote((dir / "heavy").string()) +
                         " --quiet --out " + shell_quote(out.string()),
                     kPlugins);
    INFO(result.output);
    REQUIRE(result.exit_code == 0);
    CHECK(fs::exists(out / ".tribosim-run"));
    // mean pressure of the uniform punch = load / 1 mm^2: 1e8 and 1.5e8 Pa, difference 5e7 Pa, +50 %
    const auto pressure = row_of(out / "comparison.csv", "contact.mean_pressure", "heavy");
    CHECK(std::stod(pressure.at("base")) == Approx(1e8).epsilon(1e-12));
    CHECK(std::stod(pressure.at("difference")) == Approx(5e7).epsilon(1e-12));
    CHECK(std::stod(pressure.at("relative_difference")) == Approx(0.5).epsilon(1e-12));
    CHECK(row_of(out / "comparison.csv", "contact.mean_pressure", "light").at("difference") == "0");
    // the field difference: uniform 5e7 Pa in all 8 x 8 cells
    const auto difference = npy_values(out / "fields" / "compare" / "pressure.heavy-minus-light.npy");
    REQUIRE(difference.size() == 64);
    for (double v : difference) CHECK(v == Approx(5e7).epsilon(1e-12));
    // the figure: two panels on one scale, one difference panel, colour bars with the unit, axes in um
    const std::string svg = read_file((out / "figures" / "compare" / "fields" / "pressure.svg").string());
    CHECK(count(svg, "class=\"field\"") == 3);
    CHECK(count(svg, "class=\"colour-bar\"") == 2);
    CHECK_THAT(svg, Catch::Contains(">pressure (Pa)</text>"));
    CHECK_THAT(svg, Catch::Contains("x (&#956;m)"));
    // histories: long format, one line per run in each figure
    const auto rows = text_rows(out / "series.csv");
    std::size_t heavy_depths = 0;
    for (const auto& row : rows)
        if (row.at("run") == "heavy" && row.at("quantity") == "wear.depth") ++heavy_depths;
    CHECK(heavy_depths == 10);  // ten increments
    const std::string history = read_file((out / "figures" / "compare" / "series" / "wear.depth.svg").string());
    CHECK_THAT(history, Catch::Contains(">light"));
    CHECK_THAT(history, Catch::Contains(">heavy"));

    SECTION("never overwritten without --force; a folder that is not a run folder is bad input") {
        const std::string again = "compare " + shell_quote((dir / "light").string()) + " " +
                                  shell_quote((dir / "heavy").string()) + " --quiet --out " + shell_quote(out.string());
        CHECK(run_tribosim(again, kPlugins).exit_code == 2);
        CHECK(run_tribosim(again + " --force", kPlugins).exit_code == 0);
        fs::create_directories(dir / "empty");
        CliResult bad =
            run_tribosim("compare " + shell_quote((dir / "light").string()) + " " +
                             shell_quote((dir / "empty").string()) + " --out " + shell_quote((dir / "cmp2").string()),
                         kPlugins);
        CHECK(bad.exit_code == 2);
        CHECK_THAT(bad.output, Catch::Contains("has no summary.json"));
        CHECK_FALSE(fs::exists(dir / "cmp2"));
    }
}

TEST_CASE("compare --noise-floor: the change a 10x tighter tolerance causes, below the effect of a load change") {
    const fs::path dir = fresh_directory("compare_noise");
    auto floor_of = [&](const std::string& tolerance) {
        const std::string tol = " --set nodes.contact.params.tolerance=" + tolerance;
        for (const auto& [name, load] : {std::pair{"base", 10}, {"more", 11}})
            REQUIRE(run_tribosim("run " + workflow("hertz_compare.json") + " --quiet --force --out " +
                                     shell_quote((dir / name).string()) +
                                     " --set parameters.load=" + std::to_string(load) + tol,
                                 "")
                        .exit_code == 0);
        const fs::path out = dir / ("cmp" + tolerance);
        CliResult result = run_tribosim("compare " + shell_quote((dir / "base").string()) + " " +
                                            shell_quote((dir / "more").string()) + " --noise-floor --quiet --out " +
                                            shell_quote(out.string()),
                                        "");
        INFO(result.output);
        REQUIRE(result.exit_code == 0);
        // the rerun: the base's workflow with the contact's tolerance divided by 10
        const json rerun = json::parse(read_file((out / "noise_floor" / "workflow.json").string()));
        CHECK(rerun["nodes"]["contact"]["params"]["tolerance"].get<double>() ==
              Approx(0.1 * std::stod(tolerance)).epsilon(1e-12));
        return row_of(out / "comparison.csv", "contact.max_pressure", "more");
    };
    const auto loose = floor_of("1e-3"), tight = floor_of("1e-4");
    const double p0 = std::stod(loose.at("base")), floor_loose = std::stod(loose.at("noise_floor")),
                 floor_tight = std::stod(tight.at("noise_floor"));
    // the tolerance bounds the relative pressure change of an iteration: the floor below it
    CHECK(floor_loose > 0.0);
    CHECK(floor_loose < 1e-3 * p0);
    // a tighter tolerance has a lower floor (the iteration converges)
    CHECK(floor_tight < floor_loose);
    // Hertz: p0 ~ F^(1/3), +10 % load gives +3.23 %; far above the floor
    CHECK(std::stod(loose.at("relative_difference")) == Approx(std::cbrt(1.1) - 1).epsilon(0.05));
    CHECK(loose.at("above_noise") == "yes");
}

TEST_CASE("a variants run compares its variants with the base; their fields share one colour scale") {
    const fs::path out = fresh_directory("variants_compare") + "/run";
    CliResult result = run_tribosim("run " + workflow("base.json") + " --quiet --out " + shell_quote(out.string()) +
                                        " --set " + shell_quote("variants={\"heavy\": {\"parameters.load\": 140}}"),
                                    kPlugins);
    INFO(result.output);
    REQUIRE(result.exit_code == 0);
    const auto row = row_of(out / "comparison.csv", "contact.mean_pressure", "heavy");
    CHECK(std::stod(row.at("difference")) == Approx(4e7).epsilon(1e-12));  // 40 N / 1 mm^2
    CHECK(fs::exists(out / "figures" / "compare" / "fields" / "pressure.svg"));
    // uniform 1e8 Pa (base) and 1.4e8 Pa (heavy) on the shared scale [1e8, 1.4e8]: the first and
    // the last colour of the map
    const auto base = decode_png(read_file((out / "variants" / "base" / "figures" / "pressure.png").string()));
    const auto heavy = decode_png(read_file((out / "variants" / "heavy" / "figures" / "pressure.png").string()));
    CHECK(pixel(base, 10, 10) == std::array<int, 3>{68, 1, 84});
    CHECK(pixel(heavy, 10, 10) == std::array<int, 3>{253, 231, 37});
    const std::string svg = read_file((out / "variants" / "heavy" / "figures" / "pressure.svg").string());
    CHECK_THAT(svg, Catch::Contains(">pressure (Pa)</text>"));
}
