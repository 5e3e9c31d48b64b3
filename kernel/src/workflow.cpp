#include "workflow.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>

#include "checker.hpp"

namespace tribosim::kernel {

namespace fs = std::filesystem;

double LoadProgram::at(double time) const {
    switch (kind) {
        case Kind::constant: return value;
        case Kind::ramp: return std::min(to, from + rate * time);
        case Kind::cycles: {
            // triangular: minimum at t = 0, maximum at period / 2
            double phase = std::fmod(time, period) / period;
            double shape = phase < 0.5 ? 2.0 * phase : 2.0 * (1.0 - phase);
            return minimum + (maximum - minimum) * shape;
        }
    }
    return value;
}

double LoadProgram::rise_time() const {
    return kind == Kind::ramp && rate > 0 ? (to - from) / rate : 0.0;
}

bool OutputRequest::log_y(const std::string& scalar) const {
    return series_log_y_all || std::find(series_log_y.begin(), series_log_y.end(), scalar) != series_log_y.end();
}

const NodeSpec* Workflow::node(const std::string& id) const {
    for (const auto& spec : nodes)
        if (spec.id == id) return &spec;
    return nullptr;
}

Override parse_override(const std::string& text) {
    auto eq = text.find('=');
    if (eq == std::string::npos || eq == 0)
        throw InputError("--set " + text, "expected PATH=VALUE, e.g. parameters.load=600");
    const std::string path = text.substr(0, eq), value = text.substr(eq + 1);
    check_json_text(value, "--set " + path);  // depth, duplicate keys, numbers beyond a double
    return {path, parse_value(value)};
}

namespace {

// Substitutes "$name" and "=expression" strings everywhere below `value`.
void substitute(json& value, const json& parameters, const std::string& path, Diagnostics& diagnostics) {
    if (value.is_string()) {
        const std::string text = value.get<std::string>();
        if (text.size() > 1 && text[0] == '$') {
            std::string name = text.substr(1);
            if (parameters.is_object() && parameters.contains(name)) {
                value = parameters.at(name);
            } else {
                std::vector<std::string> known;
                if (parameters.is_object())
                    for (const auto& [key, item] : parameters.items()) known.push_back(key);
                diagnostics.error(path, "unknown parameter '" + name + "'" + suggestion(name, known));
            }
        } else if (text.size() > 1 && text[0] == '=') {
            try {
                value = evaluate_expression(text.substr(1), parameters);
            } catch (const std::exception& error) {
                diagnostics.error(path, error.what());
            }
        }
    } else if (value.is_object()) {
        for (auto& [key, item] : value.items()) substitute(item, parameters, join_path(path, key), diagnostics);
    } else if (value.is_array()) {
        for (std::size_t i = 0; i < value.size(); ++i)
            substitute(value[i], parameters, path + "." + std::to_string(i), diagnostics);
    }
}

bool valid_identifier(const std::string& id) {
    return is_identifier(id);
}

// " (at most 64 characters)" when the name is too long for an identifier, else "".
std::string length_note(const std::string& name) {
    return name.size() > limits::kMaxNameLength ? " (at most " + std::to_string(limits::kMaxNameLength) +
                                                      " characters; this one has " + std::to_string(name.size()) + ")"
                                                : "";
}

// Grid spacing and size: a picometre (below any atomic spacing) to a kilometre.
constexpr double kMinimumLength = 1e-12, kMaximumLength = 1e3;

std::optional<std::pair<double, double>> number_pair(const ObjectChecker& checker, const std::string& key,
                                                     Diagnostics& diagnostics, bool positive) {
    const json* value = checker.get(key);
    if (!value) return std::nullopt;
    if (!value->is_array() || value->size() != 2 || !(*value)[0].is_number() || !(*value)[1].is_number()) {
        diagnostics.error(checker.path(key), "must be a pair of numbers [x, y]");
        return std::nullopt;
    }
    double a = (*value)[0].get<double>(), b = (*value)[1].get<double>();
    if (positive && !(a > 0 && b > 0 && std::isfinite(a) && std::isfinite(b))) {
        diagnostics.error(checker.path(key), "both values must be positive");
        return std::nullopt;
    }
    // 1e-300 m would pass as positive and make the influence coefficients infinite
    if (positive && !(a >= kMinimumLength && b >= kMinimumLength && a <= kMaximumLength && b <= kMaximumLength)) {
        diagnostics.error(checker.path(key), "values must lie in " + format_number(kMinimumLength) + " .. " +
                                                 format_number(kMaximumLength) + " m");
        return std::nullopt;
    }
    return std::make_pair(a, b);
}

void read_grid(const json& value, Grid& grid, Diagnostics& diagnostics) {
    ObjectChecker checker(value, "scene.grid", diagnostics, {"points", "spacing", "size", "boundary"});
    if (!checker.ok()) return;
    if (const json* points = checker.get("points")) {
        bool good = points->is_array() && points->size() == 2;
        for (std::size_t i = 0; good && i < 2; ++i)
            good = (*points)[i].is_number_integer() && (*points)[i].get<long long>() >= 1 &&
                   (*points)[i].get<long long>() <= limits::kMaxGridAxisPoints;
        if (!good) {
            diagnostics.error("scene.grid.points",
                              "must be two integers [nx, ny] in 1 .. " + std::to_string(limits::kMaxGridAxisPoints));
        } else if (const long long total = (*points)[0].get<long long>() * (*points)[1].get<long long>();
                   total > limits::kMaxGridPoints) {
            // refused before any field is allocated: a field takes 8 bytes a point, the padded
            // transforms of a non-periodic contact about 64 (docs/workflows.md, Limits)
            diagnostics.error("scene.grid.points", "a grid of " + std::to_string(total) + " points; at most " +
                                                       std::to_string(limits::kMaxGridPoints) +
                                                       " (2048 x 2048, about 1.5 GB of fields and transforms)");
        } else {
            grid.nx = (*points)[0].get<int>();
            grid.ny = (*points)[1].get<int>();
        }
    } else {
        checker.missing("points");
    }
    auto spacing = number_pair(checker, "spacing", diagnostics, true);
    auto size = number_pair(checker, "size", diagnostics, true);
    if (checker.has("spacing") && checker.has("size")) {
        diagnostics.error("scene.grid", "give either 'spacing' or 'size', not both");
    } else if (spacing) {
        grid.dx = spacing->first;
        grid.dy = spacing->second;
    } else if (size && grid.nx > 0 && grid.ny > 0) {
        grid.dx = size->first / grid.nx;
        grid.dy = size->second / grid.ny;
        if (grid.dx < kMinimumLength || grid.dy < kMinimumLength)
            diagnostics.error("scene.grid.size", "gives a spacing below " + format_number(kMinimumLength) + " m");
    } else if (!checker.has("spacing") && !checker.has("size")) {
        diagnostics.error("scene.grid", "give 'spacing' (m) or 'size' (m)");
    }
    if (auto boundary = checker.string("boundary", false, {"non_periodic", "periodic", "line_contact"}))
        grid.boundary = boundary_from_string(*boundary);
}

Material read_material(const std::string& name, const json& value, Diagnostics& diagnostics) {
    std::string path = "scene.materials." + name;
    ObjectChecker checker(value, path, diagnostics,
                          {"youngs_modulus", "poisson_ratio", "hardness", "yield_stress", "conductivity", "density",
                           "specific_heat", "description"});
    Material material;
    material.name = name;
    if (!checker.ok()) return material;
    const double inf = std::numeric_limits<double>::infinity();
    material.youngs_modulus = checker.number("youngs_modulus", true, "Pa", 1e5, 1e16).value_or(0.0);
    material.poisson_ratio = checker.number("poisson_ratio", true, "1", -0.999, 0.5).value_or(0.0);
    material.hardness = checker.number("hardness", false, "Pa", 0.0, 1e12).value_or(0.0);
    material.yield_stress = checker.number("yield_stress", false, "Pa", 0.0, 1e12).value_or(0.0);
    material.conductivity = checker.number("conductivity", false, "W/(m K)", 0.0, 1e4, true).value_or(0.0);
    material.density = checker.number("density", false, "kg/m^3", 0.0, 1e5, true).value_or(0.0);
    material.specific_heat = checker.number("specific_heat", false, "J/(kg K)", 0.0, 1e5, true).value_or(0.0);
    (void)inf;
    checker.string("description", false);
    return material;
}

void read_scene(const json& value, Scene& scene, Diagnostics& diagnostics) {
    ObjectChecker checker(value, "scene", diagnostics, {"grid", "materials", "bodies"});
    if (!checker.ok()) return;
    if (const json* grid = checker.get("grid"))
        read_grid(*grid, scene.grid, diagnostics);
    else
        checker.missing("grid");

    std::map<std::string, Material> materials;
    if (const json* list = checker.get("materials")) {
        if (!list->is_object() || list->empty()) {
            diagnostics.error("scene.materials", "must be an object of named materials");
        } else {
            for (const auto& [name, item] : list->items()) materials[name] = read_material(name, item, diagnostics);
        }
    } else {
        checker.missing("materials");
    }

    const json* bodies = checker.get("bodies");
    if (!bodies) {
        checker.missing("bodies");
        return;
    }
    if (!bodies->is_object() || bodies->size() != 2) {
        diagnostics.error("scene.bodies", "must be an object with exactly two bodies (body 1 first)");
        return;
    }
    int index = 0;
    for (const auto& [name, item] : bodies->items()) {
        std::string path = "scene.bodies." + name;
        Body& body = scene.bodies[index++];
        body.name = name;
        if (!valid_identifier(name))
            diagnostics.error(path, "body names must match [a-z][a-z0-9_]*" + length_note(name));
        ObjectChecker body_checker(item, path, diagnostics, {"material", "speed", "bulk_temperature"});
        if (!body_checker.ok()) continue;
        std::vector<std::string> names;
        for (const auto& [material_name, m] : materials) names.push_back(material_name);
        if (auto material = body_checker.string("material", true)) {
            auto it = materials.find(*material);
            if (it == materials.end())
                diagnostics.error(body_checker.path("material"),
                                  "unknown material '" + *material + "'" + suggestion(*material, names));
            else
                body.material = it->second;
        }
        body.speed = body_checker.number("speed", false, "m/s", -1e3, 1e3).value_or(0.0);
        body.bulk_temperature = body_checker.number("bulk_temperature", false, "K", 0.0, 1e4, true).value_or(293.15);
    }
}

void read_load(const json& value, const std::string& path, LoadProgram& load, Diagnostics& diagnostics) {
    if (value.is_number()) {
        double v = value.get<double>();
        if (auto problem = range_problem(v, 0.0, 1e9, false, "N"); !problem.empty()) diagnostics.error(path, problem);
        load.kind = LoadProgram::Kind::constant;
        load.value = v;
        return;
    }
    ObjectChecker checker(value, path, diagnostics, {"ramp", "cycles"});
    if (!checker.ok()) return;
    if (const json* ramp = checker.get("ramp")) {
        ObjectChecker r(*ramp, path + ".ramp", diagnostics, {"rate", "to", "from"});
        load.kind = LoadProgram::Kind::ramp;
        load.rate = r.number("rate", true, "N/s", 0.0, 1e12, true).value_or(1.0);
        load.to = r.number("to", true, "N", 0.0, 1e9).value_or(0.0);
        load.from = r.number("from", false, "N", 0.0, 1e9).value_or(0.0);
        if (load.from > load.to) diagnostics.error(path + ".ramp.from", "must not exceed 'to'");
    } else if (const json* cycles = checker.get("cycles")) {
        ObjectChecker c(*cycles, path + ".cycles", diagnostics, {"minimum", "maximum", "period"});
        load.kind = LoadProgram::Kind::cycles;
        load.minimum = c.number("minimum", true, "N", 0.0, 1e9).value_or(0.0);
        load.maximum = c.number("maximum", true, "N", 0.0, 1e9).value_or(0.0);
        load.period = c.number("period", true, "s", 0.0, 1e9, true).value_or(1.0);
        if (load.minimum > load.maximum) diagnostics.error(path + ".cycles", "minimum exceeds maximum");
    } else {
        diagnostics.error(path, "must be a number (N), {\"ramp\": ...} or {\"cycles\": ...}");
    }
}

void read_loop(const json& value, const Scene& scene, LoopProgram& loop, Diagnostics& diagnostics) {
    ObjectChecker checker(value, "loop", diagnostics,
                          {"type", "load", "increments", "time_step", "duration", "sliding_speed", "coupling"});
    if (!checker.ok()) return;
    auto type = checker.string("type", true, {"single", "increments"});
    loop.type =
        type == std::optional<std::string>("increments") ? LoopProgram::Type::increments : LoopProgram::Type::single;
    if (const json* load = checker.get("load"))
        read_load(*load, "loop.load", loop.load, diagnostics);
    else
        checker.missing("load");
    loop.sliding_speed = std::abs(scene.sliding_speed());
    if (auto speed = checker.number("sliding_speed", false, "m/s", 0.0, 1e3)) loop.sliding_speed = *speed;

    if (loop.type == LoopProgram::Type::single) {
        for (const char* key : {"increments", "time_step", "duration"})
            if (checker.has(key)) diagnostics.error(checker.path(key), "only for \"type\": \"increments\"");
        loop.increments = 1;
    } else {
        loop.increments = static_cast<int>(checker.integer("increments", true, 1, 1000000).value_or(1));
        auto time_step = checker.number("time_step", false, "s", 0.0, 1e9, true);
        auto duration = checker.number("duration", false, "s", 0.0, 1e12, true);
        if (time_step && duration) diagnostics.error("loop", "give 'time_step' or 'duration', not both");
        if (time_step)
            loop.time_step = *time_step;
        else if (duration)
            loop.time_step = *duration / loop.increments;
        else if (loop.load.kind == LoadProgram::Kind::ramp && loop.load.rise_time() > 0)
            loop.time_step = loop.load.rise_time() / loop.increments;
        else if (!checker.has("time_step") && !checker.has("duration"))
            diagnostics.error("loop", "give 'time_step' (s) or 'duration' (s) for an increment loop");
    }

    if (const json* coupling = checker.get("coupling")) {
        if (!coupling->is_array()) {
            diagnostics.error("loop.coupling", "must be a list of coupled groups");
        } else {
            for (std::size_t i = 0; i < coupling->size(); ++i) {
                std::string path = "loop.coupling." + std::to_string(i);
                ObjectChecker g((*coupling)[i], path, diagnostics,
                                {"nodes", "monitor", "tolerance", "relaxation", "relax", "max_iterations"});
                if (!g.ok()) continue;
                CouplingGroup group;
                const json* nodes = g.get("nodes");
                if (!nodes || !nodes->is_array() || nodes->size() < 2) {
                    diagnostics.error(g.path("nodes"), "must list at least two node ids");
                } else {
                    for (const auto& id : *nodes) {
                        if (id.is_string())
                            group.nodes.push_back(id.get<std::string>());
                        else
                            diagnostics.error(g.path("nodes"), "node ids must be strings");
                    }
                }
                group.monitor = g.string("monitor", true).value_or("");
                group.tolerance = g.number("tolerance", false, "1", 0.0, 1.0, true).value_or(1e-4);
                group.relaxation = g.number("relaxation", false, "1", 0.0, 1.0, true).value_or(1.0);
                group.relax = g.string("relax", false).value_or("");
                group.max_iterations = static_cast<int>(g.integer("max_iterations", false, 1, 100000).value_or(50));
                loop.coupling.push_back(group);
            }
        }
    }
}

std::vector<std::string> string_list(const json* value, const std::string& path, Diagnostics& diagnostics) {
    std::vector<std::string> result;
    if (!value) return result;
    if (!value->is_array()) {
        diagnostics.error(path, "must be a list of names");
        return result;
    }
    for (std::size_t i = 0; i < value->size(); ++i) {
        if ((*value)[i].is_string())
            result.push_back((*value)[i].get<std::string>());
        else
            diagnostics.error(path + "." + std::to_string(i), "must be a string");
    }
    return result;
}

void read_outputs(const json& value, OutputRequest& outputs, Diagnostics& diagnostics) {
    ObjectChecker checker(value, "outputs", diagnostics, {"scalars", "fields", "series", "series_log_y", "units"});
    if (!checker.ok()) return;
    outputs.scalars = string_list(checker.get("scalars"), "outputs.scalars", diagnostics);
    outputs.series = string_list(checker.get("series"), "outputs.series", diagnostics);
    if (const json* log_y = checker.get("series_log_y")) {
        if (log_y->is_boolean())
            outputs.series_log_y_all = log_y->get<bool>();
        else
            outputs.series_log_y = string_list(log_y, "outputs.series_log_y", diagnostics);
        if (!outputs.series_log_y_all && !log_y->is_boolean() && log_y->is_array() && outputs.series.empty())
            diagnostics.error("outputs.series_log_y", "applies to series figures; list the scalars in outputs.series");
    }
    if (const json* units = checker.get("units")) {
        if (!units->is_object()) {
            diagnostics.error("outputs.units", "must map scalar names or parameter paths to unit strings");
        } else {
            for (const auto& [name, unit] : units->items()) {
                if (unit.is_string())
                    outputs.units[name] = unit.get<std::string>();
                else
                    diagnostics.error(join_path("outputs.units", name), "must be a unit string, e.g. \"m/s\"");
            }
        }
    }
    for (const auto& list : {outputs.scalars, outputs.series})
        for (const auto& name : list)
            if (name.find('.') == std::string::npos)
                diagnostics.error("outputs", "scalar '" + name + "' must be named <node>.<quantity> or <node>.*");
    if (const json* fields = checker.get("fields")) {
        if (!fields->is_array()) {
            diagnostics.error("outputs.fields", "must be a list");
        } else {
            for (std::size_t i = 0; i < fields->size(); ++i) {
                const json& item = (*fields)[i];
                std::string path = "outputs.fields." + std::to_string(i);
                if (item.is_string()) {
                    outputs.fields.push_back({item.get<std::string>(), false});
                } else {
                    ObjectChecker f(item, path, diagnostics, {"name", "at"});
                    if (!f.ok()) continue;
                    auto name = f.string("name", true);
                    auto at = f.string("at", false, {"last", "every"});
                    if (name) outputs.fields.push_back({*name, at == std::optional<std::string>("every")});
                }
            }
        }
    }
    if (outputs.scalars.empty() && outputs.fields.empty() && outputs.series.empty())
        diagnostics.error("outputs", "requests nothing: list scalars, fields or series");
}

// sweep.bisect, or the bisection of a map's transition line: the bisected path, its range, the
// resolution and the criterion scalar.
void check_bisect(const json& bisect, const std::string& path, Diagnostics& diagnostics) {
    ObjectChecker b(bisect, path, diagnostics, {"path", "low", "high", "resolution", "until", "not_converged"});
    if (!b.ok()) return;
    b.string("path", true);
    auto low = b.number("low", true, "");
    auto high = b.number("high", true, "");
    auto resolution = b.number("resolution", true, "", 0.0, std::numeric_limits<double>::infinity(), true);
    b.string("until", true);
    b.string("not_converged", false, {"undetermined", "failed"});  // a point that did not converge
    if (low && high && !(*low < *high)) {
        diagnostics.error(path, "'low' must be below 'high'");
    } else if (low && high && resolution) {
        // the bracket shrinks by halving; below a few spacings of the doubles at its ends the
        // midpoint equals an end and the bisection would never stop
        const double largest = std::max(std::abs(*low), std::abs(*high));
        const double spacing = std::nextafter(largest, std::numeric_limits<double>::infinity()) - largest;
        if (!(*resolution >= 4.0 * spacing))
            diagnostics.error(path + ".resolution", "value " + format_number(*resolution) +
                                                        " is below 4 spacings of the doubles in the bracket (" +
                                                        format_number(4.0 * spacing) +
                                                        "); the bisection could not reach it");
    }
}

// sweep.map: a map of one scalar over the two varied paths of a grid sweep.
void check_map(const json& map, const json* grid, Diagnostics& diagnostics) {
    ObjectChecker checker(map, "sweep.map", diagnostics, {"scalar", "x", "y", "log", "failed", "levels", "transition"});
    if (!checker.ok()) return;
    if (!grid) {
        diagnostics.error("sweep.map",
                          "needs a 'grid' sweep (a bisection gives transition.csv; overlay it with "
                          "'transition' in the map of a grid sweep)");
        return;
    }
    for (const char* key : {"scalar", "failed"})
        if (auto name = checker.string(key, std::string(key) == "scalar"); name && name->find('.') == std::string::npos)
            diagnostics.error(checker.path(key), "scalar '" + *name + "' must be named <node>.<quantity>");
    auto x = checker.string("x", true), y = checker.string("y", true);
    checker.boolean("log", false);
    // a transition line: a transition.csv (or run folder) to read, or {"bisect": {...}} to run first
    if (const json* transition = checker.get("transition")) {
        if (transition->is_object()) {
            ObjectChecker t(*transition, "sweep.map.transition", diagnostics, {"bisect"});
            if (const json* bisect = t.get("bisect"))
                check_bisect(*bisect, "sweep.map.transition.bisect", diagnostics);
            else
                diagnostics.error("sweep.map.transition", "an object here needs 'bisect' (the bisection to run)");
        } else if (!transition->is_string()) {
            diagnostics.error("sweep.map.transition",
                              "must be a transition.csv or run folder (string) or {\"bisect\": {...}}");
        }
    }
    if (const json* levels = checker.get("levels")) {
        if (!levels->is_array() || levels->empty() ||
            !std::all_of(levels->begin(), levels->end(), [](const json& v) { return v.is_number(); }))
            diagnostics.error("sweep.map.levels", "must be a non-empty list of numbers (the iso-values)");
    }
    if (!x || !y || !grid->is_object()) return;
    if (*x == *y) diagnostics.error("sweep.map.y", "must differ from 'x'");
    for (const auto& [key, path] : {std::pair<std::string, std::string>{"x", *x}, {"y", *y}}) {
        if (!grid->contains(path)) {
            diagnostics.error(checker.path(key), "'" + path + "' is not a path of sweep.grid");
            continue;
        }
        const json& values = (*grid)[path];
        if (values.is_array() &&
            !std::all_of(values.begin(), values.end(), [](const json& v) { return v.is_number(); }))
            diagnostics.error(join_path("sweep.grid", path), "a map axis takes numbers only");
    }
    for (const auto& [path, values] : grid->items())
        if (path != *x && path != *y && values.is_array() && values.size() > 1)
            diagnostics.error("sweep.map", "the grid also varies '" + path + "'; a map needs exactly two varied paths");
}

void check_sweep(const json& sweep, Diagnostics& diagnostics) {
    ObjectChecker checker(sweep, "sweep", diagnostics, {"grid", "bisect", "over", "reference_points", "map"});
    if (!checker.ok()) return;
    if (checker.has("grid") == checker.has("bisect")) {
        diagnostics.error("sweep", "give exactly one of 'grid' or 'bisect'");
        return;
    }
    auto check_values = [&](const json& object, const std::string& path) {
        if (!object.is_object() || object.empty()) {
            diagnostics.error(path, "must map parameter paths to lists of values");
            return;
        }
        for (const auto& [key, values] : object.items())
            if (!values.is_array() || values.empty())
                diagnostics.error(join_path(path, key), "must be a non-empty list of values");
    };
    // points of a grid (or lines of a bisection): the product of the list lengths, refused
    // before any point is expanded
    auto count_points = [&](const json* object, const std::string& path) {
        if (!object || !object->is_object()) return;
        long long count = 1;
        for (const auto& [key, values] : object->items()) {
            if (!values.is_array() || values.empty()) return;
            count = std::min<long long>(count * static_cast<long long>(values.size()), limits::kMaxSweepPoints + 1);
        }
        if (count > limits::kMaxSweepPoints)
            diagnostics.error(path, "more than " + std::to_string(limits::kMaxSweepPoints) +
                                        " points (the product of the list lengths)");
    };
    if (const json* grid = checker.get("grid")) {
        check_values(*grid, "sweep.grid");
        count_points(grid, "sweep.grid");
    }
    if (const json* bisect = checker.get("bisect")) check_bisect(*bisect, "sweep.bisect", diagnostics);
    if (const json* over = checker.get("over")) count_points(over, "sweep.over");
    if (const json* over = checker.get("over")) check_values(*over, "sweep.over");
    if (checker.has("over") && checker.has("grid")) diagnostics.error("sweep.over", "only with 'bisect'");
    if (const json* map = checker.get("map")) check_map(*map, checker.get("grid"), diagnostics);
    if (const json* reference = checker.get("reference_points")) {
        // {"label": ..., "load": [...], "speed": [...]} or a list of such sets
        auto check_set = [&](const json& set, const std::string& path) {
            if (!set.is_object()) {
                diagnostics.error(path, "must be an object of equally long lists (and an optional 'label')");
                return;
            }
            std::size_t length = 0;
            for (const auto& [key, values] : set.items()) {
                if (key == "label" || key == "note") continue;
                if (!values.is_array() || values.empty() ||
                    !std::all_of(values.begin(), values.end(), [](const json& v) { return v.is_number(); }))
                    diagnostics.error(join_path(path, key), "must be a list of numbers");
                else if (length && values.size() != length)
                    diagnostics.error(join_path(path, key), "length differs");
                else
                    length = values.size();
            }
        };
        if (reference->is_array())
            for (std::size_t i = 0; i < reference->size(); ++i)
                check_set((*reference)[i], "sweep.reference_points." + std::to_string(i));
        else
            check_set(*reference, "sweep.reference_points");
    }
}

void check_variants(const json& variants, Diagnostics& diagnostics) {
    if (!variants.is_object() || variants.empty()) {
        diagnostics.error("variants", "must map variant names to {path: value} objects");
        return;
    }
    for (const auto& [name, sets] : variants.items()) {
        if (!valid_identifier(name))
            diagnostics.error("variants." + name, "variant names must match [a-z][a-z0-9_]*" + length_note(name));
        if (name == "base")
            diagnostics.error("variants.base", "'base' is the workflow as written; choose another name");
        if (!sets.is_object()) diagnostics.error("variants." + name, "must be an object of {path: value}");
    }
}

// The paths a sweep or the variants override must exist in the workflow (as --set requires),
// checked here rather than found at every point after the first results were written.
void check_override_paths(const json& raw, Diagnostics& diagnostics) {
    auto check = [&](const std::string& path, const json& value, const std::string& where) {
        auto parts = split_path(path);
        if (parts.size() == 2 && parts[0] == "parameters") {
            const json* parameters = find_path(raw, "parameters");
            if (!parameters || !parameters->is_object() || !parameters->contains(parts[1])) {
                std::vector<std::string> known;
                if (parameters && parameters->is_object())
                    for (const auto& [key, item] : parameters->items()) known.push_back(key);
                diagnostics.error(where,
                                  "no parameter '" + parts[1] + "' in the workflow" + suggestion(parts[1], known));
            }
            return;
        }
        json copy = raw;
        try {
            set_path(copy, path, value);
        } catch (const std::exception& error) {
            diagnostics.error(where, error.what());
        }
    };
    const json* sweep = find_path(raw, "sweep");
    if (sweep && sweep->is_object()) {
        for (const char* key : {"grid", "over"})
            if (const json* object = find_path(*sweep, key); object && object->is_object())
                for (const auto& [path, values] : object->items())
                    if (values.is_array() && !values.empty())
                        check(path, values[0], join_path(std::string("sweep.") + key, path));
        if (const json* path = find_path(*sweep, "bisect.path"); path && path->is_string())
            check(path->get<std::string>(), json(0.0), "sweep.bisect.path");
    }
    const json* variants = find_path(raw, "variants");
    if (variants && variants->is_object())
        for (const auto& [name, sets] : variants->items())
            if (sets.is_object())
                for (const auto& [path, value] : sets.items()) check(path, value, "variants." + name + "." + path);
}

}  // namespace

Workflow build_workflow(const fs::path& file, json raw, const std::vector<Override>& overrides) {
    Diagnostics diagnostics;
    Workflow workflow;
    workflow.file = file;
    const std::string label = file.string();

    if (!raw.is_object()) {
        diagnostics.error("", "a workflow must be a JSON object");
        diagnostics.throw_if_any(label);
    }
    for (const auto& override : overrides) {
        auto parts = split_path(override.path);
        if (parts.size() == 2 && parts[0] == "parameters") {
            const json* parameters = find_path(raw, "parameters");
            if (!parameters || !parameters->contains(parts[1])) {
                std::vector<std::string> known;
                if (parameters && parameters->is_object())
                    for (const auto& [key, item] : parameters->items()) known.push_back(key);
                diagnostics.error("--set " + override.path,
                                  "no parameter '" + parts[1] + "' in the workflow" + suggestion(parts[1], known));
                continue;
            }
        }
        try {
            set_path(raw, override.path, override.value);
        } catch (const std::exception& error) {
            diagnostics.error("--set " + override.path, error.what());
        }
    }
    diagnostics.throw_if_any(label);
    workflow.raw = raw;

    {
        ObjectChecker top(
            raw, "", diagnostics,
            {"schema", "description", "parameters", "scene", "nodes", "loop", "sweep", "variants", "outputs"});
        if (auto schema = top.string("schema", true); schema && *schema != kWorkflowSchema)
            diagnostics.error("schema", "unsupported schema '" + *schema + "', expected '" + kWorkflowSchema + "'");
        top.string("description", false);
    }

    // Parameters may use earlier parameters; then every other section is substituted.
    json parameters = json::object();
    if (raw.contains("parameters")) {
        if (!raw["parameters"].is_object()) {
            diagnostics.error("parameters", "must be an object of named values");
        } else {
            for (const auto& [name, item] : raw["parameters"].items()) {
                // capitals allowed: a parameter may carry a symbol's name (swift_B)
                if (!is_identifier(name, true))
                    diagnostics.error("parameters." + name,
                                      "parameter names must match [A-Za-z][A-Za-z0-9_]*" + length_note(name));
                json value = item;
                substitute(value, parameters, "parameters." + name, diagnostics);
                parameters[name] = value;
            }
        }
    }
    json resolved = raw;
    resolved["parameters"] = parameters;
    for (auto& [key, item] : resolved.items())
        if (key != "parameters" && key != "sweep" && key != "variants") substitute(item, parameters, key, diagnostics);
    workflow.resolved = resolved;

    if (const json* scene = find_path(resolved, "scene"))
        read_scene(*scene, workflow.scene, diagnostics);
    else
        diagnostics.error("scene", "required key is missing");

    if (const json* nodes = find_path(resolved, "nodes"); nodes && nodes->is_object() && !nodes->empty()) {
        for (const auto& [id, item] : nodes->items()) {
            std::string path = "nodes." + id;
            if (!valid_identifier(id)) diagnostics.error(path, "node ids must match [a-z][a-z0-9_]*" + length_note(id));
            ObjectChecker checker(item, path, diagnostics, {"plugin", "params", "description"});
            if (!checker.ok()) continue;
            NodeSpec spec;
            spec.id = id;
            spec.plugin = checker.string("plugin", true).value_or("");
            if (checker.has("plugin") && item["plugin"].is_string() && spec.plugin.empty())
                diagnostics.error(path + ".plugin", "is empty: name a plugin, e.g. \"contact.polonsky_keer\"");
            checker.string("description", false);
            spec.params = item.contains("params") ? item["params"] : json::object();
            if (!spec.params.is_object()) {
                diagnostics.error(path + ".params", "must be an object");
                spec.params = json::object();
            }
            workflow.nodes.push_back(std::move(spec));
        }
    } else {
        diagnostics.error("nodes", nodes ? "must be a non-empty object of nodes" : "required key is missing");
    }

    if (const json* loop = find_path(resolved, "loop"))
        read_loop(*loop, workflow.scene, workflow.loop, diagnostics);
    else
        diagnostics.error("loop", "required key is missing");
    if (const json* outputs = find_path(resolved, "outputs"))
        read_outputs(*outputs, workflow.outputs, diagnostics);
    else
        diagnostics.error("outputs", "required key is missing");

    // Errors so far leave a workflow whose nodes can still be checked; structural ones cannot.
    bool structural = workflow.nodes.empty() || !resolved.contains("scene") || !resolved.contains("loop") ||
                      !resolved.contains("outputs");
    if (!structural) {
        workflow.problems = diagnostics.list();
        diagnostics = Diagnostics();
    }
    // null (e.g. --set sweep=null) means absent: run the workflow as one plain point
    if (const json* sweep = find_path(raw, "sweep"); sweep && !sweep->is_null()) {
        workflow.sweep = *sweep;
        // null also means absent for the map's transition line (--set sweep.map.transition=null)
        if (json* map = workflow.sweep.is_object() && workflow.sweep.contains("map") ? &workflow.sweep["map"] : nullptr;
            map && map->is_object() && map->contains("transition") && (*map)["transition"].is_null())
            map->erase("transition");
        check_sweep(workflow.sweep, diagnostics);
    }
    if (const json* variants = find_path(raw, "variants"); variants && !variants->is_null()) {
        check_variants(*variants, diagnostics);
        workflow.variants = *variants;
    }
    check_override_paths(raw, diagnostics);
    diagnostics.throw_if_any(label);
    return workflow;
}

Workflow read_workflow(const fs::path& file, const std::vector<Override>& overrides) {
    const std::string label = file.string();
    // a FIFO would block the open, a device never ends: regular files only, checked by stat
    std::error_code error;
    const auto status = fs::status(file, error);
    if (error || !fs::exists(status)) throw WorkflowError(label, {{"", "cannot open the workflow file: no such file"}});
    if (!fs::is_regular_file(status))
        throw WorkflowError(label, {{"", std::string("is ") +
                                             (fs::is_directory(status) ? "a directory"
                                              : fs::is_fifo(status)    ? "a FIFO"
                                                                       : "not a regular file (a device or socket)") +
                                             "; a workflow is a regular JSON file"}});
    const auto bytes = fs::file_size(file, error);
    if (!error && bytes > limits::kMaxWorkflowBytes)
        throw WorkflowError(label, {{"", "file of " + std::to_string(bytes) + " bytes; a workflow has at most " +
                                             std::to_string(limits::kMaxWorkflowBytes) + " bytes"}});
    std::ifstream stream(file, std::ios::binary);
    if (!stream) throw WorkflowError(label, {{"", "cannot open the workflow file"}});
    std::stringstream buffer;
    buffer << stream.rdbuf();
    const std::string text = buffer.str();
    if (text.size() > limits::kMaxWorkflowBytes)
        throw WorkflowError(label, {{"", "more than " + std::to_string(limits::kMaxWorkflowBytes) +
                                             " bytes; a workflow has at most that"}});
    json raw = parse_json_document(text, label);
    return build_workflow(file, std::move(raw), overrides);
}

}  // namespace tribosim::kernel
