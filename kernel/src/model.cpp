#include "model.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <variant>

#include "activity.hpp"
#include "checker.hpp"
#include "tribosim/errors.hpp"
#include "tribosim/kinds.hpp"

namespace tribosim::kernel {

namespace fs = std::filesystem;

ModelNode& Model::node(const std::string& id) {
    for (auto& n : nodes)
        if (n.spec.id == id) return n;
    throw std::out_of_range("no node '" + id + "'");
}
const ModelNode& Model::node(const std::string& id) const {
    return const_cast<Model*>(this)->node(id);
}
bool Model::has_node(const std::string& id) const {
    return std::any_of(nodes.begin(), nodes.end(), [&](const ModelNode& n) { return n.spec.id == id; });
}

std::string Model::dot() const {
    std::ostringstream out;
    out << "digraph workflow {\n  rankdir=LR;\n  node [shape=box, fontname=\"Helvetica\"];\n";
    for (const auto& n : nodes) {
        out << "  \"" << n.spec.id << "\" [label=\"" << n.spec.id << "\\n" << n.spec.plugin << "\"";
        if (!n.needed) out << ", style=dashed, color=gray";
        if (!n.process) out << ", shape=ellipse";
        out << "];\n";
    }
    for (std::size_t g = 0; g < workflow.loop.coupling.size(); ++g) {
        out << "  subgraph cluster_" << g << " { label=\"coupled group " << g << "\"; ";
        for (const auto& id : workflow.loop.coupling[g].nodes) out << "\"" << id << "\"; ";
        out << "}\n";
    }
    for (const auto& n : nodes) {
        for (const auto& from : n.depends_on) out << "  \"" << from << "\" -> \"" << n.spec.id << "\";\n";
        for (const auto& from : n.references)
            out << "  \"" << from << "\" -> \"" << n.spec.id << "\" [style=dotted];\n";
    }
    out << "}\n";
    return out.str();
}

namespace {

Range range_of(const ParamSpec& spec) {
    return {spec.minimum, spec.maximum, spec.exclusive_minimum};
}

// Checks one parameter value against its spec with the value checker of checker.hpp; returns
// the typed value or records an error.
ParamValue check_param(const ParamSpec& spec, const json& value, const std::string& path, const Workflow& workflow,
                       Diagnostics& diagnostics) {
    auto fail = [&](const std::string& message) {
        diagnostics.error(path, message);
        return ParamValue{};
    };
    switch (spec.type) {
        case ParamType::number: {
            auto number = check_number(value, path, spec.unit, range_of(spec), diagnostics);
            return number ? ParamValue(*number) : ParamValue{};
        }
        case ParamType::integer: {
            auto number = check_integer(value, path, range_of(spec), diagnostics);
            return number ? ParamValue(*number) : ParamValue{};
        }
        case ParamType::boolean: {
            auto flag = check_boolean(value, path, diagnostics);
            return flag ? ParamValue(*flag) : ParamValue{};
        }
        case ParamType::string: {
            auto text = check_string(value, path, spec.choices, diagnostics);
            return text ? ParamValue(*text) : ParamValue{};
        }
        case ParamType::number_list: {
            if (!value.is_array()) return fail("must be a list of numbers");
            std::vector<double> list;
            for (std::size_t i = 0; i < value.size(); ++i) {
                if (!value[i].is_number()) return fail("element " + std::to_string(i) + " is not a number");
                double number = value[i].get<double>();
                auto problem = range_problem(number, spec.minimum, spec.maximum, spec.exclusive_minimum, spec.unit);
                if (!problem.empty()) return fail("element " + std::to_string(i) + ": " + problem);
                list.push_back(number);
            }
            return list;
        }
        case ParamType::body: {
            if (!value.is_string()) return fail("must be a body name");
            std::string name = value.get<std::string>();
            std::vector<std::string> names{workflow.scene.bodies[0].name, workflow.scene.bodies[1].name};
            if (std::find(names.begin(), names.end(), name) == names.end())
                return fail("no body '" + name + "' in scene.bodies" + suggestion(name, names));
            return name;
        }
        case ParamType::node: {
            if (!value.is_string()) return fail("must be the id of a " + spec.node_kind + " node");
            return value.get<std::string>();  // resolved later
        }
        case ParamType::file: {
            if (!value.is_string()) return fail("must be a file path");
            fs::path file = value.get<std::string>();
            if (file.is_relative()) file = workflow.directory() / file;
            std::error_code error;
            if (!fs::exists(file, error)) return fail("file not found: " + file.string());
            // a FIFO would block the reader, a device never ends
            if (!fs::is_regular_file(file, error))
                return fail("not a regular file (a directory, FIFO or device): " + file.string());
            return file.lexically_normal().string();
        }
    }
    return {};
}

}  // namespace

namespace {

// A unit of the execution order: one node, or a coupled group condensed to one vertex.
using Unit = std::variant<std::string, GroupId>;

std::string unit_text(const Unit& unit) {
    if (const auto* id = std::get_if<std::string>(&unit)) return *id;
    return "coupled group " + std::to_string(std::get<GroupId>(unit).index);
}

// Builds a Model in the phases of build_model(); each phase records its problems in the
// diagnostics, and the phases that later ones rely on end by throwing them.
class ModelBuilder {
public:
    ModelBuilder(Workflow workflow, PluginRegistry& registry) : model_(std::make_unique<Model>()), registry_(registry) {
        model_->workflow = std::move(workflow);
        label_ = model_->workflow.file.string();
    }

    std::unique_ptr<Model> build(const std::vector<std::string>& extra_needed_scalars) {
        load_plugins();
        // Scene or loop problems found earlier: report them with the parameter problems, and do
        // not configure plugins on a scene known to be wrong.
        // A value the reader could not substitute (a broken "= ..." expression) was already
        // reported at its key: the type error of the unsubstituted string is left out.
        Diagnostics merged;
        for (const auto& found : diagnostics_.list())
            if (std::none_of(wf().problems.begin(), wf().problems.end(),
                             [&](const Diagnostic& problem) { return problem.where == found.where; }))
                merged.error(found.where, found.message);
        diagnostics_ = merged;
        for (const auto& problem : wf().problems) diagnostics_.error(problem.where, problem.message);
        diagnostics_.throw_if_any(label_);
        resolve_references();
        diagnostics_.throw_if_any(label_);
        configure_nodes();
        diagnostics_.throw_if_any(label_);
        collect_producers();
        check_coupling_groups();
        add_edges();
        diagnostics_.throw_if_any(label_);
        prune(extra_needed_scalars);
        for (Phase phase : {Phase::setup, Phase::increment}) order(phase);
        diagnostics_.throw_if_any(label_);
        // Nodes that will not run release their instance (their library stays open for listing).
        for (auto& node : model_->nodes)
            if (!node.needed && node.process) node.instance.reset();
        return std::move(model_);
    }

private:
    const Workflow& wf() const { return model_->workflow; }

    // 1. plugins and parameters
    void load_plugins() {
        for (const auto& spec : wf().nodes) {
            if (spec.plugin.empty()) continue;  // already reported
            const std::string path = "nodes." + spec.id;
            std::shared_ptr<LoadedPlugin> plugin;
            try {
                plugin = registry_.load(spec.plugin);
            } catch (const InputError& error) {
                diagnostics_.error(path + ".plugin", error.message());
                continue;
            }
            ModelNode node;
            node.spec = spec;
            node.kind = plugin->info->kind;
            const ParameterSchema* schema = nullptr;
            try {
                schema = &plugin->schema();
            } catch (...) {
                throw std::runtime_error(path + ": plugin " + spec.plugin + " (" + plugin->file.string() +
                                         ") failed in schema(): " + exception_text(std::current_exception()));
            }
            check_params(node, *schema);
            if (instantiate(node, plugin)) model_->nodes.push_back(std::move(node));
        }
    }

    // Every given parameter known and valid, every missing one required or defaulted.
    void check_params(ModelNode& node, const ParameterSchema& schema) {
        const NodeSpec& spec = node.spec;
        const std::string path = "nodes." + spec.id;
        std::vector<std::string> known;
        for (const auto& s : schema.specs()) known.push_back(s.name);
        for (const auto& [key, value] : spec.params.items())
            if (!schema.find(key))
                diagnostics_.error(path + ".params." + key, "unknown parameter of " + spec.plugin +
                                                                suggestion(key, known) +
                                                                (known.empty() ? "; it has no parameters" : ""));
        for (const auto& param_spec : schema.specs()) {
            const std::string param_path = path + ".params." + param_spec.name;
            if (spec.params.contains(param_spec.name)) {
                ParamValue value =
                    check_param(param_spec, spec.params[param_spec.name], param_path, wf(), diagnostics_);
                if (param_spec.type == ParamType::node)
                    if (auto* id = std::get_if<std::string>(&value)) note_reference(node, *id, param_path);
                node.params.set(param_spec.name, value);
            } else if (param_spec.required()) {
                diagnostics_.error(param_path, "required parameter is missing (" + param_spec.description + ")");
            } else {
                node.params.set(param_spec.name, param_spec.default_value);
            }
        }
    }

    void note_reference(ModelNode& node, const std::string& id, const std::string& param_path) {
        if (wf().node(id)) {
            node.references.insert(id);
            return;
        }
        std::vector<std::string> ids;
        for (const auto& n : wf().nodes) ids.push_back(n.id);
        diagnostics_.error(param_path, "no node '" + id + "'" + suggestion(id, ids));
    }

    // Creates the plugin object and checks that it implements the kind it declares.
    bool instantiate(ModelNode& node, const std::shared_ptr<LoadedPlugin>& plugin) {
        const std::string path = "nodes." + node.spec.id;
        auto instance = std::make_shared<PluginInstance>();
        instance->plugin = plugin;
        try {
            set_activity("node '%s' (%s) in its constructor", node.spec.id.c_str(), node.spec.plugin.c_str());
            instance->object = plugin->create();
        } catch (...) {
            // a plugin that cannot even be constructed is a fault of the plugin, not of the input
            throw std::runtime_error(path + ": plugin " + node.spec.plugin + " (" + plugin->file.string() +
                                     ") could not be created: " + exception_text(std::current_exception()));
        }
        if (!instance->object || !implements_kind(*instance->object, node.kind)) {
            diagnostics_.error(path, "plugin " + plugin->file.string() + " does not implement the '" + node.kind +
                                         "' interface it declares");
            return false;
        }
        node.instance = instance;
        node.process = dynamic_cast<ProcessNode*>(instance->object.get());
        return true;
    }

    // 2. node references: kind check (the services are configured first, in configure_nodes)
    void resolve_references() {
        for (auto& node : model_->nodes) {
            for (const auto& ref : node.references) {
                const ParamSpec* spec = nullptr;
                std::string param_name;
                for (const auto& s : node.instance->plugin->schema().specs())
                    if (s.type == ParamType::node && node.spec.params.contains(s.name) &&
                        node.spec.params[s.name] == ref) {
                        spec = &s;
                        param_name = s.name;
                    }
                ModelNode& target = model_->node(ref);
                if (spec && target.kind != spec->node_kind) {
                    diagnostics_.error(
                        "nodes." + node.spec.id + ".params." + param_name,
                        "node '" + ref + "' is a " + target.kind + " node; a " + spec->node_kind + " node is required");
                    continue;
                }
                if (spec) node.params.set_node(param_name, ref, target.instance->object.get());
            }
        }
    }

    // Services before the nodes using them. A problem whose key starts with "scene." is a
    // scene problem found by the plugin: reported at that scene key, not under the node.
    void configure_nodes() {
        std::vector<ModelNode*> configure_order;
        for (auto& node : model_->nodes)
            if (!node.process) configure_order.push_back(&node);
        for (auto& node : model_->nodes)
            if (node.process) configure_order.push_back(&node);
        for (ModelNode* node : configure_order) {
            const std::string path = "nodes." + node->spec.id;
            try {
                set_activity("node '%s' (%s) in configure()", node->spec.id.c_str(), node->spec.plugin.c_str());
                node->instance->object->configure(node->params, wf().scene);
                if (node->process) node->io = node->process->io();
            } catch (const InputError& error) {
                if (is_scene_key(error.where()))
                    diagnostics_.error(error.where(), error.message() + " (found by node '" + node->spec.id + "')");
                else if (dynamic_cast<const ParameterError*>(&error))
                    diagnostics_.error(path + ".params." + error.where(), error.message());
                else
                    diagnostics_.error(error.where().empty() ? path : path + ": " + error.where(), error.message());
            } catch (const std::exception& error) {
                diagnostics_.error(path, node->spec.plugin + " failed in configure: " + error.what());
            } catch (...) {
                diagnostics_.error(
                    path, node->spec.plugin + " failed in configure: " + exception_text(std::current_exception()));
            }
        }
    }

    // 3. producers
    void collect_producers() {
        for (const auto& node : model_->nodes) {
            if (!node.process) continue;
            for (const auto& quantity : node.io.writes) {
                if (auto it = model_->producer.find(quantity); it != model_->producer.end())
                    diagnostics_.error("nodes." + node.spec.id,
                                       "writes '" + quantity + "', which node '" + it->second + "' writes too");
                else
                    model_->producer[quantity] = node.spec.id;
            }
            for (const auto& quantity : node.io.adds) model_->adders[quantity].push_back(node.spec.id);
        }
        for (const auto& node : model_->nodes) {  // several accumulators, like adders
            if (!node.process) continue;
            for (const auto& quantity : node.io.accumulates) {
                for (const auto& other : model_->nodes)
                    if (other.process && std::count(other.io.adds.begin(), other.io.adds.end(), quantity) != 0)
                        diagnostics_.error("nodes." + node.spec.id, "accumulates '" + quantity + "', to which node '" +
                                                                        other.spec.id + "' adds per pass");
                model_->adders[quantity].push_back(node.spec.id);
            }
        }
        for (const auto& [quantity, list] : model_->adders)
            if (auto it = model_->producer.find(quantity); it != model_->producer.end())
                diagnostics_.error("nodes." + it->second,
                                   "writes '" + quantity + "', to which node '" + list.front() + "' adds");
    }

    std::vector<std::string> producers_of(const std::string& quantity) const {
        std::vector<std::string> result;
        if (auto it = model_->producer.find(quantity); it != model_->producer.end()) result.push_back(it->second);
        if (auto it = model_->adders.find(quantity); it != model_->adders.end())
            result.insert(result.end(), it->second.begin(), it->second.end());
        return result;
    }

    // 4. coupling groups
    void check_coupling_groups() {
        for (std::size_t g = 0; g < wf().loop.coupling.size(); ++g) {
            const auto& group = wf().loop.coupling[g];
            const std::string path = "loop.coupling." + std::to_string(g);
            for (const auto& id : group.nodes) {
                if (!model_->has_node(id)) {
                    diagnostics_.error(path + ".nodes", "no node '" + id + "'");
                    continue;
                }
                ModelNode& node = model_->node(id);
                if (!node.process)
                    diagnostics_.error(path + ".nodes", "'" + id + "' is a service node and does not run");
                else if (node.group >= 0)
                    diagnostics_.error(path + ".nodes", "'" + id + "' is in two coupled groups");
                else
                    node.group = static_cast<int>(g);
            }
            check_group_monitor(group, path);
        }
    }

    void check_group_monitor(const CouplingGroup& group, const std::string& path) {
        auto in_group = [&](const std::string& id) {
            return std::find(group.nodes.begin(), group.nodes.end(), id) != group.nodes.end();
        };
        bool monitor_ok = false;
        if (auto dot = group.monitor.find('.');
            dot != std::string::npos && model_->has_node(group.monitor.substr(0, dot)))
            monitor_ok = in_group(group.monitor.substr(0, dot));
        for (const auto& producer : producers_of(group.monitor))
            if (in_group(producer)) monitor_ok = true;
        if (!monitor_ok)
            diagnostics_.error(path + ".monitor", "'" + group.monitor +
                                                      "' is neither a field written by a node of the group nor "
                                                      "<node>.<scalar> of one of them");
        if (!group.relax.empty()) {
            auto producers = producers_of(group.relax);
            if (!std::any_of(producers.begin(), producers.end(), in_group))
                diagnostics_.error(path + ".relax", "field '" + group.relax + "' is not written in the group");
        }
    }

    // 5. edges
    void add_edges() {
        for (auto& node : model_->nodes) {
            if (!node.process) continue;
            for (const auto& quantity : node.io.reads) {
                auto producers = producers_of(quantity);
                if (producers.empty())
                    diagnostics_.error("nodes." + node.spec.id,
                                       node.spec.plugin + " reads '" + quantity + "', which no node produces");
                for (const auto& p : producers)
                    if (p != node.spec.id) node.depends_on.insert(p);
            }
            for (const auto& quantity : node.io.optional_reads)
                for (const auto& p : producers_of(quantity))
                    if (p != node.spec.id) node.depends_on.insert(p);
        }
    }

    // 6. pruning: start from what the outputs ask for
    void prune(const std::vector<std::string>& extra_needed_scalars) {
        std::vector<std::string> wanted_nodes = requested_nodes(extra_needed_scalars);
        diagnostics_.throw_if_any(label_);
        const bool increments = wf().loop.type == LoopProgram::Type::increments;
        while (!wanted_nodes.empty()) {
            std::string id = wanted_nodes.back();
            wanted_nodes.pop_back();
            ModelNode& node = model_->node(id);
            if (node.needed) continue;
            node.needed = true;
            for (const auto& d : node.depends_on) wanted_nodes.push_back(d);
            for (const auto& r : node.references) wanted_nodes.push_back(r);
            if (node.group >= 0)
                for (const auto& member : wf().loop.coupling[node.group].nodes) wanted_nodes.push_back(member);
            if (increments)  // what a node reads from the previous increment shapes the later ones
                for (const auto& quantity : node.io.lagged_reads)
                    for (const auto& p : producers_of(quantity)) wanted_nodes.push_back(p);
        }
        for (auto& node : model_->nodes)
            if (!node.needed) node.prune_reason = "no requested output depends on it";
    }

    // The nodes the requested scalars, series and fields come from.
    std::vector<std::string> requested_nodes(const std::vector<std::string>& extra_needed_scalars) {
        std::vector<std::string> wanted_nodes;
        auto want_scalar = [&](const std::string& name, const std::string& path) {
            std::string id = name.substr(0, name.find('.'));
            if (!model_->has_node(id)) {
                std::vector<std::string> ids;
                for (const auto& n : model_->nodes) ids.push_back(n.spec.id);
                diagnostics_.error(path, "'" + name + "': no node '" + id + "'" + suggestion(id, ids));
            } else {
                wanted_nodes.push_back(id);
            }
        };
        for (const auto& name : wf().outputs.scalars) want_scalar(name, "outputs.scalars");
        for (const auto& name : wf().outputs.series) want_scalar(name, "outputs.series");
        for (const auto& name : extra_needed_scalars) want_scalar(name, "sweep");
        check_bisection_until();
        for (const auto& field : wf().outputs.fields) {
            auto producers = producers_of(field.name);
            if (producers.empty()) {
                std::vector<std::string> known;
                for (const auto& [q, p] : model_->producer) known.push_back(q);
                for (const auto& [q, p] : model_->adders) known.push_back(q);
                diagnostics_.error("outputs.fields",
                                   "no node produces '" + field.name + "'" + suggestion(field.name, known));
            }
            wanted_nodes.insert(wanted_nodes.end(), producers.begin(), producers.end());
        }
        return wanted_nodes;
    }

    // A bisection stops on a criterion's verdict: plugins declare no scalars, but every
    // criterion writes `failed` (0/1) and `margin` (kinds.hpp), so `until` is checked here,
    // before any point runs, rather than found missing after the first evaluation.
    void check_bisection_until() {
        const json& sweep = wf().sweep;
        if (!sweep.is_object() || !sweep.contains("bisect") || !sweep["bisect"].is_object()) return;
        const json* until = find_path(sweep, "bisect.until");
        if (!until || !until->is_string()) return;
        const std::string name = until->get<std::string>();
        const auto dot = name.find('.');
        if (dot == std::string::npos || !model_->has_node(name.substr(0, dot))) return;  // reported above
        const ModelNode& node = model_->node(name.substr(0, dot));
        if (node.kind != "criterion")
            diagnostics_.error("sweep.bisect.until", "'" + name + "': node '" + node.spec.id + "' is a " + node.kind +
                                                         " node; a bisection stops on a criterion's 'failed' scalar");
        else if (name.substr(dot + 1) != "failed")
            diagnostics_.error("sweep.bisect.until", "'" + name + "' is not a verdict; use '" + node.spec.id +
                                                         ".failed' (0 passed, 1 failed)" +
                                                         suggestion(name.substr(dot + 1), {"failed"}));
    }

    static Unit unit_of(const ModelNode& node) {
        if (node.group >= 0) return GroupId{node.group};
        return node.spec.id;
    }

    // 7. order: Kahn over units (coupled groups condensed), declaration order breaking ties
    void order(Phase phase) {
        std::vector<Unit> units;
        std::map<Unit, std::set<Unit>> unit_depends;
        for (const auto& node : model_->nodes) {
            if (!node.needed || !node.process || node.process->phase() != phase) continue;
            Unit unit = unit_of(node);
            if (std::find(units.begin(), units.end(), unit) == units.end()) units.push_back(unit);
            for (const auto& d : node.depends_on) {
                const ModelNode& dep = model_->node(d);
                if (dep.process && dep.process->phase() != phase) {
                    if (phase == Phase::setup)
                        diagnostics_.error("nodes." + node.spec.id,
                                           "runs once at setup but reads from '" + d + "', which runs every increment");
                    continue;
                }
                if (unit_of(dep) != unit) unit_depends[unit].insert(unit_of(dep));
            }
        }
        auto& steps = phase == Phase::setup ? model_->setup_steps : model_->increment_steps;
        for (const auto& unit : sorted_units(units, unit_depends)) {
            Step step;
            if (const auto* group = std::get_if<GroupId>(&unit)) {
                step.group = *group;
                step.nodes = wf().loop.coupling[group->index].nodes;
            } else {
                step.nodes = {std::get<std::string>(unit)};
            }
            steps.push_back(step);
        }
    }

    std::vector<Unit> sorted_units(const std::vector<Unit>& units, std::map<Unit, std::set<Unit>>& unit_depends) {
        std::vector<Unit> ordered;
        std::set<Unit> done;
        while (ordered.size() < units.size()) {
            bool progressed = false;
            for (const auto& unit : units) {
                if (done.count(unit)) continue;
                const auto& deps = unit_depends[unit];
                if (std::all_of(deps.begin(), deps.end(), [&](const Unit& d) { return done.count(d) != 0; })) {
                    ordered.push_back(unit);
                    done.insert(unit);
                    progressed = true;
                    break;
                }
            }
            if (!progressed) {
                std::string cycle;
                for (const auto& unit : units)
                    if (!done.count(unit)) cycle += (cycle.empty() ? "" : ", ") + unit_text(unit);
                diagnostics_.error("nodes", "the nodes " + cycle +
                                                " depend on each other in a cycle; iterate them as a coupled group "
                                                "(loop.coupling) or make one read lagged");
                break;
            }
        }
        return ordered;
    }

    static bool is_scene_key(const std::string& where) { return where == "scene" || where.rfind("scene.", 0) == 0; }

    std::unique_ptr<Model> model_;
    PluginRegistry& registry_;
    Diagnostics diagnostics_;
    std::string label_;
};

}  // namespace

std::unique_ptr<Model> build_model(Workflow workflow, PluginRegistry& registry,
                                   const std::vector<std::string>& extra_needed_scalars) {
    return ModelBuilder(std::move(workflow), registry).build(extra_needed_scalars);
}

}  // namespace tribosim::kernel
