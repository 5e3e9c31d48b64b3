#include "bench.hpp"

#include <sys/resource.h>

#include <charconv>
#include <chrono>
#include <cmath>
#include <fstream>
#include <iostream>
#include <sstream>
#include <stdexcept>

#include "../job.hpp"
#include "tribosim/errors.hpp"

namespace tribosim::bench {

Options::Options(const std::vector<std::string>& args) {
    for (std::size_t i = 0; i < args.size(); ++i) {
        const std::string& arg = args[i];
        if (arg == "-h" || arg == "--help") {  // answered by the dispatcher, never run
            values_["help"] = "";
            continue;
        }
        if (arg.rfind("--", 0) != 0)
            throw InputError("bench", "unexpected argument '" + arg + "' (options are --name value)");
        std::string name = arg.substr(2);
        auto eq = name.find('=');
        if (eq != std::string::npos) {
            values_[name.substr(0, eq)] = name.substr(eq + 1);
        } else if (i + 1 < args.size() && args[i + 1].rfind("--", 0) != 0) {
            values_[name] = args[++i];
        } else {
            values_[name] = "";
        }
    }
}

// The whole text must be the number: std::stoll("12abc") would read 12, "abc" throws a bare
// "stoll"; both are bad input naming the option.
long long Options::integer(const std::string& name, long long fallback) const {
    auto it = values_.find(name);
    if (it == values_.end()) return fallback;
    const std::string& text = it->second;
    long long value = 0;
    const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
    if (text.empty() || error == std::errc::result_out_of_range || error != std::errc() ||
        end != text.data() + text.size())
        throw InputError("--" + name, "'" + text + "' is not an integer");
    return value;
}

long long Options::integer(const std::string& name, long long fallback, long long low, long long high) const {
    const long long value = integer(name, fallback);
    if (value < low || value > high)
        throw InputError("--" + name,
                         std::to_string(value) + " is outside " + std::to_string(low) + " ... " + std::to_string(high));
    return value;
}

double Options::number(const std::string& name, double fallback) const {
    auto it = values_.find(name);
    if (it == values_.end()) return fallback;
    const std::string& text = it->second;
    double value = 0.0;
    const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
    if (text.empty() || error != std::errc() || end != text.data() + text.size() || !std::isfinite(value))
        throw InputError("--" + name, "'" + text + "' is not a finite number");
    return value;
}

std::string Options::text(const std::string& name, const std::string& fallback) const {
    auto it = values_.find(name);
    return it == values_.end() ? fallback : it->second;
}

bool Options::flag(const std::string& name) const {
    return values_.count(name) != 0;
}

std::map<std::string, Entry>& registry() {
    static std::map<std::string, Entry> entries;
    return entries;
}

Registration::Registration(const char* name, const char* summary, BenchFunction function) {
    registry()[name] = Entry{summary, function};
}

long long peak_memory_bytes() {
    std::ifstream status("/proc/self/status");
    std::string line;
    while (std::getline(status, line))
        if (line.rfind("VmHWM:", 0) == 0) return std::stoll(line.substr(6)) * 1024;
    return -1;
}

double now_seconds() {
    using clock = std::chrono::steady_clock;
    return std::chrono::duration<double>(clock::now().time_since_epoch()).count();
}

namespace {
double cpu_seconds_with_children() {
    double total = 0.0;
    for (int who : {RUSAGE_SELF, RUSAGE_CHILDREN}) {
        rusage usage{};
        getrusage(who, &usage);
        total += static_cast<double>(usage.ru_utime.tv_sec + usage.ru_stime.tv_sec) +
                 1e-6 * static_cast<double>(usage.ru_utime.tv_usec + usage.ru_stime.tv_usec);
    }
    return total;
}
}  // namespace

JobTiming run_job_timed(const kernel::JobOptions& job) {
    kernel::PluginRegistry registry;
    JobTiming timing;
    const double wall_start = now_seconds(), cpu_start = cpu_seconds_with_children();
    std::ostringstream run_messages;
    std::streambuf* const stdout_buffer = std::cout.rdbuf(run_messages.rdbuf());
    try {
        timing.exit_code = kernel::run_job(job, registry);
    } catch (...) {
        std::cout.rdbuf(stdout_buffer);
        throw;
    }
    std::cout.rdbuf(stdout_buffer);
    timing.wall_seconds = now_seconds() - wall_start;
    timing.cpu_seconds = cpu_seconds_with_children() - cpu_start;
    return timing;
}

}  // namespace tribosim::bench
