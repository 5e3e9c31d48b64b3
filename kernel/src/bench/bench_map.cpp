// Mild-wear map (thesis Ch. 4.5, Paper H): one run of the map workflow (default
// workflows/examples/mild_wear_map.json: 4 loads x 6 speeds and the transition line bisected per
// load) through the kernel as `tribosim run` does, on `--size` x `--size` cells over the same
// 480 um domain, with `--increments` increments per point. Points run in child processes, so the
// CPU time is this process's plus its waited children's (bench::run_job_timed). Reports wall and CPU time, the number
// of map points and transition evaluations, seconds per point, the share of the map grid and of the bisection, and
// where the points' time goes (per node, summed over the map points' summaries).
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "../job.hpp"
#include "../json_util.hpp"
#include "bench.hpp"
#include "tribosim/errors.hpp"

namespace {

namespace fs = std::filesystem;
using tribosim::kernel::json;

// Rows of a CSV file with a header: the number of data rows and the sum of the "seconds" column.
struct CsvTally {
    long long rows = 0;
    double seconds = 0.0;
};

CsvTally tally(const fs::path& path) {
    CsvTally result;
    std::ifstream in(path);
    std::string header, line;
    if (!std::getline(in, header)) return result;
    std::vector<std::string> names;
    std::istringstream head(header);
    for (std::string name; std::getline(head, name, ',');) names.push_back(name);
    while (std::getline(in, line)) {
        if (line.empty()) continue;
        ++result.rows;
        std::istringstream values(line);
        std::string value;
        for (std::size_t column = 0; std::getline(values, value, ','); ++column)
            if (column < names.size() && names[column] == "seconds" && !value.empty())
                result.seconds += std::stod(value);
    }
    return result;
}

// Per-node seconds summed over every point folder's summary.json below `folder`.
void add_node_times(const fs::path& folder, std::map<std::string, double>& nodes) {
    std::error_code error;
    if (!fs::is_directory(folder, error)) return;
    for (const auto& entry : fs::recursive_directory_iterator(folder, error)) {
        if (entry.path().filename() != "summary.json") continue;
        std::ifstream in(entry.path());
        const json summary = json::parse(in, nullptr, false);
        if (summary.is_discarded() || !summary.contains("timings")) continue;
        for (const auto& [node, seconds] : summary["timings"].items())
            if (seconds.is_number()) nodes[node] += seconds.get<double>();
    }
}

int bench_map(const tribosim::bench::Options& options) {
    using namespace tribosim::kernel;
    const fs::path workflow = options.text("workflow", "workflows/examples/mild_wear_map.json");
    const long long size = options.integer("size", 160, 16, 2048);
    const long long increments = options.integer("increments", 100, 1, 100000);
    const long long threads = options.integer("threads", 2, 1, 1024);
    const double domain = options.number("domain", 480e-6);
    const bool transition = !options.flag("no-transition");
    if (!(domain > 0.0 && domain < 1.0)) throw tribosim::InputError("--domain", "must be in (0, 1) m");
    if (!fs::is_regular_file(workflow)) {
        std::cerr << "error: " << workflow.string()
                  << ": no such workflow (run from the source tree or give --workflow PATH)\n";
        return 2;
    }
    std::random_device entropy;
    const fs::path out = fs::temp_directory_path() / ("tribosim-bench-map-" + std::to_string(entropy()));

    JobOptions job;
    job.workflow = workflow;
    job.out = out;
    job.threads = static_cast<int>(threads);
    job.quiet = true;
    job.log_level = "warn";
    char pixel[64];
    std::snprintf(pixel, sizeof pixel, "%.17g", domain / static_cast<double>(size));
    std::vector<std::string> overrides = {"parameters.grid_points=" + std::to_string(size),
                                          std::string("parameters.pixel_size=") + pixel,
                                          "parameters.increments=" + std::to_string(increments)};
    if (!transition) overrides.emplace_back("sweep.map.transition=null");
    for (const std::string& text : overrides) job.overrides.push_back(parse_override(text));

    const tribosim::bench::JobTiming timing = tribosim::bench::run_job_timed(job);
    const int code = timing.exit_code;
    const double wall = timing.wall_seconds, cpu = timing.cpu_seconds;

    const CsvTally map_points = tally(out / "sweep.csv");
    const CsvTally evaluations = tally(out / "transition" / "evaluations.csv");
    std::map<std::string, double> nodes;
    add_node_times(out / "points", nodes);
    std::error_code ignored;
    fs::remove_all(out, ignored);

    const double total = nodes.count("total") ? nodes["total"] : 0.0;
    std::ostringstream shares;
    double named = 0.0;
    for (const auto& [node, seconds] : nodes) {
        if (node == "total" || seconds < 1e-3 * total) continue;
        named += seconds;
        char entry[128];
        std::snprintf(entry, sizeof entry, "%s\"%s\": %.4f", shares.tellp() > 0 ? ", " : "", node.c_str(),
                      total > 0.0 ? seconds / total : 0.0);
        shares << entry;
    }
    const long long points = map_points.rows + evaluations.rows;
    const double point_seconds = map_points.seconds + evaluations.seconds;
    std::printf(
        "{\"benchmark\": \"map\", \"workflow\": \"%s\", \"size\": %lld, \"pixel_size\": %s, \"increments\": %lld, "
        "\"threads\": %lld, \"transition\": %s, \"exit_code\": %d, \"wall_seconds\": %.4g, \"cpu_seconds\": %.4g, "
        "\"target_wall_seconds\": 300, \"map_points\": %lld, \"transition_evaluations\": %lld, "
        "\"point_seconds_sum\": %.4g, \"seconds_per_point\": %.4g, \"wall_per_point\": %.4g, "
        "\"map_share\": %.4f, \"transition_share\": %.4f, \"parallel_efficiency\": %.4f, "
        "\"node_shares_of_map_points\": {%s}, \"kernel_share_of_map_points\": %.4f, \"peak_memory_bytes\": %lld}\n",
        workflow.string().c_str(), size, pixel, increments, threads, transition ? "true" : "false", code, wall, cpu,
        map_points.rows, evaluations.rows, point_seconds, points > 0 ? point_seconds / points : 0.0,
        points > 0 ? wall / static_cast<double>(points) : 0.0,
        point_seconds > 0.0 ? map_points.seconds / point_seconds : 0.0,
        point_seconds > 0.0 ? evaluations.seconds / point_seconds : 0.0,
        wall > 0.0 ? point_seconds / (wall * static_cast<double>(threads)) : 0.0, shares.str().c_str(),
        total > 0.0 ? (total - named) / total : 0.0, tribosim::bench::peak_memory_bytes());
    return code;
}

}  // namespace

TRIBOSIM_BENCH("map",
               "mild-wear map with its transition line (Paper H): --size N (cells per side over --domain, "
               "default 480e-6 m) --increments I --threads T --no-transition --workflow PATH",
               bench_map);
