#include "plugin_docs.hpp"

#include <charconv>
#include <cmath>
#include <memory>
#include <optional>
#include <sstream>
#include <type_traits>
#include <utility>
#include <variant>
#include <vector>

namespace tribosim::kernel {

namespace {

// Shortest text that reads back as the same double (1e-10, 0.1, 298.15).
std::string number_text(double value) {
    char buffer[64];
    auto result = std::to_chars(buffer, buffer + sizeof buffer, value);
    return std::string(buffer, result.ptr);
}

std::string default_text(const ParamSpec& spec) {
    return std::visit(
        [&](const auto& value) -> std::string {
            using T = std::decay_t<decltype(value)>;
            if constexpr (std::is_same_v<T, std::monostate>) {
                return "required";
            } else if constexpr (std::is_same_v<T, double>) {
                return "`" + number_text(value) + "`";
            } else if constexpr (std::is_same_v<T, long long>) {
                return "`" + std::to_string(value) + "`";
            } else if constexpr (std::is_same_v<T, bool>) {
                return value ? "`true`" : "`false`";
            } else if constexpr (std::is_same_v<T, std::string>) {
                // an optional node or file reference has the empty default "not given"
                if (value.empty() && (spec.type == ParamType::node || spec.type == ParamType::file)) return "not given";
                return "`\"" + value + "\"`";
            } else {
                std::string list;
                for (double item : value) list += (list.empty() ? "" : ", ") + number_text(item);
                return "`[" + list + "]`";
            }
        },
        spec.default_value);
}

std::string bound_text(const ParamSpec& spec, double bound) {
    if (spec.type == ParamType::integer && std::abs(bound) < 1e15) return std::to_string(static_cast<long long>(bound));
    return number_text(bound);
}

std::string bounds_text(const ParamSpec& spec) {
    const bool low = std::isfinite(spec.minimum), high = std::isfinite(spec.maximum);
    const std::string lower = bound_text(spec, spec.minimum), upper = bound_text(spec, spec.maximum);
    if (low && high) return (spec.exclusive_minimum ? "(" : "[") + lower + ", " + upper + "]";
    if (low) return (spec.exclusive_minimum ? "> " : ">= ") + lower;
    if (high) return "<= " + upper;
    return "";
}

std::string range_text(const ParamSpec& spec) {
    switch (spec.type) {
        case ParamType::number:
        case ParamType::integer: return bounds_text(spec);
        case ParamType::number_list: {
            std::string bounds = bounds_text(spec);
            return bounds.empty() ? "" : "each " + bounds;
        }
        case ParamType::string: {
            std::string list;
            for (const auto& choice : spec.choices) list += (list.empty() ? "" : ", ") + ("`" + choice + "`");
            return list;
        }
        case ParamType::body: return "a scene body";
        case ParamType::node: return "a `" + spec.node_kind + "` node";
        case ParamType::file: return "a file, relative to the workflow";
        case ParamType::boolean: return "";
    }
    return "";
}

// A table cell: '|' would end the cell.
std::string cell(const std::string& text) {
    std::string escaped;
    for (char c : text) escaped += c == '|' ? std::string("\\|") : std::string(1, c);
    return escaped;
}

// The io lists by name, in the order of NodeIo (const or not, as `io`).
template <class Io>
auto io_lists(Io& io) {
    using List = std::conditional_t<std::is_const_v<Io>, const std::vector<std::string>, std::vector<std::string>>;
    return std::vector<std::pair<const char*, List*>>{{"reads", &io.reads},
                                                      {"optional_reads", &io.optional_reads},
                                                      {"lagged_reads", &io.lagged_reads},
                                                      {"writes", &io.writes},
                                                      {"adds", &io.adds},
                                                      {"accumulates", &io.accumulates}};
}

Scene probe_scene(int nx, int ny, double spacing, const char* upper, const char* lower, double upper_speed,
                  double lower_speed) {
    Material steel;
    steel.name = "steel";
    steel.youngs_modulus = 210e9;
    steel.poisson_ratio = 0.3;
    steel.hardness = 6.6e9;
    steel.yield_stress = 2.0e9;
    steel.conductivity = 45.0;
    steel.density = 7850.0;
    steel.specific_heat = 470.0;
    Scene scene;
    scene.grid = Grid{nx, ny, spacing, spacing, Boundary::non_periodic};
    scene.bodies[0] = Body{upper, steel, upper_speed, 293.15};
    scene.bodies[1] = Body{lower, steel, lower_speed, 293.15};
    return scene;
}

// "temperature.disk" -> "temperature.<body2>" for the scene's second body.
std::string neutral_quantity(const std::string& quantity, const Scene& scene) {
    auto dot = quantity.find('.');
    if (dot == std::string::npos) return quantity;
    for (int k = 0; k < 2; ++k)
        if (quantity.substr(dot + 1) == scene.bodies[k].name)
            return quantity.substr(0, dot + 1) + "<body" + std::to_string(k + 1) + ">";
    return quantity;
}

// The schema's defaults as parameters; nothing when a parameter is required or a default body
// is not in `scene`.
std::optional<Params> default_params(const ParameterSchema& schema, const Scene& scene) {
    Params params;
    for (const auto& spec : schema.specs()) {
        if (spec.required()) return std::nullopt;
        if (spec.type == ParamType::body) {
            const auto& body = std::get<std::string>(spec.default_value);
            if (body != scene.bodies[0].name && body != scene.bodies[1].name) return std::nullopt;
        }
        params.set(spec.name, spec.default_value);
    }
    return params;
}

// The defaults, and the defaults with one choice or switch changed, each once.
std::vector<Params> parameter_variants(const ParameterSchema& schema, const Params& defaults) {
    std::vector<Params> variants{defaults};
    for (const auto& spec : schema.specs()) {
        std::vector<ParamValue> values;
        if (spec.type == ParamType::boolean) values.emplace_back(!std::get<bool>(spec.default_value));
        if (spec.type == ParamType::string)
            for (const auto& choice : spec.choices)
                if (choice != std::get<std::string>(spec.default_value)) values.emplace_back(choice);
        for (auto& value : values) {
            variants.push_back(defaults);
            variants.back().set(spec.name, std::move(value));
        }
    }
    return variants;
}

// The io() of the plugin configured with `params` on `scene`, a body's name written as
// <body1>/<body2>; nothing when the plugin refuses that configuration.
std::optional<NodeIo> configured_io(const LoadedPlugin& plugin, const Params& params, const Scene& scene) {
    try {
        std::unique_ptr<Plugin> object = plugin.create();
        auto* process = dynamic_cast<ProcessNode*>(object.get());
        if (process == nullptr) return std::nullopt;
        object->configure(params, scene);
        NodeIo io = process->io();
        for (auto& [name, list] : io_lists(io))
            for (auto& quantity : *list) quantity = neutral_quantity(quantity, scene);
        return io;
    } catch (...) {
        return std::nullopt;
    }
}

bool same_io(const NodeIo& a, const NodeIo& b) {
    auto la = io_lists(a), lb = io_lists(b);
    for (std::size_t i = 0; i < la.size(); ++i)
        if (*la[i].second != *lb[i].second) return false;
    return true;
}

bool is_service(const LoadedPlugin& plugin) {
    try {
        std::unique_ptr<Plugin> object = plugin.create();
        return dynamic_cast<ServicePlugin*>(object.get()) != nullptr;
    } catch (...) {
        return false;
    }
}

// Markdown code quotes left out, for the terminal.
std::string plain(std::string text) {
    std::erase(text, '`');
    return text;
}

std::string join(const std::vector<std::string>& items) {
    std::string text;
    for (const auto& item : items) text += (text.empty() ? "" : ", ") + item;
    return text;
}

}  // namespace

json schema_json(const ParameterSchema& schema) {
    json list = json::array();
    for (const auto& spec : schema.specs()) {
        json entry = {{"name", spec.name}, {"type", to_string(spec.type)}, {"description", spec.description}};
        if (!spec.unit.empty()) entry["unit"] = spec.unit;
        std::visit(
            [&](const auto& value) {
                using T = std::decay_t<decltype(value)>;
                if constexpr (std::is_same_v<T, std::monostate>)
                    entry["required"] = true;
                else
                    entry["default"] = value;
            },
            spec.default_value);
        if (std::isfinite(spec.minimum)) entry["minimum"] = spec.minimum;
        if (std::isfinite(spec.maximum)) entry["maximum"] = spec.maximum;
        if (spec.exclusive_minimum) entry["exclusive_minimum"] = true;
        if (!spec.choices.empty()) entry["choices"] = spec.choices;
        if (!spec.node_kind.empty()) entry["node_kind"] = spec.node_kind;
        list.push_back(entry);
    }
    return list;
}

std::string schema_markdown(const ParameterSchema& schema) {
    if (schema.specs().empty()) return "This plugin has no parameters.\n";
    std::ostringstream out;
    out << "| name | type | unit | default | range | description |\n";
    out << "|---|---|---|---|---|---|\n";
    for (const auto& spec : schema.specs())
        out << "| `" << spec.name << "` | " << to_string(spec.type) << " | " << cell(spec.unit) << " | "
            << cell(default_text(spec)) << " | " << cell(range_text(spec)) << " | " << cell(spec.description) << " |\n";
    return out.str();
}

PluginIo describe_io(const LoadedPlugin& plugin) {
    PluginIo result;
    if (is_service(plugin)) {
        result.known = PluginIo::Known::service;
        return result;
    }
    const ParameterSchema& schema = plugin.schema();
    const Scene first = probe_scene(16, 16, 1e-5, "upper", "lower", 0.0, 1.0);
    const Scene second = probe_scene(24, 20, 2e-5, "pin", "disk", 0.5, 2.0);
    auto first_defaults = default_params(schema, first), second_defaults = default_params(schema, second);
    if (!first_defaults || !second_defaults) return result;
    auto reference = configured_io(plugin, *first_defaults, first);
    auto on_second = configured_io(plugin, *second_defaults, second);
    if (!reference || !on_second || !same_io(*reference, *on_second)) return result;
    // a variant the plugin refuses (a combination that is invalid) says nothing about the io
    for (const auto& params : parameter_variants(schema, *first_defaults))
        if (auto io = configured_io(plugin, params, first); io && !same_io(*io, *reference)) return result;
    result.known = PluginIo::Known::fixed;
    result.io = *reference;
    return result;
}

json io_json(const PluginIo& io) {
    switch (io.known) {
        case PluginIo::Known::service: return "service";
        case PluginIo::Known::depends_on_parameters: return "depends on parameters";
        case PluginIo::Known::fixed: break;
    }
    json lists = json::object();
    for (const auto& [name, list] : io_lists(io.io)) lists[name] = *list;
    return lists;
}

json plugin_json(const LoadedPlugin& plugin) {
    return {{"name", plugin.info->name},         {"kind", plugin.info->kind},
            {"version", plugin.info->version},   {"summary", plugin.info->summary},
            {"file", plugin.file.string()},      {"parameters", schema_json(plugin.schema())},
            {"io", io_json(describe_io(plugin))}};
}

std::string plugin_text(const LoadedPlugin& plugin) {
    std::ostringstream out;
    out << plugin.info->name << " " << plugin.info->version << " (" << plugin.info->kind << ")\n"
        << "  " << plugin.info->summary << "\n"
        << "  file: " << plugin.file.string() << "\n\nparameters:\n";
    const auto& specs = plugin.schema().specs();
    if (specs.empty()) out << "  (none)\n";
    for (const auto& spec : specs) {
        out << "  " << spec.name << " (" << to_string(spec.type);
        if (!spec.unit.empty()) out << ", " << spec.unit;
        out << ")";
        out << (spec.required() ? ", required" : ", default " + plain(default_text(spec)));
        std::string range = plain(range_text(spec));
        if (!range.empty()) out << (spec.choices.empty() ? ", " : ", one of ") << range;
        out << "\n      " << spec.description << "\n";
    }
    PluginIo io = describe_io(plugin);
    switch (io.known) {
        case PluginIo::Known::service:
            out << "\nservice: answers queries of the nodes that reference it; reads and writes nothing\n";
            break;
        case PluginIo::Known::depends_on_parameters:
            out << "\nreads and writes: depend on the parameters (or the scene)\n";
            break;
        case PluginIo::Known::fixed:
            out << "\nreads and writes (the same for every scene and choice tried):\n";
            for (const auto& [name, list] : io_lists(io.io))
                if (!list->empty()) out << "  " << name << ": " << join(*list) << "\n";
            break;
    }
    return out.str();
}

}  // namespace tribosim::kernel
