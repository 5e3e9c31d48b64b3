#pragma once
// The workflow graph: plugins loaded and configured, edges from what nodes read and write and
// from node references, checked, pruned to what the requested outputs need, and ordered.
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "plugin_registry.hpp"
#include "workflow.hpp"

namespace tribosim::kernel {

struct ModelNode {
    NodeSpec spec;
    std::string kind;
    std::shared_ptr<PluginInstance> instance;
    ProcessNode* process = nullptr;  // null for service plugins
    NodeIo io;
    Params params;
    std::set<std::string> depends_on;  // node ids (same pass)
    std::set<std::string> references;  // service node ids referenced by parameters
    bool needed = false;
    std::string prune_reason;  // why it is not run
    int group = -1;            // coupling group index, -1 for none
};

// A coupled group of the loop program (loop.coupling), by its position there.
struct GroupId {
    int index = 0;
    auto operator<=>(const GroupId&) const = default;
};

// One step of the execution order: a single node or a coupled group.
struct Step {
    std::optional<GroupId> group;    // set: the step iterates this coupled group
    std::vector<std::string> nodes;  // one node, or the group's nodes in execution order
};

class Model {
public:
    Workflow workflow;
    std::vector<ModelNode> nodes;   // declaration order
    std::vector<Step> setup_steps;  // Phase::setup nodes, once
    std::vector<Step> increment_steps;
    std::map<std::string, std::string> producer;             // quantity -> writing node
    std::map<std::string, std::vector<std::string>> adders;  // quantity -> adding nodes

    ModelNode& node(const std::string& id);
    const ModelNode& node(const std::string& id) const;
    bool has_node(const std::string& id) const;
    // Graphviz text of the graph (pruned nodes dashed).
    std::string dot() const;
};

// Builds the model; throws WorkflowError listing every problem (unknown plugin, parameter,
// missing producer, cycle, ...). `extra_needed_scalars` adds scalars that must be computed
// (a sweep's criterion).
std::unique_ptr<Model> build_model(Workflow workflow, PluginRegistry& registry,
                                   const std::vector<std::string>& extra_needed_scalars = {});

}  // namespace tribosim::kernel
