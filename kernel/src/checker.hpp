#pragma once
// Checks one JSON object of a workflow: allowed keys, types, ranges. Every problem goes to the
// Diagnostics with the JSON path of the key.
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "diagnostics.hpp"
#include "json_util.hpp"
#include "tribosim/params.hpp"

namespace tribosim::kernel {

inline std::string join_path(const std::string& base, const std::string& key) {
    return base.empty() ? key : base + "." + key;
}

class ObjectChecker {
public:
    // Reports an error if `value` is not an object, and one for each key not in `allowed`.
    ObjectChecker(const json& value, std::string path, Diagnostics& diagnostics, std::vector<std::string> allowed);

    bool ok() const { return object_ != nullptr; }
    bool has(const std::string& key) const { return object_ && object_->contains(key); }
    const json* get(const std::string& key) const;
    std::string path(const std::string& key) const { return join_path(path_, key); }

    std::optional<double> number(const std::string& key, bool required, const std::string& unit,
                                 double minimum = -std::numeric_limits<double>::infinity(),
                                 double maximum = std::numeric_limits<double>::infinity(),
                                 bool exclusive_minimum = false);
    std::optional<long long> integer(const std::string& key, bool required, long long minimum, long long maximum);
    std::optional<std::string> string(const std::string& key, bool required,
                                      const std::vector<std::string>& choices = {});
    std::optional<bool> boolean(const std::string& key, bool required);

    void missing(const std::string& key) { diagnostics_.error(path(key), "required key is missing"); }

private:
    // The value of `key`, or null (reported as missing when required).
    const json* present(const std::string& key, bool required);
    const json* object_ = nullptr;
    std::string path_;
    Diagnostics& diagnostics_;
};

// Checks a number against a range; returns the message or "" when fine.
std::string range_problem(double value, double minimum, double maximum, bool exclusive_minimum,
                          const std::string& unit);

// The one value checker, for workflow keys (ObjectChecker) and plugin parameters (the
// schema's ParamSpec): each records a problem at `path` and returns nothing, or the value.
std::optional<double> check_number(const json& value, const std::string& path, const std::string& unit,
                                   const Range& range, Diagnostics& diagnostics);
std::optional<long long> check_integer(const json& value, const std::string& path, const Range& range,
                                       Diagnostics& diagnostics);
std::optional<std::string> check_string(const json& value, const std::string& path,
                                        const std::vector<std::string>& choices, Diagnostics& diagnostics);
std::optional<bool> check_boolean(const json& value, const std::string& path, Diagnostics& diagnostics);

}  // namespace tribosim::kernel
