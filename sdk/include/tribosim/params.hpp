#pragma once
// Self-describing plugin parameters (one declaration gives validation, defaults,
// `tribosim plugins --json` and the README table).
#include <limits>
#include <map>
#include <optional>
#include <string>
#include <variant>
#include <vector>

namespace tribosim {

class Plugin;

enum class ParamType {
    number,   // double, with unit and range
    integer,  // int64
    boolean,
    string,       // optionally one of `choices`
    number_list,  // array of doubles (unit applies to each)
    body,         // name of a scene body
    node,         // id of another node of kind `node_kind` (a service); an edge of the graph
    file,         // path, resolved relative to the workflow file
};

std::string to_string(ParamType type);

using ParamValue = std::variant<std::monostate, double, long long, bool, std::string, std::vector<double>>;

struct ParamSpec {
    std::string name;
    ParamType type = ParamType::number;
    std::string unit;          // SI unit ("Pa", "m", "K", "1" for dimensionless); empty for non-numbers
    std::string description;   // one line
    ParamValue default_value;  // monostate: required
    double minimum = -std::numeric_limits<double>::infinity();
    double maximum = std::numeric_limits<double>::infinity();
    bool exclusive_minimum = false;    // value must be > minimum rather than >=
    std::vector<std::string> choices;  // for string
    std::string node_kind;             // for node references
    bool required() const { return std::holds_alternative<std::monostate>(default_value); }
};

// Builder used in a plugin's static schema():
//   return ParameterSchema()
//       .number("tolerance", "1", "relative residual at which CG stops", 1e-10, {0, 1, true})
//       .string("mode", "load or approach control", "load", {"load", "approach"});
struct Range {
    double minimum = -std::numeric_limits<double>::infinity();
    double maximum = std::numeric_limits<double>::infinity();
    bool exclusive_minimum = false;
};

class ParameterSchema {
public:
    ParameterSchema& number(const std::string& name, const std::string& unit, const std::string& description,
                            std::optional<double> default_value = std::nullopt, Range range = {});
    ParameterSchema& integer(const std::string& name, const std::string& description,
                             std::optional<long long> default_value = std::nullopt, Range range = {});
    ParameterSchema& boolean(const std::string& name, const std::string& description,
                             std::optional<bool> default_value = std::nullopt);
    ParameterSchema& string(const std::string& name, const std::string& description,
                            std::optional<std::string> default_value = std::nullopt,
                            std::vector<std::string> choices = {});
    ParameterSchema& number_list(const std::string& name, const std::string& unit, const std::string& description,
                                 std::optional<std::vector<double>> default_value = std::nullopt, Range range = {});
    ParameterSchema& body(const std::string& name, const std::string& description,
                          std::optional<std::string> default_value = std::nullopt);
    ParameterSchema& node(const std::string& name, const std::string& node_kind, const std::string& description,
                          bool required = true);
    ParameterSchema& file(const std::string& name, const std::string& description, bool required = true);

    const std::vector<ParamSpec>& specs() const { return specs_; }
    const ParamSpec* find(const std::string& name) const;

private:
    ParameterSchema& add(ParamSpec spec);
    std::vector<ParamSpec> specs_;
};

// Validated, typed parameter values handed to Plugin::configure. Every parameter of the
// schema is present (defaults filled in), except optional node/file references not given.
class Params {
public:
    double number(const std::string& name) const;
    long long integer(const std::string& name) const;
    bool boolean(const std::string& name) const;
    const std::string& string(const std::string& name) const;  // also body names and file paths
    const std::vector<double>& number_list(const std::string& name) const;
    bool has(const std::string& name) const;

    // A referenced service node, already configured. Throws ParameterError if absent or of
    // the wrong interface.
    template <class Interface>
    const Interface& node(const std::string& name) const {
        const auto* target = dynamic_cast<const Interface*>(node_pointer(name));
        if (target == nullptr) throw_wrong_node(name);
        return *target;
    }
    bool has_node(const std::string& name) const { return nodes_.count(name) != 0; }
    const std::string& node_id(const std::string& name) const;

    // used by the kernel
    void set(const std::string& name, ParamValue value) { values_[name] = std::move(value); }
    void set_node(const std::string& name, const std::string& id, const Plugin* plugin) { nodes_[name] = {id, plugin}; }
    const std::map<std::string, ParamValue>& values() const { return values_; }

private:
    const Plugin* node_pointer(const std::string& name) const;
    [[noreturn]] void throw_wrong_node(const std::string& name) const;
    const ParamValue& value(const std::string& name) const;
    std::map<std::string, ParamValue> values_;
    std::map<std::string, std::pair<std::string, const Plugin*>> nodes_;
};

}  // namespace tribosim
