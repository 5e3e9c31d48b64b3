// Mild-to-severe transition (Papers C and D) end to end through the CLI, on reduced versions of
// workflows/validation/transition_paper_c.json and transition_paper_d.json.
//
// What is reduced, so that each run takes a few seconds: the grid is 80 x 32 cells of 6 um
// (480 um along the sliding direction, as the 240 x 2 um validation grid, but 192 um of the
// cylinder's length instead of 480 um and 3x coarser pixels) and 30-40 load/slide increments
// instead of 150. The physics asserted are qualitative statements of the thesis (Paper C Fig. 5,
// the role of wear in the contact width, the criterion's direction in speed) and the pruning
// rule "only the effects a scene calls for"; the quantitative comparison at full resolution is in
// docs/validation.md.
#include <algorithm>
#include <catch2/catch.hpp>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <vector>

#include "cli.hpp"

using namespace tribosim::testing;
using json = nlohmann::json;

namespace {

const std::string kSource = TRIBOSIM_SOURCE_DIR;
const std::string kPaperC = kSource + "/workflows/validation/transition_paper_c.json";
const std::string kPaperD = kSource + "/workflows/validation/transition_paper_d.json";

// The reduced grid and a single sweep point (the validation files bisect over loads).
std::string reduced(int increments) {
    return " --set 'scene.grid.points=[80, 32]' --set parameters.pixel_size=6e-6 --set parameters.increments=" +
           std::to_string(increments);
}

struct Run {
    json summary;
    std::vector<std::map<std::string, double>> series;  // one row per increment
};

// Runs `workflow` at one (load, speed) with the extra --set arguments; the default build-tree
// plugins are found without TRIBOSIM_PLUGIN_PATH.
Run run_point(const std::string& name, const std::string& workflow, double load, double speed,
              const std::string& extra) {
    const std::string out = fresh_directory("transition_" + name) + "/run";
    std::ostringstream sweep;
    sweep << "sweep={\"grid\": {\"parameters.speed\": [" << speed << "]}}";
    std::ostringstream args;
    args << "run " << shell_quote(workflow) << " --quiet --out " << shell_quote(out) << " --set "
         << shell_quote(sweep.str()) << " --set parameters.load=" << load << extra;
    CliResult result = run_tribosim(args.str(), "");
    INFO(result.output);
    REQUIRE(result.exit_code == 0);
    const std::string point = out + "/points/point_0000";
    Run run;
    run.summary = json::parse(read_file(point + "/summary.json"));
    if (std::filesystem::exists(point + "/series.csv")) run.series = read_csv_rows(point + "/series.csv");
    return run;
}

double series_max(const Run& run, const std::string& column) {
    double best = -1e300;
    for (const auto& row : run.series) best = std::max(best, row.at(column));
    return best;
}

bool listed(const json& list, const std::string& node) {
    for (const auto& item : list)
        if ((item.is_string() && item == node) || (item.is_object() && item["node"] == node)) return true;
    return false;
}

}  // namespace

TEST_CASE("Paper C Fig. 5: wear lowers the maximum temperature, which falls at constant load; wear widens the contact",
          "[transition][paper_c]") {
    // 600 N, 1.25 m/s, k = 1.2e-6 mm^3/(N m): ramp 150 N/s for 4 s, then 4 s at constant load
    const std::string loop = reduced(40) + " --set loop.duration=8";
    const Run worn = run_point("fig5_wear", kPaperC, 600, 1.25, loop);
    const Run unworn = run_point("fig5_nowear", kPaperC, 600, 1.25, loop + " --set parameters.wear_coefficient=0");
    REQUIRE(worn.series.size() == 40);
    REQUIRE(unworn.series.size() == 40);

    const double worn_max = series_max(worn, "thermal.max_temperature");
    const double unworn_max = series_max(unworn, "thermal.max_temperature");
    INFO("max temperature with wear " << worn_max << " K, without " << unworn_max << " K");
    CHECK(worn_max < unworn_max - 5.0);

    // at constant load (t > 4 s) the worn contact cools: last increment below the end of the ramp
    double at_full_load = 0.0;
    for (const auto& row : worn.series)
        if (row.at("load") >= 600.0 - 1e-9) {
            at_full_load = row.at("thermal.max_temperature");
            break;
        }
    const double last = worn.series.back().at("thermal.max_temperature");
    INFO("with wear: " << at_full_load << " K when the load is reached, " << last << " K at the end");
    CHECK(last < at_full_load - 1.0);

    // wear widens the contact (Paper C Table 4: 348-384 um measured vs 129-186 um unworn)
    const double worn_width = worn.summary["scalars"]["contact.contact_width"].get<double>();
    const double unworn_width = unworn.summary["scalars"]["contact.contact_width"].get<double>();
    INFO("contact width with wear " << worn_width << " m, without " << unworn_width << " m");
    CHECK(worn_width > 1.5 * unworn_width);
    CHECK(worn.summary["scalars"]["wear.wear_volume"].get<double>() > 0.0);
    CHECK(unworn.summary["scalars"]["wear.wear_volume"].get<double>() == 0.0);
}

TEST_CASE("Paper C criterion: more than 10 % of the contact above T_crit at a high speed, not at a low one",
          "[transition][paper_c]") {
    const Run slow = run_point("criterion_slow", kPaperC, 600, 0.5, reduced(30));
    const Run fast = run_point("criterion_fast", kPaperC, 600, 6.0, reduced(30));
    INFO("area fraction above T_crit: " << slow.summary["scalars"]["criterion.area_fraction_above"] << " at 0.5 m/s, "
                                        << fast.summary["scalars"]["criterion.area_fraction_above"] << " at 6 m/s");
    CHECK(slow.summary["scalars"]["criterion.failed"].get<double>() == 0.0);
    CHECK(fast.summary["scalars"]["criterion.failed"].get<double>() == 1.0);
    CHECK(fast.summary["scalars"]["criterion.first_failed_increment"].get<double>() >= 0.0);
    CHECK(series_max(fast, "thermal.max_temperature") > series_max(slow, "thermal.max_temperature"));
}

TEST_CASE("Only the effects a scene calls for: the contact width alone does not run the thermal model",
          "[transition][pruning]") {
    const Run run = run_point("width_only", kPaperC, 600, 1.25,
                              reduced(10) + " --set 'outputs={\"scalars\": [\"contact.contact_width\"]}'");
    const json& summary = run.summary;
    INFO(summary.dump(1));
    CHECK(listed(summary["nodes_run"], "contact"));
    for (const char* node : {"thermal", "criterion", "blok"}) {
        CHECK(listed(summary["nodes_skipped"], node));
        CHECK_FALSE(listed(summary["nodes_run"], node));
    }
    CHECK_FALSE(summary["timings"].contains("thermal"));
    CHECK(summary["scalars"]["contact.contact_width"].get<double>() > 0.0);
}

TEST_CASE("Only the effects a scene calls for: subsurface stress runs only for severe wear", "[transition][pruning]") {
    // Paper C with a stress node added but no severe wear: nothing reads the stresses
    const std::string stress =
        " --set 'nodes.stress={\"plugin\": \"stress.love\", \"params\": {\"body\": \"pin\", \"max_depth\": 1e-5}}'";
    const Run mild = run_point("no_severe", kPaperC, 600, 1.25, reduced(10) + stress);
    INFO(mild.summary.dump(1));
    CHECK(listed(mild.summary["nodes_skipped"], "stress"));
    CHECK_FALSE(mild.summary["timings"].contains("stress"));

    // Paper D removes the volume above yield where the layer failed: the stresses are computed
    const Run severe = run_point("severe", kPaperD, 750, 1.1, reduced(10));
    INFO(severe.summary.dump(1));
    CHECK(listed(severe.summary["nodes_run"], "stress"));
    CHECK(listed(severe.summary["nodes_run"], "severe_wear"));
    CHECK(severe.summary["convergence"]["coupling.0"]["converged"] == true);
}
