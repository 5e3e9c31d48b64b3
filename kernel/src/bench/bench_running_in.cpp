// Running-in (thesis Ch. 4.1-4.2, Papers E and F): one run of the running-in study workflow
// (default workflows/studies/running_in_rough.json, its base variant: brittle bulk) through the
// kernel as `tribosim run` does, on `--size` x `--size` x `--depth` cuboids, `--cycles` load cycles
// of `--steps` steps. The plastic state is carried (warm) from step to step; each step's SAM
// solve starts from the last pressure. Reports wall and CPU time, seconds per increment and per
// SAM contact solve, and where the time goes (contact / friction / wear / kernel), from the run's
// own summary.json.
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <random>
#include <sstream>
#include <string>

#include "../job.hpp"
#include "../json_util.hpp"
#include "bench.hpp"

namespace {

namespace fs = std::filesystem;
using tribosim::kernel::json;

double number_at(const json& object, const std::string& key) {
    return object.contains(key) && object[key].is_number() ? object[key].get<double>() : 0.0;
}

int bench_running_in(const tribosim::bench::Options& options) {
    using namespace tribosim::kernel;
    const fs::path workflow = options.text("workflow", "workflows/studies/running_in_rough.json");
    const long long size = options.integer("size", 64, 8, 1024);
    const long long depth = options.integer("depth", 32, 2, 512);
    const long long cycles = options.integer("cycles", 25, 1, 10000);
    const long long steps = options.integer("steps", 10, 1, 10000);
    const int threads = static_cast<int>(options.integer("threads", 2, 1, 1024));
    if (!fs::is_regular_file(workflow)) {
        std::cerr << "error: " << workflow.string()
                  << ": no such workflow (run from the source tree or give --workflow PATH)\n";
        return 2;
    }
    std::random_device entropy;
    const fs::path out = fs::temp_directory_path() / ("tribosim-bench-running-in-" + std::to_string(entropy()));

    JobOptions job;
    job.workflow = workflow;
    job.out = out;
    job.threads = threads;
    job.quiet = true;
    job.log_level = "warn";
    for (const std::string& text :
         {std::string("variants=null"), "parameters.grid_points=" + std::to_string(size),
          "parameters.depth_points=" + std::to_string(depth), "parameters.cycles=" + std::to_string(cycles),
          "parameters.steps_per_cycle=" + std::to_string(steps), std::string("outputs.fields=[]")})
        job.overrides.push_back(parse_override(text));

    const tribosim::bench::JobTiming timing = tribosim::bench::run_job_timed(job);
    const int code = timing.exit_code;
    const double wall = timing.wall_seconds, cpu = timing.cpu_seconds;

    json summary = json::object();
    if (fs::exists(out / "summary.json")) {
        std::ifstream in(out / "summary.json");
        summary = json::parse(in);
    }
    // the friction at the peak load of the last cycle (the run ends unloaded, at mu_low)
    double peak_friction = 0.0;
    if (std::ifstream cycles{out / "cycles.csv"}) {
        std::string header, line, last;
        std::getline(cycles, header);
        while (std::getline(cycles, line))
            if (!line.empty()) last = line;
        std::istringstream names(header), values(last);
        std::string name, value;
        while (std::getline(names, name, ',') && std::getline(values, value, ','))
            if (name == "friction.mean_friction@peak") peak_friction = std::stod(value);
    }
    std::error_code ignored;
    fs::remove_all(out, ignored);

    const json timings = summary.value("timings", json::object());
    const json convergence = summary.value("convergence", json::object());
    const json scalars = summary.value("scalars", json::object());
    const double total = number_at(timings, "total");
    const double contact = number_at(timings, "contact"), friction = number_at(timings, "friction"),
                 wear = number_at(timings, "wear");
    double solves = 0.0;  // contact solves = coupling passes of the contact-friction group
    if (convergence.contains("coupling.0")) solves = number_at(convergence["coupling.0"], "total_iterations");
    const double increments = static_cast<double>(cycles * steps);
    std::printf(
        "{\"benchmark\": \"running-in\", \"workflow\": \"%s\", \"size\": %lld, \"depth\": %lld, \"cycles\": %lld, "
        "\"steps_per_cycle\": %lld, \"threads\": %d, \"exit_code\": %d, \"status\": \"%s\", "
        "\"wall_seconds\": %.4g, \"cpu_seconds\": %.4g, \"target_seconds\": 600, \"seconds_per_increment\": %.4g, "
        "\"contact_solves\": %.0f, \"seconds_per_contact_solve\": %.4g, \"contact_share\": %.4f, "
        "\"friction_share\": %.4f, \"wear_share\": %.4f, \"kernel_share\": %.4f, \"wear_volume\": %.6g, "
        "\"specific_wear_rate\": %.6g, \"mean_friction_at_last_peak\": %.5g, \"peak_memory_bytes\": %lld}\n",
        workflow.string().c_str(), size, depth, cycles, steps, threads, code,
        summary.value("status", std::string("none")).c_str(), wall, cpu, wall / increments, solves,
        solves > 0.0 ? contact / solves : 0.0, total > 0.0 ? contact / total : 0.0,
        total > 0.0 ? friction / total : 0.0, total > 0.0 ? wear / total : 0.0,
        total > 0.0 ? (total - contact - friction - wear) / total : 0.0, number_at(scalars, "wear.wear_volume"),
        number_at(scalars, "wear.specific_wear_rate"), peak_friction, tribosim::bench::peak_memory_bytes());
    return code;
}

}  // namespace

TRIBOSIM_BENCH(
    "running-in",
    "running-in study (SAM + layer-balance friction + plastic-strain wear), base variant: --size N --depth M "
    "--cycles C --steps S --threads T --workflow PATH",
    bench_running_in);
