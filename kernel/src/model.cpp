#include "model.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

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
const ModelNode& Model::node(const std::string& id) const { return const_cast<Model*>(this)->node(id); }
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

bool is_service_kind(const std::string& kind) {
    return kind == "hardness_profile" || kind == "growth" || kind == "layer_material" ||
           kind == "wear_coefficient";
}

// Checks one parameter value against its spec; returns the typed value or records an error.
ParamValue check_param(const ParamSpec& spec, const json& value, const std::string& path, const Workflow& workflow,
                       Diagnostics& diagnostics) {
    auto fail = [&](const std::string& message) {
        diagnostics.error(path, message);
        return ParamValue{};
    };
    switch (spec.type) {
        case ParamType::number: {
            if (!value.is_number())
                return fail("must be a number" + (spec.unit.empty() ? "" : " (" + spec.unit + ")") + ", not " +
                            type_name(value));
            double number = value.get<double>();
            auto problem = range_problem(number, spec.minimum, spec.maximum, spec.exclusive_minimum, spec.unit);
            if (!problem.empty()) return fail(problem);
            return number;
        }
        case ParamType::integer: {
            bool integral = value.is_number_integer() ||
                            (value.is_number_float() && std::floor(value.get<double>()) == value.get<double>());
            if (!integral) return fail("must be an integer, not " + type_name(value));
            long long number = value.is_number_integer() ? value.get<long long>()
                                                         : static_cast<long long>(value.get<double>());
            auto problem = range_problem(static_cast<double>(number), spec.minimum, spec.maximum,
                                         spec.exclusive_minimum, "");
            if (!problem.empty()) return fail(problem);
            return number;
        }
        case ParamType::boolean:
            if (!value.is_boolean()) return fail("must be true or false, not " + type_name(value));
            return value.get<bool>();
        case ParamType::string: {
            if (!value.is_string()) return fail("must be a string, not " + type_name(value));
            std::string text = value.get<std::string>();
            if (!spec.choices.empty() && std::find(spec.choices.begin(), spec.choices.end(), text) == spec.choices.end()) {
                std::string list;
                for (const auto& c : spec.choices) list += (list.empty() ? "" : ", ") + c;
                return fail("'" + text + "' is not one of: " + list + suggestion(text, spec.choices));
            }
            return text;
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
            if (!fs::is_regular_file(file, error)) return fail("file not found: " + file.string());
            return file.lexically_normal().string();
        }
    }
    return {};
}

}  // namespace

std::unique_ptr<Model> build_model(Workflow workflow, PluginRegistry& registry,
                                   const std::vector<std::string>& extra_needed_scalars) {
    Diagnostics diagnostics;
    auto model = std::make_unique<Model>();
    model->workflow = std::move(workflow);
    const Workflow& wf = model->workflow;
    const std::string label = wf.file.string();

    // 1. plugins and parameters
    for (const auto& spec : wf.nodes) {
        ModelNode node;
        node.spec = spec;
        const std::string path = "nodes." + spec.id;
        if (spec.plugin.empty()) continue;  // already reported
        std::shared_ptr<LoadedPlugin> plugin;
        try {
            plugin = registry.load(spec.plugin);
        } catch (const InputError& error) {
            diagnostics.error(path + ".plugin", error.message());
            continue;
        }
        node.kind = plugin->info->kind;
        const ParameterSchema& schema = plugin->info->schema();
        std::vector<std::string> known;
        for (const auto& s : schema.specs()) known.push_back(s.name);
        for (const auto& [key, value] : spec.params.items())
            if (!schema.find(key))
                diagnostics.error(path + ".params." + key,
                                  "unknown parameter of " + spec.plugin + suggestion(key, known) +
                                      (known.empty() ? "; it has no parameters" : ""));
        for (const auto& param_spec : schema.specs()) {
            const std::string param_path = path + ".params." + param_spec.name;
            if (spec.params.contains(param_spec.name)) {
                ParamValue value = check_param(param_spec, spec.params[param_spec.name], param_path, wf, diagnostics);
                if (param_spec.type == ParamType::node) {
                    if (auto* id = std::get_if<std::string>(&value)) {
                        const NodeSpec* target = wf.node(*id);
                        if (!target) {
                            std::vector<std::string> ids;
                            for (const auto& n : wf.nodes) ids.push_back(n.id);
                            diagnostics.error(param_path, "no node '" + *id + "'" + suggestion(*id, ids));
                        } else {
                            node.references.insert(*id);
                        }
                    }
                }
                node.params.set(param_spec.name, value);
            } else if (param_spec.required()) {
                diagnostics.error(param_path, "required parameter is missing (" + param_spec.description + ")");
            } else {
                node.params.set(param_spec.name, param_spec.default_value);
            }
        }
        auto instance = std::make_shared<PluginInstance>();
        instance->plugin = plugin;
        try {
            instance->object = plugin->info->create();
        } catch (const std::exception& error) {
            // a plugin that cannot even be constructed is a fault of the plugin, not of the input
            throw std::runtime_error(path + ": plugin " + spec.plugin + " (" + plugin->file.string() +
                                     ") could not be created: " + error.what());
        }
        if (!instance->object || !implements_kind(*instance->object, node.kind)) {
            diagnostics.error(path, "plugin " + plugin->file.string() + " does not implement the '" + node.kind +
                                        "' interface it declares");
            continue;
        }
        node.instance = instance;
        node.process = dynamic_cast<ProcessNode*>(instance->object.get());
        model->nodes.push_back(std::move(node));
    }
    // Scene or loop problems found earlier: report them with the parameter problems, and do not
    // configure plugins on a scene known to be wrong.
    for (const auto& problem : wf.problems) diagnostics.error(problem.where, problem.message);
    diagnostics.throw_if_any(label);

    // 2. node references: kind check, then configure services before the nodes using them
    for (auto& node : model->nodes) {
        for (const auto& ref : node.references) {
            const ParamSpec* spec = nullptr;
            std::string param_name;
            for (const auto& s : node.instance->plugin->info->schema().specs())
                if (s.type == ParamType::node && node.spec.params.contains(s.name) &&
                    node.spec.params[s.name] == ref) {
                    spec = &s;
                    param_name = s.name;
                }
            ModelNode& target = model->node(ref);
            if (spec && target.kind != spec->node_kind) {
                diagnostics.error("nodes." + node.spec.id + ".params." + param_name,
                                  "node '" + ref + "' is a " + target.kind + " node; a " + spec->node_kind +
                                      " node is required");
                continue;
            }
            if (spec) node.params.set_node(param_name, ref, target.instance->object.get());
        }
    }
    diagnostics.throw_if_any(label);
    std::vector<ModelNode*> configure_order;
    for (auto& node : model->nodes)
        if (!node.process) configure_order.push_back(&node);
    for (auto& node : model->nodes)
        if (node.process) configure_order.push_back(&node);
    for (ModelNode* node : configure_order) {
        const std::string path = "nodes." + node->spec.id;
        try {
            node->instance->object->configure(node->params, wf.scene);
            if (node->process) node->io = node->process->io();
        } catch (const ParameterError& error) {
            diagnostics.error(path + ".params." + error.where(), error.message());
        } catch (const InputError& error) {
            diagnostics.error(error.where().empty() ? path : path + ": " + error.where(), error.message());
        } catch (const std::exception& error) {
            diagnostics.error(path, node->spec.plugin + " failed in configure: " + error.what());
        }
    }
    diagnostics.throw_if_any(label);

    // 3. producers
    for (const auto& node : model->nodes) {
        if (!node.process) continue;
        for (const auto& quantity : node.io.writes) {
            if (auto it = model->producer.find(quantity); it != model->producer.end())
                diagnostics.error("nodes." + node.spec.id,
                                  "writes '" + quantity + "', which node '" + it->second + "' writes too");
            else model->producer[quantity] = node.spec.id;
        }
        for (const auto& quantity : node.io.adds) model->adders[quantity].push_back(node.spec.id);
        for (const auto& quantity : node.io.accumulates) {  // several accumulators, like adders
            for (const auto& other : model->nodes)
                if (other.process && std::count(other.io.adds.begin(), other.io.adds.end(), quantity) != 0)
                    diagnostics.error("nodes." + node.spec.id, "accumulates '" + quantity + "', to which node '" +
                                                                   other.spec.id + "' adds per pass");
            model->adders[quantity].push_back(node.spec.id);
        }
    }
    for (const auto& [quantity, list] : model->adders)
        if (auto it = model->producer.find(quantity); it != model->producer.end())
            diagnostics.error("nodes." + it->second,
                              "writes '" + quantity + "', to which node '" + list.front() + "' adds");
    auto producers_of = [&](const std::string& quantity) {
        std::vector<std::string> result;
        if (auto it = model->producer.find(quantity); it != model->producer.end()) result.push_back(it->second);
        if (auto it = model->adders.find(quantity); it != model->adders.end())
            result.insert(result.end(), it->second.begin(), it->second.end());
        return result;
    };

    // 4. coupling groups
    for (std::size_t g = 0; g < wf.loop.coupling.size(); ++g) {
        const auto& group = wf.loop.coupling[g];
        const std::string path = "loop.coupling." + std::to_string(g);
        for (const auto& id : group.nodes) {
            if (!model->has_node(id)) {
                diagnostics.error(path + ".nodes", "no node '" + id + "'");
                continue;
            }
            ModelNode& node = model->node(id);
            if (!node.process) diagnostics.error(path + ".nodes", "'" + id + "' is a service node and does not run");
            else if (node.group >= 0) diagnostics.error(path + ".nodes", "'" + id + "' is in two coupled groups");
            else node.group = static_cast<int>(g);
        }
        bool monitor_ok = false;
        if (auto dot = group.monitor.find('.'); dot != std::string::npos && model->has_node(group.monitor.substr(0, dot)))
            monitor_ok = std::find(group.nodes.begin(), group.nodes.end(), group.monitor.substr(0, dot)) != group.nodes.end();
        for (const auto& producer : producers_of(group.monitor))
            if (std::find(group.nodes.begin(), group.nodes.end(), producer) != group.nodes.end()) monitor_ok = true;
        if (!monitor_ok)
            diagnostics.error(path + ".monitor", "'" + group.monitor +
                                                     "' is neither a field written by a node of the group nor "
                                                     "<node>.<scalar> of one of them");
        if (!group.relax.empty()) {
            auto producers = producers_of(group.relax);
            bool inside = std::any_of(producers.begin(), producers.end(), [&](const std::string& id) {
                return std::find(group.nodes.begin(), group.nodes.end(), id) != group.nodes.end();
            });
            if (!inside) diagnostics.error(path + ".relax", "field '" + group.relax + "' is not written in the group");
        }
    }

    // 5. edges
    for (auto& node : model->nodes) {
        if (!node.process) continue;
        for (const auto& quantity : node.io.reads) {
            auto producers = producers_of(quantity);
            if (producers.empty())
                diagnostics.error("nodes." + node.spec.id,
                                  node.spec.plugin + " reads '" + quantity + "', which no node produces");
            for (const auto& p : producers)
                if (p != node.spec.id) node.depends_on.insert(p);
        }
        for (const auto& quantity : node.io.optional_reads)
            for (const auto& p : producers_of(quantity))
                if (p != node.spec.id) node.depends_on.insert(p);
    }
    diagnostics.throw_if_any(label);

    // 6. pruning: start from what the outputs ask for
    std::vector<std::string> wanted_nodes;
    auto want_scalar = [&](const std::string& name, const std::string& path) {
        std::string id = name.substr(0, name.find('.'));
        if (!model->has_node(id)) {
            std::vector<std::string> ids;
            for (const auto& n : model->nodes) ids.push_back(n.spec.id);
            diagnostics.error(path, "'" + name + "': no node '" + id + "'" + suggestion(id, ids));
        } else {
            wanted_nodes.push_back(id);
        }
    };
    for (const auto& name : wf.outputs.scalars) want_scalar(name, "outputs.scalars");
    for (const auto& name : wf.outputs.series) want_scalar(name, "outputs.series");
    for (const auto& name : extra_needed_scalars) want_scalar(name, "sweep");
    for (const auto& field : wf.outputs.fields) {
        auto producers = producers_of(field.name);
        if (producers.empty()) {
            std::vector<std::string> known;
            for (const auto& [q, p] : model->producer) known.push_back(q);
            for (const auto& [q, p] : model->adders) known.push_back(q);
            diagnostics.error("outputs.fields", "no node produces '" + field.name + "'" + suggestion(field.name, known));
        }
        wanted_nodes.insert(wanted_nodes.end(), producers.begin(), producers.end());
    }
    diagnostics.throw_if_any(label);
    const bool increments = wf.loop.type == LoopProgram::Type::increments;
    while (!wanted_nodes.empty()) {
        std::string id = wanted_nodes.back();
        wanted_nodes.pop_back();
        ModelNode& node = model->node(id);
        if (node.needed) continue;
        node.needed = true;
        for (const auto& d : node.depends_on) wanted_nodes.push_back(d);
        for (const auto& r : node.references) wanted_nodes.push_back(r);
        if (node.group >= 0)
            for (const auto& member : wf.loop.coupling[node.group].nodes) wanted_nodes.push_back(member);
        if (increments)  // what a node reads from the previous increment shapes the later ones
            for (const auto& quantity : node.io.lagged_reads)
                for (const auto& p : producers_of(quantity)) wanted_nodes.push_back(p);
    }
    for (auto& node : model->nodes)
        if (!node.needed) node.prune_reason = "no requested output depends on it";

    // 7. order: Kahn over units (coupled groups condensed), declaration order breaking ties
    auto unit_of = [&](const ModelNode& node) {
        return node.group >= 0 ? "#group" + std::to_string(node.group) : node.spec.id;
    };
    for (Phase phase : {Phase::setup, Phase::increment}) {
        std::vector<std::string> units;
        std::map<std::string, std::set<std::string>> unit_depends;
        for (const auto& node : model->nodes) {
            if (!node.needed || !node.process || node.process->phase() != phase) continue;
            std::string unit = unit_of(node);
            if (std::find(units.begin(), units.end(), unit) == units.end()) units.push_back(unit);
            for (const auto& d : node.depends_on) {
                const ModelNode& dep = model->node(d);
                if (dep.process && dep.process->phase() != phase) {
                    if (phase == Phase::setup)
                        diagnostics.error("nodes." + node.spec.id, "runs once at setup but reads from '" + d +
                                                                       "', which runs every increment");
                    continue;
                }
                if (unit_of(dep) != unit) unit_depends[unit].insert(unit_of(dep));
            }
        }
        std::vector<std::string> ordered;
        std::set<std::string> done;
        while (ordered.size() < units.size()) {
            bool progressed = false;
            for (const auto& unit : units) {
                if (done.count(unit)) continue;
                const auto& deps = unit_depends[unit];
                if (std::all_of(deps.begin(), deps.end(), [&](const std::string& d) { return done.count(d) != 0; })) {
                    ordered.push_back(unit);
                    done.insert(unit);
                    progressed = true;
                    break;
                }
            }
            if (!progressed) {
                std::string cycle;
                for (const auto& unit : units)
                    if (!done.count(unit)) cycle += (cycle.empty() ? "" : ", ") + unit;
                diagnostics.error("nodes", "the nodes " + cycle +
                                               " depend on each other in a cycle; iterate them as a coupled group "
                                               "(loop.coupling) or make one read lagged");
                break;
            }
        }
        auto& steps = phase == Phase::setup ? model->setup_steps : model->increment_steps;
        for (const auto& unit : ordered) {
            Step step;
            if (unit.rfind("#group", 0) == 0) {
                step.group = std::stoi(unit.substr(6));
                step.nodes = wf.loop.coupling[step.group].nodes;
            } else {
                step.nodes = {unit};
            }
            steps.push_back(step);
        }
    }
    diagnostics.throw_if_any(label);

    // Nodes that will not run release their instance (their library stays open for listing).
    for (auto& node : model->nodes)
        if (!node.needed && node.process) node.instance.reset();
    return model;
}

}  // namespace tribosim::kernel
