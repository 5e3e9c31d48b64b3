#pragma once
// `tribosim bench <name> [options]`: benchmark programs. Each file in kernel/src/bench/
// registers one benchmark with TRIBOSIM_BENCH; it prints one JSON object on stdout.
#include <algorithm>
#include <map>
#include <string>
#include <vector>

namespace tribosim::kernel {
struct JobOptions;
}

namespace tribosim::bench {

// Command-line options of a benchmark: "--size 512 --threads 2 --json".
class Options {
public:
    explicit Options(const std::vector<std::string>& args);
    long long integer(const std::string& name, long long fallback) const;
    // The same, refused (InputError naming the option) outside [low, high]: sizes that would
    // overflow an int or allocate without bound are bad input, not a crash.
    long long integer(const std::string& name, long long fallback, long long low, long long high) const;
    double number(const std::string& name, double fallback) const;
    std::string text(const std::string& name, const std::string& fallback) const;
    bool flag(const std::string& name) const;

private:
    std::map<std::string, std::string> values_;
};

using BenchFunction = int (*)(const Options& options);

struct Registration {
    Registration(const char* name, const char* summary, BenchFunction function);
};

struct Entry {
    std::string summary;
    BenchFunction function;
};
std::map<std::string, Entry>& registry();

// Peak resident memory of this process (VmHWM), bytes.
long long peak_memory_bytes();
// Monotonic wall clock, seconds.
double now_seconds();

// A job run as `tribosim run` runs it, its own messages ("results: ...") kept off stdout, where
// a benchmark prints its one JSON object; CPU time of this process and its waited children (the
// point processes of a sweep).
struct JobTiming {
    int exit_code = 1;
    double wall_seconds = 0.0;
    double cpu_seconds = 0.0;
};
JobTiming run_job_timed(const kernel::JobOptions& job);

// Median of `repeats` timings of `work` (seconds).
template <class Work>
double median_seconds(int repeats, Work&& work) {
    std::vector<double> times;
    for (int r = 0; r < repeats; ++r) {
        const double start = now_seconds();
        work();
        times.push_back(now_seconds() - start);
    }
    std::sort(times.begin(), times.end());
    return times[times.size() / 2];
}

}  // namespace tribosim::bench

#define TRIBOSIM_BENCH_CONCAT2(a, b) a##b
#define TRIBOSIM_BENCH_CONCAT(a, b) TRIBOSIM_BENCH_CONCAT2(a, b)
#define TRIBOSIM_BENCH(name, summary, function) \
    static ::tribosim::bench::Registration TRIBOSIM_BENCH_CONCAT(bench_registration_, __LINE__)(name, summary, function)
