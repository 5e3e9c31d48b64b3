// Requirements: every workflow shipped in workflows/ validates (so docs/workflows.md and the
// plugin schemas stay true), and every validation workflow with a sibling <name>.expected.json
// reproduces its reference values within the stated tolerances (docs/validation.md).
#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "cli.hpp"

using namespace tribosim::testing;
using json = nlohmann::json;
namespace fs = std::filesystem;

namespace {

std::vector<fs::path> shipped_workflows() {
    std::vector<fs::path> files;
    for (const auto& entry : fs::recursive_directory_iterator(fs::path(TRIBOSIM_SOURCE_DIR) / "workflows")) {
        const auto& path = entry.path();
        if (path.extension() != ".json" || path.string().find(".expected.json") != std::string::npos) continue;
        if (path.parent_path().filename() == "data") continue;
        files.push_back(path);
    }
    std::sort(files.begin(), files.end());
    return files;
}

// Checks one scalar against {"value", "rel_tol" | "abs_tol"} and/or {"minimum", "maximum"}.
void check_scalar(const json& scalars, const std::string& name, const json& expected) {
    INFO("scalar " << name << " expected " << expected.dump());
    REQUIRE(scalars.contains(name));
    REQUIRE(scalars[name].is_number());
    const double value = scalars[name].get<double>();
    INFO("got " << value);
    if (expected.contains("value")) {
        const double reference = expected["value"].get<double>();
        double tolerance = 0.0;
        if (expected.contains("rel_tol"))
            tolerance = std::max(tolerance, expected["rel_tol"].get<double>() * std::abs(reference));
        if (expected.contains("abs_tol")) tolerance = std::max(tolerance, expected["abs_tol"].get<double>());
        REQUIRE((expected.contains("rel_tol") || expected.contains("abs_tol")));
        CHECK(std::abs(value - reference) <= tolerance);
    }
    if (expected.contains("minimum")) CHECK(value >= expected["minimum"].get<double>());
    if (expected.contains("maximum")) CHECK(value <= expected["maximum"].get<double>());
}

}  // namespace

TEST_CASE("every shipped workflow validates") {
    auto files = shipped_workflows();
    REQUIRE(files.size() >= 10);
    for (const auto& file : files) {
        SECTION(fs::relative(file, TRIBOSIM_SOURCE_DIR).string()) {
            CliResult result = run_tribosim("validate " + shell_quote(file.string()));
            INFO(result.output);
            CHECK(result.exit_code == 0);
        }
    }
}

TEST_CASE("validation workflows reproduce their reference values") {
    int cases = 0;
    for (const auto& file : shipped_workflows()) {
        fs::path expected_file = file;
        expected_file.replace_extension(".expected.json");
        if (!fs::exists(expected_file)) continue;
        ++cases;
        SECTION(file.filename().string()) {
            json expected = json::parse(read_file(expected_file.string()));
            std::string out = fresh_directory("validation_" + file.stem().string()) + "/run";
            CliResult result = run_tribosim("run " + shell_quote(file.string()) + " --quiet --out " + shell_quote(out));
            INFO(result.output);
            REQUIRE(result.exit_code == 0);
            const bool has_variants = fs::exists(out + "/variants.csv");
            std::string base = has_variants ? out + "/variants/base" : out;
            json summary = json::parse(read_file(base + "/summary.json"));
            CHECK(summary["status"] == "ok");
            for (const auto& [name, reference] : expected["scalars"].items())
                check_scalar(summary["scalars"], name, reference);
            if (expected.contains("variants"))
                for (const auto& [variant, block] : expected["variants"].items()) {
                    json variant_summary = json::parse(read_file(out + "/variants/" + variant + "/summary.json"));
                    for (const auto& [name, reference] : block["scalars"].items())
                        check_scalar(variant_summary["scalars"], name, reference);
                }
        }
    }
    CHECK(cases >= 6);
}
