#include "checker.hpp"

#include <cmath>
#include <sstream>

namespace tribosim::kernel {

static std::string format_number(double value) {
    std::ostringstream out;
    out << value;
    return out.str();
}

std::string range_problem(double value, double minimum, double maximum, bool exclusive_minimum,
                          const std::string& unit) {
    std::string suffix = unit.empty() || unit == "1" ? "" : " " + unit;
    if (!std::isfinite(value)) return "must be a finite number";
    if (exclusive_minimum ? !(value > minimum) : !(value >= minimum))
        return "value " + format_number(value) + suffix + " is out of range: must be " +
               (exclusive_minimum ? "> " : ">= ") + format_number(minimum) + suffix;
    if (!(value <= maximum))
        return "value " + format_number(value) + suffix + " is out of range: must be <= " + format_number(maximum) +
               suffix;
    return "";
}

ObjectChecker::ObjectChecker(const json& value, std::string path, Diagnostics& diagnostics,
                             std::vector<std::string> allowed)
    : path_(std::move(path)),
      diagnostics_(diagnostics) {
    if (!value.is_object()) {
        diagnostics_.error(path_, "must be an object, not " + type_name(value));
        return;
    }
    object_ = &value;
    for (const auto& [key, item] : value.items()) {
        if (std::find(allowed.begin(), allowed.end(), key) == allowed.end())
            diagnostics_.error(join_path(path_, key), "unknown key" + suggestion(key, allowed));
    }
}

const json* ObjectChecker::get(const std::string& key) const {
    if (!object_) return nullptr;
    auto it = object_->find(key);
    return it == object_->end() ? nullptr : &*it;
}

std::optional<double> check_number(const json& value, const std::string& path, const std::string& unit,
                                   const Range& range, Diagnostics& diagnostics) {
    if (!value.is_number()) {
        diagnostics.error(path,
                          "must be a number" + (unit.empty() ? "" : " (" + unit + ")") + ", not " + type_name(value));
        return std::nullopt;
    }
    double number = value.get<double>();
    if (auto problem = range_problem(number, range.minimum, range.maximum, range.exclusive_minimum, unit);
        !problem.empty()) {
        diagnostics.error(path, problem);
        return std::nullopt;
    }
    return number;
}

std::optional<long long> check_integer(const json& value, const std::string& path, const Range& range,
                                       Diagnostics& diagnostics) {
    bool integral = value.is_number_integer() ||
                    (value.is_number_float() && std::floor(value.get<double>()) == value.get<double>());
    if (!integral) {
        diagnostics.error(path, "must be an integer, not " + type_name(value));
        return std::nullopt;
    }
    // the range is checked on the value as given, before any cast: 1e300 or 2^64 - 1 do not fit
    // a long long, and casting them is undefined
    const double as_double = value.get<double>();
    if (auto problem = range_problem(as_double, range.minimum, range.maximum, range.exclusive_minimum, "");
        !problem.empty()) {
        diagnostics.error(path, problem);
        return std::nullopt;
    }
    constexpr double kLongLongLimit = 9.2e18;  // below 2^63
    if (!(std::abs(as_double) < kLongLongLimit) ||
        (value.is_number_unsigned() && value.get<unsigned long long>() > 9200000000000000000ull)) {
        diagnostics.error(path, "value " + format_number(as_double) + " is out of range for an integer");
        return std::nullopt;
    }
    return value.is_number_integer() ? value.get<long long>() : static_cast<long long>(as_double);
}

std::optional<std::string> check_string(const json& value, const std::string& path,
                                        const std::vector<std::string>& choices, Diagnostics& diagnostics) {
    if (!value.is_string()) {
        diagnostics.error(path, "must be a string, not " + type_name(value));
        return std::nullopt;
    }
    std::string text = value.get<std::string>();
    if (!choices.empty() && std::find(choices.begin(), choices.end(), text) == choices.end()) {
        std::string list;
        for (const auto& c : choices) list += (list.empty() ? "" : ", ") + c;
        diagnostics.error(path, "'" + text + "' is not one of: " + list + suggestion(text, choices));
        return std::nullopt;
    }
    return text;
}

std::optional<bool> check_boolean(const json& value, const std::string& path, Diagnostics& diagnostics) {
    if (!value.is_boolean()) {
        diagnostics.error(path, "must be true or false, not " + type_name(value));
        return std::nullopt;
    }
    return value.get<bool>();
}

const json* ObjectChecker::present(const std::string& key, bool required) {
    const json* value = get(key);
    if (!value && required && object_) missing(key);
    return value;
}

std::optional<double> ObjectChecker::number(const std::string& key, bool required, const std::string& unit,
                                            double minimum, double maximum, bool exclusive_minimum) {
    const json* value = present(key, required);
    if (!value) return std::nullopt;
    return check_number(*value, path(key), unit, {minimum, maximum, exclusive_minimum}, diagnostics_);
}

std::optional<long long> ObjectChecker::integer(const std::string& key, bool required, long long minimum,
                                                long long maximum) {
    const json* value = present(key, required);
    if (!value) return std::nullopt;
    return check_integer(*value, path(key), {static_cast<double>(minimum), static_cast<double>(maximum), false},
                         diagnostics_);
}

std::optional<std::string> ObjectChecker::string(const std::string& key, bool required,
                                                 const std::vector<std::string>& choices) {
    const json* value = present(key, required);
    if (!value) return std::nullopt;
    return check_string(*value, path(key), choices, diagnostics_);
}

std::optional<bool> ObjectChecker::boolean(const std::string& key, bool required) {
    const json* value = present(key, required);
    if (!value) return std::nullopt;
    return check_boolean(*value, path(key), diagnostics_);
}

}  // namespace tribosim::kernel
