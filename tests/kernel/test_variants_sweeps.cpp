// Requirements (docs/workflows.md): variants combine with grid sweeps, maps and bisections, each
// variant running the whole sweep in variants/<name>/ and the results gaining a `variant` column;
// every variant is checked before anything runs (exit 2 naming the variant and the key); the
// validity warnings of summary.json; a NaN written by a node is blamed on that node with the
// increment, and the failed run keeps its series up to the failure.
#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "cli.hpp"

using namespace tribosim::testing;
using json = nlohmann::json;
namespace fs = std::filesystem;

namespace {

const std::string kWorkflows = TRIBOSIM_TEST_WORKFLOWS;
const std::string kPlugins = TRIBOSIM_TEST_PLUGIN_DIR;

std::string workflow(const std::string& name) {
    return shell_quote(kWorkflows + "/" + name);
}

std::vector<std::map<std::string, std::string>> text_rows(const fs::path& file) {
    return read_csv_text_rows(file.string());
}

std::vector<fs::path> kept_failed(const fs::path& out) {
    std::vector<fs::path> found;
    for (const auto& entry : fs::directory_iterator(out.parent_path()))
        if (entry.path().filename().string().rfind(out.filename().string() + ".failed-", 0) == 0)
            found.push_back(entry.path());
    return found;
}

json summary_of(const fs::path& folder) {
    return json::parse(read_file((folder / "summary.json").string()));
}

}  // namespace

TEST_CASE("variants x bisection: each variant bisects in its own folder; one transition.csv and one diagram") {
    const fs::path out = fresh_directory("variants_bisect") + "/run";
    CliResult result = run_tribosim(
        "run " + workflow("variants_bisect.json") + " --quiet --out " + shell_quote(out.string()), kPlugins);
    INFO(result.output);
    REQUIRE(result.exit_code == 0);
    for (const char* name : {"base", "strict"}) {
        CHECK(fs::exists(out / "variants" / name / "transition.csv"));
        CHECK(fs::exists(out / "variants" / name / "workflow.json"));
    }
    const auto rows = text_rows(out / "transition.csv");
    REQUIRE(rows.size() == 4);  // two variants x two speeds
    // transition load = threshold x area (1 mm^2): 150 N and 100 N, to the resolution of 2 N
    for (const auto& row : rows) {
        const double expected = row.at("variant") == "base" ? 150.0 : 100.0;
        CHECK(row.at("bracketed") == "yes");
        CHECK(std::abs(std::stod(row.at("transition")) - expected) <= 1.0);
        CHECK(std::stod(row.at("parameters.load_low")) <= expected);
        CHECK(std::stod(row.at("parameters.load_high")) >= expected);
    }
    CHECK(rows[0].at("variant") == "base");
    CHECK(rows[3].at("variant") == "strict");
    // evaluations of both variants in one table too
    const auto evaluations = text_rows(out / "evaluations.csv");
    CHECK(std::count_if(evaluations.begin(), evaluations.end(),
                        [](const auto& row) { return row.at("variant") == "strict"; }) > 2);
    // one diagram, one line per variant, with a legend naming them
    const std::string svg = read_file((out / "figures" / "transition.svg").string());
    std::size_t lines = 0;
    for (std::size_t at = svg.find("class=\"transition\""); at != std::string::npos;
         at = svg.find("class=\"transition\"", at + 1))
        ++lines;
    CHECK(lines == 2);
    CHECK_THAT(svg, Catch::Contains(">base</text>"));
    CHECK_THAT(svg, Catch::Contains(">strict</text>"));
}

TEST_CASE("variants x grid sweep with a map: sweep.csv and wear_map.csv gain a variant column") {
    const fs::path out = fresh_directory("variants_grid") + "/run";
    CliResult result =
        run_tribosim("run " + workflow("variants_grid.json") + " --quiet --out " + shell_quote(out.string()), kPlugins);
    INFO(result.output);
    REQUIRE(result.exit_code == 0);
    CHECK(fs::exists(out / "variants" / "double" / "figures" / "wear_map.svg"));
    const auto sweep = text_rows(out / "sweep.csv");
    REQUIRE(sweep.size() == 8);  // 2 variants x 2 loads x 2 speeds
    for (const auto& row : sweep) {
        // depth = rate x load x speed x 4 s (four increments of 1 s), rate 1e-12 or 2e-12 m/(N m)
        const double rate = row.at("variant") == "double" ? 2e-12 : 1e-12;
        const double expected = rate * std::stod(row.at("parameters.load")) * std::stod(row.at("parameters.speed")) * 4;
        CHECK(std::stod(row.at("wear.depth")) == Approx(expected).epsilon(1e-12));
    }
    const auto map = text_rows(out / "wear_map.csv");
    REQUIRE(map.size() == 8);
    CHECK(map.front().at("variant") == "base");
    CHECK(map.back().at("variant") == "double");
}

TEST_CASE("a table one point's process stores is found by the points run after it") {
    // every point runs in its own process; surface.test_constant stores its key when absent:
    // one point at a time, only the first point computes it
    const fs::path out = fresh_directory("shared_tables") + "/run";
    CliResult result = run_tribosim("run " + workflow("variants_grid.json") +
                                        " --quiet --threads 1 --set variants=null"
                                        " --set nodes.bottom.params.shared_table=sweep-table"
                                        " --set 'outputs.scalars=[\"wear.depth\", \"bottom.shared_table_found\"]'"
                                        " --out " +
                                        shell_quote(out.string()),
                                    kPlugins);
    INFO(result.output);
    REQUIRE(result.exit_code == 0);
    const auto sweep = text_rows(out / "sweep.csv");
    REQUIRE(sweep.size() == 4);
    int found = 0;
    for (const auto& row : sweep) found += std::stoi(row.at("bottom.shared_table_found"));
    CHECK(found == 3);
    CHECK(sweep.front().at("bottom.shared_table_found") == "0");
    for (const auto& entry : fs::recursive_directory_iterator(out))  // the hand-over files are gone
        CHECK(entry.path().filename() != ".point-tables");
}

TEST_CASE("validate and run check every variant before anything runs: exit 2 naming the variant and the key") {
    const std::string dir = fresh_directory("variants_checked");
    struct Case {
        std::string set, key;
    };
    for (const Case& c :
         {Case{"variants={\"bad\": {\"nodes.limit.params.threshold\": -5}}", "nodes.limit.params.threshold"},
          Case{"variants={\"bad\": {\"nodes.contact.plugin\": \"contact.no_such\"}}", "nodes.contact.plugin"},
          Case{"variants={\"bad\": {\"nodes.bottom.params.body\": \"nobody\"}}", "nodes.bottom.params.body"}}) {
        for (const std::string command : {"validate", "run"}) {
            const fs::path out = dir + "/" + command;
            std::string args = command + " " + workflow("variants_bisect.json") + " --set " + shell_quote(c.set);
            if (command == "run") args += " --quiet --out " + shell_quote(out.string());
            CliResult result = run_tribosim(args, kPlugins);
            INFO(command << " " << c.set << ": " << result.output);
            CHECK(result.exit_code == 2);
            CHECK_THAT(result.output, Catch::Contains("variants.bad: " + c.key));
            CHECK_FALSE(fs::exists(out));
        }
    }
    // the same variants without a sweep are checked too
    CliResult plain = run_tribosim("validate " + workflow("variants_bisect.json") + " --set sweep=null --set " +
                                       shell_quote("variants={\"bad\": {\"nodes.limit.params.threshold\": -5}}"),
                                   kPlugins);
    CHECK(plain.exit_code == 2);
    CHECK_THAT(plain.output, Catch::Contains("variants.bad: nodes.limit.params.threshold"));
    CHECK(run_tribosim("validate " + workflow("variants_bisect.json"), kPlugins).exit_code == 0);
}

TEST_CASE("validity warnings: each one raised by a workflow that triggers it and absent where it does not apply") {
    const std::string dir = fresh_directory("validity");
    auto warnings_of = [&](const std::string& name, const std::string& sets) {
        const fs::path out = dir + "/" + name;
        CliResult result = run_tribosim(
            "run " + workflow("validity.json") + " --quiet --out " + shell_quote(out.string()) + " " + sets, kPlugins);
        INFO(name << ": " << result.output);
        REQUIRE(result.exit_code == 0);
        const json warnings = summary_of(out)["warnings"];
        // also in the log
        for (const auto& warning : warnings)
            CHECK_THAT(read_file((out / "log.txt").string()), Catch::Contains(warning.get<std::string>()));
        return warnings.dump();
    };
    SECTION("none as written: contact inside the grid, below the hardness, 12 cells long") {
        CHECK(warnings_of("clean", "") == "[]");
    }
    SECTION("contact at the edge of a non-periodic grid; not on a grid periodic across that edge") {
        // half-width 80 um in a 160 um grid: the rectangle covers the outermost rows (16 + 16 - 8 cells)
        const std::string edge = warnings_of("edge", "--set parameters.half_x=80e-6");
        CHECK_THAT(edge, Catch::Contains("reaches the edge of the grid"));
        CHECK_THAT(edge, Catch::Contains("24 outermost cells"));
        // a line contact is periodic along y: the rectangle spanning y reaches no edge there
        CHECK(warnings_of("line",
                          "--set parameters.half_y=80e-6 --set parameters.boundary=line_contact "
                          "--set parameters.heating_time=1e-4") == "[]");
    }
    SECTION("pressure at the hardness over most of the contact") {
        // 1 GPa uniform on a material of hardness 1 GPa: 100 % of the contact at the hardness
        const std::string capped = warnings_of("capped", "--set parameters.hardness=1e9");
        CHECK_THAT(capped, Catch::Contains("at the hardness (1000000000 Pa"));
        CHECK_THAT(capped, Catch::Contains("over 100 % of the contact"));
        // 1.1 GPa: below it
        CHECK(warnings_of("below", "--set parameters.hardness=1.1e9") == "[]");
    }
    SECTION("heating time of one cell's transit or less") {
        // a strip 6 um long inside one 10 um cell: l = dx, t_h = l / V = 1e-5 s at 1 m/s
        const std::string narrow = warnings_of("narrow", "--set parameters.half_x=3e-6 --set parameters.centre_x=5e-6");
        CHECK_THAT(narrow, Catch::Contains("heating time is not resolved"));
        CHECK_THAT(narrow, Catch::Contains("dx / |V| = 1e-05 s"));
        // 16 um long: two cells
        CHECK(warnings_of("two_cells", "--set parameters.half_x=8e-6 --set parameters.centre_x=5e-6") == "[]");
    }
}

TEST_CASE("a NaN written by a node is blamed on that node with its increment; the failed run keeps its series") {
    const fs::path out = fresh_directory("nan_blame") + "/run";
    // contact writes NaN into pressure cell (1, 0) in increment 3; the criterion reading it would
    // otherwise give a NaN margin and take the blame
    CliResult result = run_tribosim("run " + workflow("base.json") +
                                        " --quiet --set nodes.contact.params.fail=nan --set "
                                        "nodes.contact.params.fail_at_increment=3 --out " +
                                        shell_quote(out.string()),
                                    kPlugins);
    INFO(result.output);
    CHECK(result.exit_code == 1);
    CHECK_THAT(result.output, Catch::Contains("node 'contact' (contact.test_linear) wrote NaN into field 'pressure' "
                                              "at cell (1, 0) in increment 3"));
    CHECK_FALSE(fs::exists(out));
    const auto folders = kept_failed(out);
    REQUIRE(folders.size() == 1);
    CHECK_THAT(read_file((folders[0] / "INCOMPLETE").string()), Catch::Contains("node 'contact'"));
    const json summary = summary_of(folders[0]);
    CHECK(summary["status"] == "failed");
    CHECK(summary["increments"] == 3);
    // the history up to the failure: increments 0, 1, 2
    const auto series = read_csv_rows((folders[0] / "series.csv").string());
    REQUIRE(series.size() == 3);
    CHECK(series.back().at("increment") == 2);
    CHECK_THAT(read_file((folders[0] / "log.txt").string()), Catch::Contains("wrote NaN"));
}

TEST_CASE("variants x a map with its transition line: one transition/transition.csv and one diagram") {
    const fs::path out = fresh_directory("variants_map_transition") + "/run";
    CliResult result = run_tribosim(
        "run " + workflow("variants_map_transition.json") + " --quiet --out " + shell_quote(out.string()), kPlugins);
    INFO(result.output);
    REQUIRE(result.exit_code == 0);
    for (const char* name : {"base", "strict"})
        CHECK(fs::exists(out / "variants" / name / "transition" / "transition.csv"));
    const auto rows = text_rows(out / "transition" / "transition.csv");
    REQUIRE(rows.size() == 4);  // two variants x two speeds
    // the line is threshold x area at every speed: 150 N and 100 N, to the resolution of 2 N
    for (const auto& row : rows) {
        const double expected = row.at("variant") == "base" ? 150.0 : 100.0;
        CHECK(std::abs(std::stod(row.at("transition")) - expected) <= 1.0);
    }
    CHECK(fs::exists(out / "transition" / "evaluations.csv"));
    CHECK(text_rows(out / "wear_map.csv").size() == 12);  // 2 variants x 3 loads x 2 speeds
    const std::string svg = read_file((out / "figures" / "transition.svg").string());
    CHECK_THAT(svg, Catch::Contains(">base</text>"));
    CHECK_THAT(svg, Catch::Contains(">strict</text>"));
}

TEST_CASE("run --dry-run lists what a run would evaluate, bounds it, and writes nothing") {
    const fs::path out = fresh_directory("dry_run") + "/run";
    CliResult dry = run_tribosim(
        "run " + workflow("variants_map_transition.json") + " --dry-run --out " + shell_quote(out.string()), kPlugins);
    INFO(dry.output);
    REQUIRE(dry.exit_code == 0);
    // per variant: 3 x 2 grid points and 2 lines of 2 + 7 evaluations (250 N halved to 2 N)
    CHECK_THAT(dry.output, Catch::Contains("grid sweep: 6 points (3 x 2)"));
    CHECK_THAT(dry.output, Catch::Contains("2 lines of at most 9 evaluations"));
    CHECK_THAT(dry.output, Catch::Contains("at most 48 runs over 2 variants"));
    CHECK_FALSE(fs::exists(out));
    // the bound holds for the run itself
    REQUIRE(
        run_tribosim("run " + workflow("variants_map_transition.json") + " --quiet --out " + shell_quote(out.string()),
                     kPlugins)
            .exit_code == 0);
    const auto evaluations = text_rows(out / "transition" / "evaluations.csv");
    CHECK(evaluations.size() <= 2 * 18);
    CHECK(evaluations.size() >= 2 * 2 * 2);
    // bad input is found as in a run: exit 2, nothing written
    CHECK(
        run_tribosim("run " + workflow("variants_map_transition.json") + " --dry-run --set parameters.nope=1", kPlugins)
            .exit_code == 2);
}
