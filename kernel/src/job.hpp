#pragma once
// `tribosim run`: one workflow to one run folder, including sweeps and variants.
#include <filesystem>
#include <string>
#include <vector>

#include <spdlog/logger.h>

#include "model.hpp"
#include "plugin_registry.hpp"
#include "runner.hpp"
#include "workflow.hpp"

namespace tribosim::kernel {

enum ExitCode { kExitOk = 0, kExitFailure = 1, kExitBadInput = 2, kExitNotConverged = 3 };

struct JobOptions {
    std::filesystem::path workflow;
    std::vector<Override> overrides;
    std::filesystem::path out;  // empty: runs/<workflow stem>-<timestamp>
    bool force = false;
    int threads = 1;
    std::string log_level = "info";
    bool quiet = false;
};

int run_job(const JobOptions& options, PluginRegistry& registry);
// One run of a built model (no sweep, no variants) into `folder` (which exists), written as a
// single run writes its folder; the noise-floor rerun of `tribosim compare`.
RunResult run_model_into(Model& model, const std::filesystem::path& folder,
                         const std::shared_ptr<spdlog::logger>& logger);
// `tribosim validate`: every check, nothing run. Prints what would run.
int validate_job(const JobOptions& options, PluginRegistry& registry);

}  // namespace tribosim::kernel
