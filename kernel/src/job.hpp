#pragma once
// `tribosim run`: one workflow to one run folder, including sweeps and variants.
#include <filesystem>
#include <string>
#include <vector>

#include "plugin_registry.hpp"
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
// `tribosim validate`: every check, nothing run. Prints what would run.
int validate_job(const JobOptions& options, PluginRegistry& registry);

}  // namespace tribosim::kernel
