#pragma once
// Executes a model: the setup pass, then the loop program (single solve or increments with a
// load program), coupled groups iterated to a fixed point, scene state in the store.
#include <filesystem>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include <spdlog/logger.h>

#include "model.hpp"

namespace tribosim::kernel {

// The kernel's scene state store.
struct Store {
    std::map<std::string, Field> fields;
    std::map<std::string, VolumeField> volumes;
    std::map<std::string, double> scalars;  // "<node>.<quantity>", latest value
};

struct NodeStats {
    int runs = 0;
    int skipped = 0;
    double seconds = 0.0;
    std::string skip_reason;
    int iterations = -1;
    double residual = 0.0;
    bool converged = true;
    bool reported = false;
};

struct GroupStats {
    int passes = 0;
    int max_iterations_used = 0;
    int total_iterations = 0;
    double last_change = 0.0;
    bool converged = true;
};

// How a run ended. Text only where it is written (summary.json, CSV files, messages).
enum class RunStatus {
    ok,
    not_converged,  // a solver or a coupled group stopped before its tolerance (exit code 3)
    bad_input,      // an InputError, found before the run or raised by a node's run() (exit code 2)
    failed,         // any other error (exit code 1)
};

// "ok", "not_converged", "bad_input", "failed".
std::string_view to_string(RunStatus status);

struct RunResult {
    RunStatus status = RunStatus::ok;
    std::string message;  // for every status but ok
    int increments_done = 0;
    std::string stopped_early;  // why the loop ended before its last increment
    double seconds = 0.0;
    std::map<std::string, double> scalars;
    std::vector<std::string> series_columns;
    std::vector<std::vector<double>> series;
    std::map<std::string, NodeStats> node_stats;
    std::vector<GroupStats> group_stats;
    std::vector<std::string> warnings;
};

// Loop events, for whoever prints progress or writes per-increment output. Every method has
// an empty default, so an observer overrides only what it needs.
class RunObserver {
public:
    virtual ~RunObserver() = default;
    virtual void increment_started(int /*increment*/, int /*total*/) {}
    // After every step of the increment ran and its series row was recorded.
    virtual void increment_finished(int /*increment*/, int /*total*/, const Store& /*store*/) {}
    // A node said it has nothing to do for the current state (ProcessNode::skip_reason).
    virtual void node_skipped(const std::string& /*node*/, const std::string& /*reason*/) {}
    // `iterations`: iterations of this pass; `change`: the monitor's last relative change.
    virtual void group_converged(int /*group*/, int /*iterations*/, double /*change*/) {}
};

struct RunOptions {
    // The run's logger: its sinks are shared by the per-node loggers "node.<id>".
    std::shared_ptr<spdlog::logger> logger;
    std::vector<RunObserver*> observers;  // not owned; told in the order given
    // Ends the increment loop once this scalar is non-zero (a bisection's criterion: failed at
    // any increment is failed); empty: run every increment.
    std::string stop_when_nonzero;
};

// A logger named `name` writing to the sinks of `parent` (same levels and patterns).
std::shared_ptr<spdlog::logger> child_logger(const std::string& name, const spdlog::logger& parent);

// Runs the model. An InputError from a node's run() becomes status bad_input and any other
// plugin exception failed, with the node named; a solver ConvergenceError or a coupled group
// that does not converge becomes not_converged.
RunResult run_model(Model& model, Store& store, const RunOptions& options);

}  // namespace tribosim::kernel
