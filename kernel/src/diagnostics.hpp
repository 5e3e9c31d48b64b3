#pragma once
// Collected user errors, so that `tribosim validate` reports every problem at once.
#include <string>
#include <vector>

#include "tribosim/errors.hpp"

namespace tribosim::kernel {

struct Diagnostic {
    std::string where;  // JSON path or file:line
    std::string message;
};

// Thrown when one or more user errors were found. what() holds all of them, one per line,
// each prefixed with the file name.
class WorkflowError : public InputError {
public:
    WorkflowError(const std::string& file, std::vector<Diagnostic> diagnostics);
    const std::vector<Diagnostic>& diagnostics() const { return diagnostics_; }
    const std::string& file() const { return file_; }

private:
    std::string file_;
    std::vector<Diagnostic> diagnostics_;
};

class Diagnostics {
public:
    void error(const std::string& where, const std::string& message) { list_.push_back({where, message}); }
    bool empty() const { return list_.empty(); }
    const std::vector<Diagnostic>& list() const { return list_; }
    // throws WorkflowError if any error was recorded
    void throw_if_any(const std::string& file) const;

private:
    std::vector<Diagnostic> list_;
};

}  // namespace tribosim::kernel
