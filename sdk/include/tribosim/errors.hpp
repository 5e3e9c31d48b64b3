#pragma once
// One error family for user errors. Internal invariants use assert/std::logic_error.
#include <cstdio>
#include <stdexcept>
#include <string>

namespace tribosim {

// A number for a message: `digits` significant digits, exponent when needed (a tolerance of
// 1e-8 reads "1e-08", not "0.000000" as std::to_string gives).
inline std::string format_number(double value, int digits = 4) {
    char buffer[40];
    std::snprintf(buffer, sizeof buffer, "%.*g", digits, value);
    return buffer;
}

// Bad input: workflow key, parameter value, surface file. `where` is a JSON path
// ("nodes.wear.params.coefficient") or a file location ("surface.txt:12").
class InputError : public std::runtime_error {
public:
    InputError(std::string where, const std::string& message)
        : std::runtime_error(where.empty() ? message : where + ": " + message),
          where_(std::move(where)),
          message_(message) {}
    const std::string& where() const { return where_; }
    const std::string& message() const { return message_; }

private:
    std::string where_;
    std::string message_;
};

// A parameter of a plugin is wrong; the kernel prefixes the node's JSON path.
class ParameterError : public InputError {
public:
    ParameterError(const std::string& parameter, const std::string& message) : InputError(parameter, message) {}
};

// A problem of the scene found by a plugin (a material property it needs, a body it cannot
// use). `key` is the path inside the scene ("bodies.upper.material"); the kernel reports it at
// "scene.<key>", not under the node. Any InputError whose where() starts with "scene." is
// reported the same way.
class SceneError : public InputError {
public:
    SceneError(const std::string& key, const std::string& message) : InputError("scene." + key, message) {}
};

// A solver stopped before reaching its tolerance. Reported with exit code 3.
class ConvergenceError : public std::runtime_error {
public:
    ConvergenceError(const std::string& message, int iterations, double residual)
        : std::runtime_error(message),
          iterations_(iterations),
          residual_(residual) {}
    int iterations() const { return iterations_; }
    double residual() const { return residual_; }

private:
    int iterations_;
    double residual_;
};

}  // namespace tribosim
