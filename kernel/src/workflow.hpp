#pragma once
// Reading and checking a workflow file (docs/workflows.md is the reference).
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "diagnostics.hpp"
#include "json_util.hpp"
#include "tribosim/scene.hpp"

namespace tribosim::kernel {

inline constexpr const char* kWorkflowSchema = "tribosim.workflow/1";

struct LoadProgram {
    enum class Kind { constant, ramp, cycles };
    Kind kind = Kind::constant;
    double value = 0.0;                                 // constant, N
    double rate = 0.0, from = 0.0, to = 0.0;            // ramp: N/s, N, N
    double minimum = 0.0, maximum = 0.0, period = 0.0;  // cycles: N, N, s
    double at(double time) const;                       // N
    double rise_time() const;                           // s, ramp only
};

struct CouplingGroup {
    std::vector<std::string> nodes;  // execution order
    std::string monitor;             // field name or "node.scalar"
    double tolerance = 1e-4;
    double relaxation = 1.0;
    std::string relax;  // field to under-relax (empty: none)
    int max_iterations = 50;
};

struct LoopProgram {
    enum class Type { single, increments };
    Type type = Type::single;
    int increments = 1;
    LoadProgram load;
    double time_step = 0.0;      // s (increments)
    double sliding_speed = 0.0;  // m/s
    std::vector<CouplingGroup> coupling;
};

struct FieldRequest {
    std::string name;
    bool every_increment = false;
};

struct OutputRequest {
    std::vector<std::string> scalars;  // "node.quantity" or "node.*"
    std::vector<FieldRequest> fields;
    std::vector<std::string> series;  // as scalars
    // Series figures with a logarithmic y axis: every one (series_log_y = true) or those named.
    bool series_log_y_all = false;
    std::vector<std::string> series_log_y;
    // Units shown on figure axes, by scalar name ("wear.wear_volume") or parameter path
    // ("parameters.speed"); outputs.units.
    std::map<std::string, std::string> units;
    bool log_y(const std::string& scalar) const;
};

struct NodeSpec {
    std::string id;
    std::string plugin;
    json params;  // object, parameters substituted
};

struct Workflow {
    std::filesystem::path file;  // as given on the command line
    json raw;                    // as read, with --set applied
    json resolved;               // parameters substituted
    Scene scene;
    std::vector<NodeSpec> nodes;
    LoopProgram loop;
    OutputRequest outputs;
    json sweep;     // null when absent
    json variants;  // null when absent
    // Problems that do not stop the node checks (so that all are reported at once); the model
    // builder reports them together with its own.
    std::vector<Diagnostic> problems;

    std::filesystem::path directory() const { return std::filesystem::absolute(file).parent_path(); }
    const NodeSpec* node(const std::string& id) const;
};

// A --set PATH=VALUE override.
struct Override {
    std::string path;
    json value;
};
Override parse_override(const std::string& text);  // throws InputError

// Reads the file (JSON syntax errors carry line and column), applies overrides, substitutes
// parameters and checks the structure. Throws WorkflowError with every problem found.
Workflow read_workflow(const std::filesystem::path& file, const std::vector<Override>& overrides = {});
// The same from an already parsed document (used by sweeps and variants).
Workflow build_workflow(const std::filesystem::path& file, json raw, const std::vector<Override>& overrides);

}  // namespace tribosim::kernel
