#include "tribosim/params.hpp"

#include "tribosim/errors.hpp"
#include "tribosim/node.hpp"

namespace tribosim {

std::string to_string(ParamType type) {
    switch (type) {
        case ParamType::number: return "number";
        case ParamType::integer: return "integer";
        case ParamType::boolean: return "boolean";
        case ParamType::string: return "string";
        case ParamType::number_list: return "number_list";
        case ParamType::body: return "body";
        case ParamType::node: return "node";
        case ParamType::file: return "file";
    }
    return "unknown";
}

ParameterSchema& ParameterSchema::add(ParamSpec spec) {
    for (const auto& existing : specs_)
        if (existing.name == spec.name) throw std::logic_error("parameter declared twice: " + spec.name);
    specs_.push_back(std::move(spec));
    return *this;
}

ParameterSchema& ParameterSchema::number(const std::string& name, const std::string& unit,
                                         const std::string& description, std::optional<double> default_value,
                                         Range range) {
    ParamSpec spec;
    spec.name = name;
    spec.type = ParamType::number;
    spec.unit = unit;
    spec.description = description;
    if (default_value) spec.default_value = *default_value;
    spec.minimum = range.minimum;
    spec.maximum = range.maximum;
    spec.exclusive_minimum = range.exclusive_minimum;
    return add(std::move(spec));
}

ParameterSchema& ParameterSchema::integer(const std::string& name, const std::string& description,
                                          std::optional<long long> default_value, Range range) {
    ParamSpec spec;
    spec.name = name;
    spec.type = ParamType::integer;
    spec.unit = "1";
    spec.description = description;
    if (default_value) spec.default_value = *default_value;
    spec.minimum = range.minimum;
    spec.maximum = range.maximum;
    spec.exclusive_minimum = range.exclusive_minimum;
    return add(std::move(spec));
}

ParameterSchema& ParameterSchema::boolean(const std::string& name, const std::string& description,
                                          std::optional<bool> default_value) {
    ParamSpec spec;
    spec.name = name;
    spec.type = ParamType::boolean;
    spec.unit = "";
    spec.description = description;
    if (default_value) spec.default_value = *default_value;
    return add(std::move(spec));
}

ParameterSchema& ParameterSchema::string(const std::string& name, const std::string& description,
                                         std::optional<std::string> default_value, std::vector<std::string> choices) {
    ParamSpec spec;
    spec.name = name;
    spec.type = ParamType::string;
    spec.unit = "";
    spec.description = description;
    if (default_value) spec.default_value = *default_value;
    spec.choices = std::move(choices);
    return add(std::move(spec));
}

ParameterSchema& ParameterSchema::number_list(const std::string& name, const std::string& unit,
                                              const std::string& description,
                                              std::optional<std::vector<double>> default_value, Range range) {
    ParamSpec spec;
    spec.name = name;
    spec.type = ParamType::number_list;
    spec.unit = unit;
    spec.description = description;
    if (default_value) spec.default_value = *default_value;
    spec.minimum = range.minimum;
    spec.maximum = range.maximum;
    spec.exclusive_minimum = range.exclusive_minimum;
    return add(std::move(spec));
}

ParameterSchema& ParameterSchema::body(const std::string& name, const std::string& description,
                                       std::optional<std::string> default_value) {
    ParamSpec spec;
    spec.name = name;
    spec.type = ParamType::body;
    spec.unit = "";
    spec.description = description;
    if (default_value) spec.default_value = *default_value;
    return add(std::move(spec));
}

ParameterSchema& ParameterSchema::node(const std::string& name, const std::string& node_kind,
                                       const std::string& description, bool required) {
    ParamSpec spec;
    spec.name = name;
    spec.type = ParamType::node;
    spec.unit = "";
    spec.description = description;
    spec.node_kind = node_kind;
    if (!required) spec.default_value = std::string();  // empty id: not given
    return add(std::move(spec));
}

ParameterSchema& ParameterSchema::file(const std::string& name, const std::string& description, bool required) {
    ParamSpec spec;
    spec.name = name;
    spec.type = ParamType::file;
    spec.unit = "";
    spec.description = description;
    if (!required) spec.default_value = std::string();
    return add(std::move(spec));
}

const ParamSpec* ParameterSchema::find(const std::string& name) const {
    for (const auto& spec : specs_)
        if (spec.name == name) return &spec;
    return nullptr;
}

const ParamValue& Params::value(const std::string& name) const {
    auto it = values_.find(name);
    if (it == values_.end()) throw ParameterError(name, "parameter not set");
    return it->second;
}

bool Params::has(const std::string& name) const {
    auto it = values_.find(name);
    if (it == values_.end()) return false;
    if (const auto* text = std::get_if<std::string>(&it->second)) return !text->empty() || nodes_.count(name);
    return !std::holds_alternative<std::monostate>(it->second);
}

double Params::number(const std::string& name) const {
    const auto& v = value(name);
    if (const auto* d = std::get_if<double>(&v)) return *d;
    if (const auto* i = std::get_if<long long>(&v)) return static_cast<double>(*i);
    throw ParameterError(name, "is not a number");
}

long long Params::integer(const std::string& name) const {
    const auto& v = value(name);
    if (const auto* i = std::get_if<long long>(&v)) return *i;
    throw ParameterError(name, "is not an integer");
}

bool Params::boolean(const std::string& name) const {
    const auto& v = value(name);
    if (const auto* b = std::get_if<bool>(&v)) return *b;
    throw ParameterError(name, "is not a boolean");
}

const std::string& Params::string(const std::string& name) const {
    const auto& v = value(name);
    if (const auto* s = std::get_if<std::string>(&v)) return *s;
    throw ParameterError(name, "is not a string");
}

const std::vector<double>& Params::number_list(const std::string& name) const {
    const auto& v = value(name);
    if (const auto* l = std::get_if<std::vector<double>>(&v)) return *l;
    throw ParameterError(name, "is not a list of numbers");
}

const std::string& Params::node_id(const std::string& name) const {
    auto it = nodes_.find(name);
    if (it == nodes_.end()) throw ParameterError(name, "no node is referenced");
    return it->second.first;
}

const Plugin* Params::node_pointer(const std::string& name) const {
    auto it = nodes_.find(name);
    if (it == nodes_.end()) throw ParameterError(name, "no node is referenced");
    return it->second.second;
}

void Params::throw_wrong_node(const std::string& name) const {
    throw ParameterError(name, "node '" + node_id(name) + "' does not provide the required interface");
}

}  // namespace tribosim
