// Running-in (thesis Ch. 4.1-4.2, Papers E and F) end to end through the CLI, on
// tests/workflows/running_in.json: the reduced version of workflows/studies/running_in_rough.json
// (24 x 24 cells of 2 um, 8 layers, 2 load cycles of 4 steps, brittle bulk and NC curve B). It
// asserts the bookkeeping of the loop (the wear law reads the SAM's plastic strain and the SAM
// reads the wear of the previous increment, the removed material loses its eigenstrain, the
// accumulated volume is the sum of the increments) and the thesis's qualitative findings that a
// small case can show: the brittle bulk loses most material in the first cycle, the NC layer
// protects it. The full studies are in docs/validation.md.
#include <catch2/catch.hpp>
#include <cmath>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "cli.hpp"

using namespace tribosim::testing;
using json = nlohmann::json;

namespace {

const std::string kWorkflow = std::string(TRIBOSIM_SOURCE_DIR) + "/tests/workflows/running_in.json";

struct Variant {
    json summary;
    std::vector<std::map<std::string, double>> series;
};

Variant read_variant(const std::string& out, const std::string& name) {
    const std::string folder = out + "/variants/" + name;
    return {json::parse(read_file(folder + "/summary.json")), read_csv_rows(folder + "/series.csv")};
}

}  // namespace

TEST_CASE("running-in: SAM contact, layer-balance friction and plastic-strain wear in load cycles") {
    const std::string out = fresh_directory("running_in") + "/run";
    CliResult result = run_tribosim("run " + shell_quote(kWorkflow) + " --quiet --threads 2 --out " + shell_quote(out));
    INFO(result.output);
    REQUIRE(result.exit_code == 0);
    const Variant brittle = read_variant(out, "base");
    const Variant nc = read_variant(out, "nc_b");
    REQUIRE(brittle.summary["status"] == "ok");
    REQUIRE(nc.summary["status"] == "ok");
    const int steps = 4, cycles = 2;
    REQUIRE(brittle.series.size() == static_cast<std::size_t>(steps * cycles));

    for (const Variant* variant : {&brittle, &nc}) {
        double previous = 0.0, removed_cuboids = 0.0;
        for (std::size_t n = 0; n < variant->series.size(); ++n) {
            const auto& row = variant->series[n];
            INFO("increment " << n);
            // the accumulated volume is the sum of the increments' volumes, never decreasing
            const double volume = row.at("wear.wear_volume");
            CHECK(
                volume ==
                Approx(previous + row.at("wear.removed_volume")).epsilon(1e-8).margin(1e-30));  // 10 digits in the CSV
            CHECK(volume >= previous);
            previous = volume;
            removed_cuboids += row.at("contact.removed_cuboids");
            // unloaded: no contact, the layer keeps its balance (mu_low)
            if (row.at("load") == 0.0) {
                CHECK(row.at("contact.max_pressure") == 0.0);
                CHECK(row.at("friction.mean_friction") == Approx(0.1).epsilon(1e-12));
                CHECK(row.at("wear.removed_volume") == 0.0);
            }
        }
        // material worn in one increment loses its eigenstrain in the SAM in a later one
        if (previous > 0.0) CHECK(removed_cuboids > 0.0);
    }
    // brittle bulk (eps_eq,max 0.2 %): worn in the first cycle, much less in the second
    // (Paper E l.2240: most material lost in the first cycles)
    const double first_cycle = brittle.series[steps - 1].at("wear.wear_volume");
    const double second_cycle = brittle.series.back().at("wear.wear_volume") - first_cycle;
    CHECK(first_cycle > 0.0);
    CHECK(second_cycle < 0.5 * first_cycle);
    // the NC layer of curve B (2 %) loses less than the brittle bulk (Ch. 4.2, Paper F)
    CHECK(nc.series.back().at("wear.wear_volume") < 0.5 * brittle.series.back().at("wear.wear_volume"));
    // k = W / (F_max s): s is one 48 um domain length per cycle
    const double k = brittle.summary["scalars"]["wear.specific_wear_rate"].get<double>();
    CHECK(k == Approx(brittle.series.back().at("wear.wear_volume") / (0.35 * cycles * 48e-6)).epsilon(1e-9));
}
