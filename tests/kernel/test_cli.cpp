// Requirements: bad input gives one clear message naming the file and key with exit code 2;
// runtime failures exit 1 without results; non-convergence exits 3 and says so; run folders
// are complete or absent and never overwritten without --force; summary.json, series.csv and
// fields/*.npy are written as docs/workflows.md says; only needed nodes run; every command
// answers --help; `tribosim plugins` describes a plugin's schema and io. (docs/workflows.md)
#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>

#include "cli.hpp"
#include "output.hpp"

using namespace tribosim::testing;
using json = nlohmann::json;
namespace fs = std::filesystem;

namespace {

const std::string kWorkflows = TRIBOSIM_TEST_WORKFLOWS;
const std::string kPlugins = TRIBOSIM_TEST_PLUGIN_DIR;

std::string workflow(const std::string& name) {
    return shell_quote(kWorkflows + "/" + name);
}

json read_json(const std::string& path) {
    return json::parse(read_file(path));
}

void write_text_file(const std::string& path, const std::string& text) {
    std::ofstream out(path, std::ios::binary);
    out << text;
}

// Reads a little-endian float64 .npy written by tribosim: returns (shape, values).
std::pair<std::vector<long>, std::vector<double>> read_npy(const std::string& path) {
    std::string bytes = read_file(path);
    REQUIRE(bytes.substr(1, 5) == "NUMPY");
    unsigned length = static_cast<unsigned char>(bytes[8]) | (static_cast<unsigned char>(bytes[9]) << 8);
    std::string header = bytes.substr(10, length);
    REQUIRE(header.find("'descr': '<f8'") != std::string::npos);
    REQUIRE((10 + length) % 64 == 0);
    std::vector<long> shape;
    auto open = header.find('('), close = header.find(')');
    std::string dims = header.substr(open + 1, close - open - 1);
    std::size_t pos = 0;
    while (pos < dims.size()) {
        auto comma = dims.find(',', pos);
        std::string part = dims.substr(pos, comma == std::string::npos ? std::string::npos : comma - pos);
        if (part.find_first_not_of(' ') != std::string::npos) shape.push_back(std::stol(part));
        if (comma == std::string::npos) break;
        pos = comma + 1;
    }
    std::vector<double> values((bytes.size() - 10 - length) / 8);
    std::memcpy(values.data(), bytes.data() + 10 + length, values.size() * 8);
    return {shape, values};
}

}  // namespace

TEST_CASE("every broken workflow fails with its exit code and names the key") {
    json cases = read_json(kWorkflows + "/cases.json");
    REQUIRE(cases.size() >= 15);
    for (const auto& item : cases) {
        const std::string name = item["name"];
        SECTION(name) {
            std::string command = item.value("command", "validate");
            std::string file = item.value("workflow", "base.json");
            std::string out = fresh_directory("cases") + "/run";
            std::string args = command + " " + workflow(file);
            if (item.contains("set"))
                for (const auto& set : item["set"]) args += " --set " + shell_quote(set.get<std::string>());
            if (command == "run") args += " --quiet --out " + shell_quote(out);
            std::string plugin_path = kPlugins;
            std::string dirs = item.value("plugin_dirs", "");
            if (dirs == "broken") plugin_path += ":" + std::string(TRIBOSIM_BROKEN_PLUGIN_DIR);
            if (dirs == "duplicate") plugin_path += ":" + std::string(TRIBOSIM_DUPLICATE_PLUGIN_DIR);
            CliResult result = run_tribosim(args, plugin_path);
            INFO(result.output);
            CHECK(result.exit_code == item["exit"].get<int>());
            for (const auto& fragment : item["contains"])
                CHECK_THAT(result.output, Catch::Contains(fragment.get<std::string>()));
            CHECK(result.output.find("Segmentation") == std::string::npos);
            if (item.value("no_output", false)) {
                CHECK_FALSE(fs::exists(out));
                for (const auto& entry : fs::directory_iterator(fs::path(out).parent_path()))
                    CHECK(entry.path().filename().string().find("partial") == std::string::npos);
            }
            if (item.contains("status")) {
                REQUIRE(fs::exists(out + "/summary.json"));
                CHECK(read_json(out + "/summary.json")["status"] == item["status"]);
            }
        }
    }
}

TEST_CASE("an increment run writes a complete run folder") {
    std::string out = fresh_directory("increments") + "/run";
    CliResult result = run_tribosim("run " + workflow("base.json") + " --quiet --out " + shell_quote(out), kPlugins);
    INFO(result.output);
    REQUIRE(result.exit_code == 0);
    CHECK_THAT(result.output, Catch::Contains(out));
    json summary = read_json(out + "/summary.json");
    for (const char* key : {"status", "scalars", "timings", "convergence", "nodes_run", "nodes_skipped", "versions"})
        CHECK(summary.contains(key));
    CHECK(summary["status"] == "ok");
    CHECK(summary["versions"]["plugins"].contains("contact.test_linear"));
    CHECK(summary["versions"]["fftw"].get<std::string>().find("fftw") != std::string::npos);
    // ramp 100 N/s to 100 N over 10 increments: dt = 0.1 s, loads 10, 20, ..., 100 N
    CHECK(summary["scalars"]["contact.load"].get<double>() == Approx(100.0));
    // cumulative wear: rate * sum(F_i * ds), ds = 2 m/s * 0.1 s
    CHECK(summary["scalars"]["wear.depth"].get<double>() == Approx(1e-12 * 0.2 * 550.0).epsilon(1e-12));
    // the contact reads the wear depth lagged: in the last increment it saw increments 0..8
    CHECK(summary["scalars"]["contact.wear_seen"].get<double>() == Approx(1e-12 * 0.2 * 450.0).epsilon(1e-12));
    CHECK(summary["scalars"]["limit.failed"].get<double>() == 0.0);
    CHECK(summary["convergence"]["contact"]["converged"] == true);

    std::string series = read_file(out + "/series.csv");
    CHECK(std::count(series.begin(), series.end(), '\n') == 11);
    CHECK_THAT(series, Catch::StartsWith("increment,time,load,sliding_distance,"));
    CHECK_THAT(series, Catch::Contains("9,1,100,2,"));

    auto [shape, values] = read_npy(out + "/fields/pressure.npy");
    REQUIRE(shape == std::vector<long>{8, 8});
    for (double v : values) CHECK(v == Approx(100.0 / 1e-6));
    CHECK(fs::exists(out + "/workflow.json"));
    CHECK(fs::exists(out + "/log.txt"));
    CHECK(read_file(out + "/figures/pressure.png").substr(1, 3) == "PNG");
    CHECK(read_json(out + "/workflow.json")["nodes"]["limit"]["params"]["threshold"].get<double>() == Approx(1.5e8));

    SECTION("an existing folder is not overwritten without --force") {
        auto before = read_file(out + "/summary.json");
        CliResult again = run_tribosim(
            "run " + workflow("base.json") + " --quiet --set parameters.load=50 --out " + shell_quote(out), kPlugins);
        CHECK(again.exit_code == 2);
        CHECK_THAT(again.output, Catch::Contains("exists"));
        CHECK(read_file(out + "/summary.json") == before);
        CliResult forced = run_tribosim(
            "run " + workflow("base.json") + " --quiet --force --set parameters.load=50 --out " + shell_quote(out),
            kPlugins);
        CHECK(forced.exit_code == 0);
        CHECK(read_json(out + "/summary.json")["scalars"]["contact.load"].get<double>() == Approx(50.0));
    }
}

TEST_CASE("--force replaces only a tribosim run folder; --out takes trailing slashes and dot paths") {
    const std::string root = fresh_directory("force_marker");
    const std::string run = "run " + workflow("base.json") + " --quiet --set parameters.load=50";

    SECTION("a directory tribosim did not write is never replaced, not even with --force") {
        const std::string other = root + "/not_a_run";
        fs::create_directories(other);
        write_text_file(other + "/keep.txt", "data of somebody else");
        CliResult forced = run_tribosim(run + " --force --out " + shell_quote(other), kPlugins);
        CHECK(forced.exit_code == 2);
        CHECK_THAT(forced.output, Catch::Contains("not a tribosim run folder"));
        CHECK(read_file(other + "/keep.txt") == "data of somebody else");
    }
    SECTION("a trailing slash names the folder; the run folder carries the marker and --force replaces it") {
        const std::string out = root + "/with_slash";
        CliResult first = run_tribosim(run + " --out " + shell_quote(out + "/"), kPlugins);
        INFO(first.output);
        REQUIRE(first.exit_code == 0);
        CHECK(fs::exists(out + "/summary.json"));
        CHECK(fs::exists(out + "/.tribosim-run"));
        CliResult again = run_tribosim(run + " --force --out " + shell_quote(out + "/"), kPlugins);
        CHECK(again.exit_code == 0);
        CHECK(fs::exists(out + "/summary.json"));
    }
    SECTION("a path through '..' and '.' names the folder it leads to") {
        const std::string out = root + "/sub/../dotted/.";
        CliResult result = run_tribosim(run + " --out " + shell_quote(out), kPlugins);
        INFO(result.output);
        REQUIRE(result.exit_code == 0);
        CHECK(fs::exists(root + "/dotted/summary.json"));
    }
}

TEST_CASE("only the nodes a requested output needs run; the summary says why the others did not") {
    std::string out = fresh_directory("pruning") + "/run";
    CliResult result =
        run_tribosim("run " + workflow("base.json") +
                         " --quiet --set 'outputs={\"scalars\": [\"contact.load\"]}' --out " + shell_quote(out),
                     kPlugins);
    INFO(result.output);
    REQUIRE(result.exit_code == 0);
    json summary = read_json(out + "/summary.json");
    auto run = summary["nodes_run"];
    CHECK(std::find(run.begin(), run.end(), "contact") != run.end());
    CHECK(std::find(run.begin(), run.end(), "wear") != run.end());  // its wear depth shapes later increments
    REQUIRE(summary["nodes_skipped"].size() == 1);
    CHECK(summary["nodes_skipped"][0]["node"] == "limit");
    CHECK_THAT(summary["nodes_skipped"][0]["reason"].get<std::string>(), Catch::Contains("no requested output"));
    CHECK_FALSE(summary["scalars"].contains("limit.failed"));

    std::string single = fresh_directory("pruning_single") + "/run";
    result = run_tribosim("run " + workflow("base.json") +
                              " --quiet --set 'loop={\"type\": \"single\", \"load\": 10}' "
                              "--set 'outputs={\"scalars\": [\"contact.load\"]}' --out " +
                              shell_quote(single),
                          kPlugins);
    REQUIRE(result.exit_code == 0);
    summary = read_json(single + "/summary.json");
    CHECK(summary["nodes_run"] == json::array({"bottom", "top", "contact"}));
    CHECK(summary["nodes_skipped"].size() == 2);
}

TEST_CASE("a node with nothing to do is skipped and the summary says why") {
    std::string out = fresh_directory("skip") + "/run";
    CliResult result =
        run_tribosim("run " + workflow("base.json") +
                         " --quiet --set 'loop={\"type\": \"single\", \"load\": 0}' --out " + shell_quote(out),
                     kPlugins);
    REQUIRE(result.exit_code == 0);
    json summary = read_json(out + "/summary.json");
    bool found = false;
    for (const auto& skipped : summary["nodes_skipped"])
        if (skipped["node"] == "limit") found = skipped["reason"] == "no load";
    CHECK(found);
}

TEST_CASE("a coupled group iterates to its fixed point; relaxation tames an oscillating one") {
    // mu = 0.4 + b (300 + a mu)  ->  mu* = (0.4 + 300 b) / (1 - a b)
    auto fixed_point = [](double a, double b) { return (0.4 + 300 * b) / (1 - a * b); };
    std::string out = fresh_directory("coupled") + "/run";
    CliResult result = run_tribosim("run " + workflow("coupled.json") + " --quiet --out " + shell_quote(out), kPlugins);
    INFO(result.output);
    REQUIRE(result.exit_code == 0);
    json summary = read_json(out + "/summary.json");
    CHECK(summary["scalars"]["friction.value"].get<double>() == Approx(fixed_point(100, -0.001)).epsilon(1e-8));
    CHECK(summary["convergence"]["coupling.0"]["converged"] == true);

    // a b = -1.5: plain iteration diverges (see cases.json); relaxation 0.5 gives the factor -0.25
    std::string relaxed = fresh_directory("coupled_relaxed") + "/run";
    result = run_tribosim("run " + workflow("coupled.json") +
                              " --quiet --set parameters.b=-0.015 --set parameters.relaxation=0.5 --out " +
                              shell_quote(relaxed),
                          kPlugins);
    INFO(result.output);
    REQUIRE(result.exit_code == 0);
    summary = read_json(relaxed + "/summary.json");
    CHECK(summary["scalars"]["friction.value"].get<double>() == Approx(fixed_point(100, -0.015)).epsilon(1e-6));
}

TEST_CASE("sweeps: a cartesian grid and a bisection for the transition") {
    std::string grid = fresh_directory("sweep_grid") + "/run";
    CliResult result = run_tribosim("run " + workflow("base.json") +
                                        " --quiet --threads 2 --set 'sweep={\"grid\": {\"parameters.load\": [50, 200], "
                                        "\"parameters.rate\": [0, 1e-12]}}'"
                                        " --out " +
                                        shell_quote(grid),
                                    kPlugins);
    INFO(result.output);
    REQUIRE(result.exit_code == 0);
    std::string csv = read_file(grid + "/sweep.csv");
    CHECK(std::count(csv.begin(), csv.end(), '\n') == 5);
    CHECK_THAT(csv, Catch::StartsWith("point,parameters.load,parameters.rate,status,seconds"));
    CHECK_THAT(csv, Catch::Contains("limit.failed"));
    CHECK(fs::exists(grid + "/points/point_0003/summary.json"));

    // mean pressure F / (1 mm^2) exceeds 1.5e8 Pa above F = 150 N (constant load program)
    std::string bisect = fresh_directory("sweep_bisect") + "/run";
    result = run_tribosim(
        "run " + workflow("base.json") +
            " --quiet --set 'loop={\"type\": \"single\", \"load\": \"$load\"}'"
            " --set 'sweep={\"bisect\": {\"path\": \"parameters.load\", \"low\": 10, \"high\": 400, "
            "\"resolution\": 0.5, \"until\": \"limit.failed\"}, \"over\": {\"parameters.rate\": [0, 1e-12]}}'"
            " --out " +
            shell_quote(bisect),
        kPlugins);
    INFO(result.output);
    REQUIRE(result.exit_code == 0);
    std::string transition = read_file(bisect + "/transition.csv");
    INFO(transition);
    auto line = transition.substr(transition.find('\n') + 1);
    double value = std::stod(line.substr(line.find(',') + 1));
    CHECK(value == Approx(150.0).margin(0.5));
    CHECK_THAT(transition, Catch::Contains("yes"));
    CHECK_THAT(read_file(bisect + "/figures/transition.svg"), Catch::Contains("<svg"));

    // In an increment loop a point fails when the criterion fails at any increment, and its loop
    // stops there: ramp 100 N/s over 10 increments to F fails once the ramp passes 150 N.
    std::string ramp = fresh_directory("sweep_bisect_ramp") + "/run";
    result = run_tribosim(
        "run " + workflow("base.json") +
            " --quiet --set 'sweep={\"bisect\": {\"path\": \"parameters.load\", \"low\": 100, \"high\": 400, "
            "\"resolution\": 1, \"until\": \"limit.failed\"}}'"
            " --out " +
            shell_quote(ramp),
        kPlugins);
    INFO(result.output);
    REQUIRE(result.exit_code == 0);
    json high = read_json(ramp + "/points/line_00/eval_01/summary.json");  // F = 400 N
    CHECK(high["scalars"]["limit.failed"].get<double>() == 1.0);
    CHECK(high["increments"].get<int>() < 10);
    CHECK_THAT(high["stopped_early"].get<std::string>(), Catch::Contains("limit.failed"));
    std::string ramp_transition = read_file(ramp + "/transition.csv");
    auto ramp_line = ramp_transition.substr(ramp_transition.find('\n') + 1);
    // the ramp reaches 150 N only when F >= 150 N (t = F / 100 N/s at the last increment)
    CHECK(std::stod(ramp_line.substr(ramp_line.find(',') + 1)) == Approx(150.0).margin(1.0));
}

TEST_CASE("a sweep or variants set to null run the workflow as one point") {
    CliResult result = run_tribosim(
        "validate " + workflow("base.json") + " --set 'sweep={\"grid\": {\"parameters.load\": [1]}}' --set sweep=null",
        kPlugins);
    INFO(result.output);
    CHECK(result.exit_code == 0);
}

TEST_CASE("variants run side by side") {
    std::string out = fresh_directory("variants") + "/run";
    CliResult result = run_tribosim("run " + workflow("base.json") +
                                        " --quiet --set 'variants={\"no_wear\": {\"parameters.rate\": 0}, "
                                        "\"double\": {\"parameters.rate\": 2e-12}}' --out " +
                                        shell_quote(out),
                                    kPlugins);
    INFO(result.output);
    REQUIRE(result.exit_code == 0);
    std::string csv = read_file(out + "/variants.csv");
    CHECK_THAT(csv, Catch::Contains("no_wear,ok"));
    CHECK_THAT(csv, Catch::Contains("double,ok"));
    json doubled = read_json(out + "/variants/double/summary.json");
    CHECK(doubled["scalars"]["wear.depth"].get<double>() == Approx(2e-12 * 0.2 * 550.0));
}

TEST_CASE("plugins are listed with kinds, versions and parameter schemas with units") {
    CliResult result = run_tribosim("plugins --json", kPlugins);
    REQUIRE(result.exit_code == 0);
    json listing = json::parse(result.output);
    bool found = false;
    for (const auto& plugin : listing["plugins"])
        if (plugin["name"] == "wear.test_uniform") {
            found = true;
            CHECK(plugin["kind"] == "wear");
            CHECK(plugin["parameters"][0]["unit"] == "m/(N m)");
            CHECK(plugin["parameters"][0]["default"].get<double>() == 1e-9);
        }
    CHECK(found);
    CliResult graph = run_tribosim("graph " + workflow("base.json"), kPlugins);
    CHECK(graph.exit_code == 0);
    CHECK_THAT(graph.output, Catch::Contains("\"contact\" -> \"wear\""));
}

TEST_CASE("the CLI rejects unknown commands and options with usage") {
    CHECK(run_tribosim("runn x.json").exit_code == 2);
    CHECK_THAT(run_tribosim("runn x.json").output, Catch::Contains("did you mean 'run'"));
    CHECK(run_tribosim("run " + workflow("base.json") + " --thread 2", kPlugins).exit_code == 2);
    CHECK(run_tribosim("validate /nonexistent.json").exit_code == 2);
    CHECK_THAT(run_tribosim("validate /nonexistent.json").output, Catch::Contains("/nonexistent.json"));
}

TEST_CASE("every subcommand answers --help and -h with its usage, and does nothing else") {
    const std::string dir = fresh_directory("help");
    for (const std::string command : {"run", "validate", "plugins", "graph", "bench", "new-plugin"}) {
        for (const std::string flag : {"--help", "-h"}) {
            SECTION(command + " " + flag) {
                CliResult result = run_tribosim(command + " " + flag, kPlugins);
                INFO(result.output);
                CHECK(result.exit_code == 0);
                CHECK_THAT(result.output, Catch::StartsWith("usage: tribosim " + command));
                CHECK(result.output.find("error:") == std::string::npos);
            }
        }
    }
    SECTION("help after other arguments, and 'tribosim help COMMAND'") {
        CliResult run =
            run_tribosim("run " + workflow("base.json") + " --out " + shell_quote(dir + "/run") + " --help", kPlugins);
        CHECK(run.exit_code == 0);
        CHECK_THAT(run.output, Catch::Contains("--set PATH=JSON"));
        CHECK_FALSE(fs::exists(dir + "/run"));
        CHECK_THAT(run_tribosim("help validate").output, Catch::StartsWith("usage: tribosim validate"));
        CliResult scaffold = run_tribosim("new-plugin wear my_law --dir " + shell_quote(dir + "/law") + " --help");
        CHECK(scaffold.exit_code == 0);
        CHECK_FALSE(fs::exists(dir + "/law"));
    }
    SECTION("a benchmark's --help describes it instead of running it") {
        for (const std::string flag : {"--help", "-h"}) {
            CliResult result = run_tribosim("bench contact --size 512 " + flag);
            INFO(result.output);
            CHECK(result.exit_code == 0);
            CHECK_THAT(result.output, Catch::StartsWith("usage: tribosim bench contact"));
            CHECK_THAT(result.output, Catch::Contains("Polonsky-Keer"));
            CHECK(result.output.find('{') == std::string::npos);  // no benchmark JSON
        }
    }
}

TEST_CASE("bench running-in runs the running-in study through the kernel and reports one JSON object") {
    const std::string workflow = std::string(TRIBOSIM_SOURCE_DIR) + "/workflows/studies/running_in_rough.json";
    CliResult result = run_tribosim(
        "bench running-in --size 16 --depth 8 --cycles 1 --steps 4 --threads 1 --workflow " + shell_quote(workflow));
    INFO(result.output);
    REQUIRE(result.exit_code == 0);
    const std::size_t start = result.output.find('{'), end = result.output.rfind('}');
    REQUIRE(start != std::string::npos);
    const json report = json::parse(result.output.substr(start, end - start + 1));
    CHECK(report["benchmark"] == "running-in");
    CHECK(report["status"] == "ok");
    CHECK(report["contact_solves"].get<double>() >= 4.0);  // at least one per increment
    CHECK(report["contact_share"].get<double>() > 0.5);    // the SAM solves dominate
    CHECK(report["wear_volume"].get<double>() > 0.0);
    CHECK(report["mean_friction_at_last_peak"].get<double>() > 0.1);
    // a missing workflow is bad input, not a crash
    CHECK(run_tribosim("bench running-in --workflow /no/such.json").exit_code == 2);
}

TEST_CASE("bench map runs the mild-wear map and its transition line and reports one JSON object") {
    const std::string workflow = std::string(TRIBOSIM_SOURCE_DIR) + "/workflows/examples/mild_wear_map.json";
    CliResult result =
        run_tribosim("bench map --size 48 --increments 3 --threads 2 --workflow " + shell_quote(workflow));
    INFO(result.output);
    REQUIRE(result.exit_code == 0);
    const std::size_t start = result.output.find('{'), end = result.output.rfind('}');
    REQUIRE(start != std::string::npos);
    const json report = json::parse(result.output.substr(start, end - start + 1));
    CHECK(report["benchmark"] == "map");
    CHECK(report["map_points"] == 24);                        // 4 loads x 6 speeds
    CHECK(report["transition_evaluations"].get<int>() >= 4);  // at least one per load
    CHECK(std::abs(report["map_share"].get<double>() + report["transition_share"].get<double>() - 1.0) < 1e-3);
    CHECK(report["cpu_seconds"].get<double>() > 0.0);  // the points' processes are counted
    // --no-transition runs the grid alone; bad sizes are refused before anything runs
    const json grid_only = json::parse([&] {
        CliResult r =
            run_tribosim("bench map --size 48 --increments 2 --no-transition --workflow " + shell_quote(workflow));
        return r.output.substr(r.output.find('{'), r.output.rfind('}') - r.output.find('{') + 1);
    }());
    CHECK(grid_only["transition_evaluations"] == 0);
    CHECK(run_tribosim("bench map --size 99999999999999999999").exit_code == 2);
    CHECK(run_tribosim("bench map --size 8").exit_code == 2);
    // every benchmark bounds its sizes before it allocates (3e9 would wrap an int)
    for (const char* command :
         {"bench contact --size 3000000000", "bench sam --size 3000000000", "bench surfaces --size 3000000000",
          "bench thermal --size 3000000000", "bench running-in --size 3000000000", "bench sam --depth 0",
          "bench stress --size 3000000000", "bench contact --threads 0"})
        CHECK(run_tribosim(command).exit_code == 2);
}

TEST_CASE("tribosim surface: statistics, spectra and figures of a topography file") {
    const std::string dir = fresh_directory("surface_command");
    // a sinusoid along x, constant along y, whole periods: Sq = A / sqrt(2), all 1-D power at q = 2 pi m / L
    const int nx = 64, ny = 32, m = 4;
    const double amplitude = 2e-7, pixel = 1e-6;
    tribosim::Field height(nx, ny);
    for (int i = 0; i < nx; ++i)
        for (int j = 0; j < ny; ++j) height(i, j) = amplitude * std::sin(2.0 * M_PI * m * i / nx);
    tribosim::kernel::write_npy(dir + "/wave.npy", height);
    CliResult result = run_tribosim("surface " + shell_quote(dir + "/wave.npy") +
                                    " --pixel-size 1e-6 --form none --out " + shell_quote(dir + "/wave"));
    INFO(result.output);
    REQUIRE(result.exit_code == 0);
    CHECK_THAT(result.output, Catch::Contains("Sdr"));
    std::ifstream in(dir + "/wave/statistics.json");
    const json summary = json::parse(in);
    CHECK(summary["statistics"]["rq"]["value"].get<double>() == Approx(amplitude / std::sqrt(2.0)).epsilon(1e-12));
    CHECK(summary["statistics"]["rq"]["iso_25178"] == "Sq");
    CHECK(summary["statistics"]["skewness"]["value"].get<double>() == Approx(0.0).margin(1e-9));
    CHECK(summary["statistics"]["kurtosis"]["value"].get<double>() == Approx(1.5).epsilon(1e-9));  // of a sine
    // Parseval on the 1-D spectrum along x, its peak at the sinusoid's wavenumber
    std::ifstream psd(dir + "/wave/psd_x.csv");
    std::string line;
    std::getline(psd, line);
    double power = 0.0, peak = 0.0, peak_q = 0.0;
    const double dq = 2.0 * M_PI / (nx * pixel);
    while (std::getline(psd, line)) {
        const double q = std::stod(line.substr(0, line.find(','))), c = std::stod(line.substr(line.rfind(',') + 1));
        power += c * dq;
        if (c > peak) peak = c, peak_q = q;
    }
    CHECK(power == Approx(amplitude * amplitude / 2.0).epsilon(1e-9));
    CHECK(peak_q == Approx(m * dq).epsilon(1e-9));
    for (const char* figure : {"psd_radial.svg", "psd_axes.svg", "acf.svg", "height.svg"})
        CHECK(std::filesystem::exists(dir + "/wave/figures/" + figure));
    // an existing result is kept without --force; bad input is exit 2 naming the option or file
    CHECK(run_tribosim("surface " + shell_quote(dir + "/wave.npy") + " --pixel-size 1e-6 --out " +
                       shell_quote(dir + "/wave"))
              .exit_code == 2);
    CliResult no_pixel =
        run_tribosim("surface " + shell_quote(dir + "/wave.npy") + " --out " + shell_quote(dir + "/x"));
    CHECK(no_pixel.exit_code == 2);
    CHECK_THAT(no_pixel.output, Catch::Contains("--pixel-size"));
    CHECK(run_tribosim("surface /no/such/file.x3p").exit_code == 2);
    CHECK(run_tribosim("surface " + shell_quote(dir + "/wave.npy") + " --pixel-size 1e-6 --form cone --out " +
                       shell_quote(dir + "/y"))
              .exit_code == 2);
    // the shipped X3P ball (1.1 % missing points): refused without a fill, its radius with --form sphere
    const std::string ball = std::string(TRIBOSIM_SOURCE_DIR) + "/workflows/examples/data/ball_10mm_rough.x3p";
    CliResult refused = run_tribosim("surface " + shell_quote(ball) + " --out " + shell_quote(dir + "/ball0"));
    CHECK(refused.exit_code == 2);
    CHECK_THAT(refused.output, Catch::Contains("not measured"));
    REQUIRE(run_tribosim("surface " + shell_quote(ball) + " --form sphere --fill harmonic --out " +
                         shell_quote(dir + "/ball"))
                .exit_code == 0);
    std::ifstream ball_in(dir + "/ball/statistics.json");
    const json ball_summary = json::parse(ball_in);
    CHECK(ball_summary["format"] == "x3p");
    CHECK(ball_summary["form_radius"].get<double>() == Approx(9.6726e-3).epsilon(1e-4));  // as surface.measured
    CHECK(ball_summary["statistics"]["rq"]["value"].get<double>() ==
          Approx(50e-9).epsilon(0.05));  // the 50 nm roughness
}

TEST_CASE("bench stress: the shared-transform stress equals the per-component scheme") {
    CliResult result = run_tribosim("bench stress --size 24 --layers 3 --repeats 1 --line");
    INFO(result.output);
    REQUIRE(result.exit_code == 0);
    const json report = json::parse(result.output.substr(result.output.find('{')));
    CHECK(report["max_difference_vs_former"].get<double>() < 1e-14);
    CHECK(run_tribosim("bench stress --layers 0").exit_code == 2);
}

TEST_CASE("tribosim --help documents --set PATH=JSON and the plugin-path separator") {
    CliResult result = run_tribosim("--help");
    CHECK(result.exit_code == 0);
    CHECK_THAT(result.output, Catch::Contains("--set PATH=JSON"));
    CHECK_THAT(result.output, Catch::Contains("dot path"));
    CHECK_THAT(result.output, Catch::Contains("TRIBOSIM_PLUGIN_PATH, separated by ':'"));
    CHECK_THAT(result.output, Catch::Contains("COMMAND --help"));
}

TEST_CASE("tribosim plugins NAME prints one plugin's schema as text") {
    CliResult result = run_tribosim("plugins wear.test_uniform", kPlugins);
    INFO(result.output);
    REQUIRE(result.exit_code == 0);
    CHECK_THAT(result.output, Catch::StartsWith("wear.test_uniform 1.0.0 (wear)"));
    CHECK_THAT(result.output, Catch::Contains("uniform cumulative wear (test)"));
    CHECK_THAT(result.output, Catch::Contains("rate (number, m/(N m)), default 1e-09"));
    CHECK_THAT(result.output, Catch::Contains("depth per load and sliding distance"));
    CHECK_THAT(result.output, Catch::Contains("reads: pressure"));

    CliResult unknown = run_tribosim("plugins wear.test_unifrm", kPlugins);
    CHECK(unknown.exit_code == 2);
    CHECK_THAT(unknown.output, Catch::Contains("did you mean 'wear.test_uniform'"));
}

TEST_CASE("tribosim plugins --markdown NAME prints the parameter table of the schema") {
    CliResult result = run_tribosim("plugins --markdown surface.test_constant", kPlugins);
    INFO(result.output);
    REQUIRE(result.exit_code == 0);
    CHECK(result.output ==
          "| name | type | unit | default | range | description |\n"
          "|---|---|---|---|---|---|\n"
          "| `body` | body |  | required | a scene body | body that gets the height |\n"
          "| `height` | number | m | `0` | [-1, 1] | height added everywhere |\n"
          "| `shared_table` | string |  | `\"\"` |  | key looked up and stored in the shared tables; empty: none |\n");
    CliResult choices = run_tribosim("plugins --markdown contact.test_linear", kPlugins);
    CHECK_THAT(
        choices.output,
        Catch::Contains("| `fail` | string |  | `\"never\"` | `never`, `configure`, `run`, `converge`, `nan` |"));
    CHECK_THAT(choices.output, Catch::Contains("| `fail_at_increment` | integer | 1 | `0` | [0, 1000000000] |"));
    CliResult missing = run_tribosim("plugins --markdown", kPlugins);
    CHECK(missing.exit_code == 2);
    CHECK_THAT(missing.output, Catch::Contains("needs a plugin NAME"));
}

TEST_CASE("tribosim plugins --json shows what a plugin reads and writes where parameters do not change it") {
    CliResult result = run_tribosim("plugins --json", kPlugins);
    REQUIRE(result.exit_code == 0);
    const json listing = json::parse(result.output);
    std::map<std::string, json> io;
    for (const auto& plugin : listing["plugins"]) io[plugin["name"].get<std::string>()] = plugin["io"];
    // body names of the scene appear as <body1>, <body2>; the 'configure' failure mode is not counted
    CHECK(io["contact.test_linear"] == json::parse(R"({"reads": ["height.<body1>", "height.<body2>"],
        "optional_reads": [], "lagged_reads": ["wear_depth.<body2>"], "writes": ["pressure"], "adds": [],
        "accumulates": []})"));
    CHECK(io["criterion.test_threshold"]["reads"] == json::array({"pressure"}));
    // a required body parameter names the height it adds
    CHECK(io["surface.test_constant"] == "depends on parameters");
    // one plugin alone, as JSON
    CliResult one = run_tribosim("plugins --json contact.test_linear", kPlugins);
    REQUIRE(one.exit_code == 0);
    CHECK(json::parse(one.output)["io"] == io["contact.test_linear"]);
}
