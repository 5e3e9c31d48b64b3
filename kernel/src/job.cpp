#include "job.hpp"

#include <malloc.h>
#include <signal.h>
#include <sys/mman.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>
#include <algorithm>
#include <atomic>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <fstream>
#include <iostream>
#include <mutex>
#include <optional>
#include <sstream>
#include <thread>

#include <spdlog/sinks/basic_file_sink.h>
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include "activity.hpp"
#include "cluster.hpp"
#include "compare.hpp"
#include "figures.hpp"
#include "model.hpp"
#include "output.hpp"
#include "runner.hpp"
#include "tribosim/numerics/convolution.hpp"
#include "tribosim/numerics/shared_tables.hpp"

namespace tribosim::kernel {

namespace fs = std::filesystem;

namespace {

std::string timestamp() {
    std::time_t now = std::time(nullptr);
    char buffer[32];
    std::strftime(buffer, sizeof buffer, "%Y%m%d-%H%M%S", std::localtime(&now));
    return buffer;
}

int exit_code_of(RunStatus status) {
    switch (status) {
        case RunStatus::ok: return kExitOk;
        case RunStatus::not_converged: return kExitNotConverged;
        case RunStatus::bad_input: return kExitBadInput;
        case RunStatus::failed: return kExitFailure;
    }
    return kExitFailure;
}

std::shared_ptr<spdlog::logger> make_logger(const std::string& name, const fs::path& log_file, const std::string& level,
                                            bool console) {
    std::vector<spdlog::sink_ptr> sinks;
    if (console) {
        auto sink = std::make_shared<spdlog::sinks::stderr_color_sink_mt>();
        sink->set_level(spdlog::level::from_str(level));
        sink->set_pattern("%^[%l]%$ %v");
        sinks.push_back(sink);
    }
    if (!log_file.empty()) {
        auto sink = std::make_shared<spdlog::sinks::basic_file_sink_mt>(log_file.string(), true);
        sink->set_level(spdlog::level::debug);
        sink->set_pattern("[%Y-%m-%d %H:%M:%S.%e] [%n] [%l] %v");
        sinks.push_back(sink);
    }
    auto logger = std::make_shared<spdlog::logger>(name, sinks.begin(), sinks.end());
    logger->set_level(spdlog::level::debug);
    logger->flush_on(spdlog::level::warn);
    return logger;
}

// The most severe outcome wins: failure, then bad input, then non-convergence.
int combine_exit_codes(int code, RunStatus status) {
    auto rank = [](int c) { return c == kExitFailure ? 3 : c == kExitBadInput ? 2 : c == kExitNotConverged ? 1 : 0; };
    int other = exit_code_of(status);
    return rank(other) > rank(code) ? other : code;
}

// Progress of a single run on stderr: a bar on a terminal, a line every tenth otherwise.
class ProgressPrinter final : public RunObserver {
public:
    explicit ProgressPrinter(int total) : enabled_(total > 1), tty_(isatty(2) != 0) {}
    void increment_finished(int increment, int total, const Store&) override {
        if (!enabled_) return;
        const int done = increment + 1;
        double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
        double eta = elapsed / done * (total - done);
        if (tty_) {
            const int width = 30;
            int filled = static_cast<int>(width * static_cast<double>(done) / total);
            std::fprintf(stderr, "\r[%-*s] %d/%d  %.1f s elapsed, eta %.1f s%s", width,
                         std::string(filled, '#').c_str(), done, total, elapsed, eta, done == total ? "\n" : "");
            std::fflush(stderr);
        } else {
            int step = std::max(1, total / 10);
            if (done % step == 0 || done == total)
                std::fprintf(stderr, "increment %d/%d, %.1f s elapsed, eta %.1f s\n", done, total, elapsed, eta);
        }
    }

private:
    bool enabled_;
    bool tty_;
    std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
};

// The fields requested "every" increment, written after each increment.
class FieldWriter final : public RunObserver {
public:
    FieldWriter(const Model& model, fs::path folder) : model_(model), folder_(std::move(folder)) {}
    void increment_finished(int increment, int, const Store& store) override {
        char suffix[16];
        std::snprintf(suffix, sizeof suffix, "_%05d", increment);
        write_fields(folder_ / "fields", model_, store, suffix, true);
    }

private:
    const Model& model_;
    fs::path folder_;
};

// Records in the log which plugin library and version each running node uses ("registry").
void log_plugins(const Model& model, const spdlog::logger& parent) {
    auto logger = child_logger("registry", parent);
    for (const auto& node : model.nodes)
        if (node.needed && node.instance)
            logger->debug("{}: {} {} from {}", node.spec.id, node.spec.plugin, node.instance->plugin->info->version,
                          node.instance->plugin->file.string());
}

// The scalars a sweep needs beyond the requested outputs.
std::vector<std::string> sweep_scalars(const Workflow& workflow) {
    std::vector<std::string> names;
    if (workflow.sweep.is_object() && workflow.sweep.contains("bisect"))
        names.push_back(workflow.sweep["bisect"]["until"].get<std::string>());
    if (workflow.sweep.is_object() && workflow.sweep.contains("map")) {
        const json& map = workflow.sweep["map"];
        names.push_back(map["scalar"].get<std::string>());
        if (map.contains("failed")) names.push_back(map["failed"].get<std::string>());
    }
    return names;
}

// The observer of the job being run (JobOptions::observer), told of each finished point.
JobObserver* job_observer = nullptr;
void notify_point(const std::string& name, RunStatus status, double seconds) {
    if (job_observer) job_observer->point_finished(name, status, seconds);
}

// The variants of a workflow, "base" (the workflow as written) first, each with its overrides.
std::vector<std::pair<std::string, std::vector<Override>>> variant_sets(const Workflow& workflow) {
    std::vector<std::pair<std::string, std::vector<Override>>> sets{{"base", {}}};
    for (const auto& [name, object] : workflow.variants.items()) {
        std::vector<Override> overrides;
        for (const auto& [path, value] : object.items()) overrides.push_back({path, value});
        sets.emplace_back(name, std::move(overrides));
    }
    return sets;
}

// The workflow of one variant: its overrides applied, `variants` removed (its sweep kept).
Workflow variant_workflow(const Workflow& workflow, const std::vector<Override>& overrides) {
    json raw = workflow.raw;
    raw.erase("variants");
    return build_workflow(workflow.file, std::move(raw), overrides);
}

// One complete run of a model into `folder` (which exists). Returns the result.
RunResult execute(Model& model, const fs::path& folder, std::shared_ptr<spdlog::logger> logger, bool progress,
                  const std::string& stop_when_nonzero = "", RunObserver* observer = nullptr) {
    Store store;
    RunOptions options;
    options.stop_when_nonzero = stop_when_nonzero;
    options.logger = logger;
    bool any_every = std::any_of(model.workflow.outputs.fields.begin(), model.workflow.outputs.fields.end(),
                                 [](const FieldRequest& r) { return r.every_increment; });
    FieldWriter field_writer(model, folder);
    ProgressPrinter progress_printer(model.workflow.loop.increments);
    if (any_every) options.observers.push_back(&field_writer);
    if (progress) options.observers.push_back(&progress_printer);
    if (observer) options.observers.push_back(observer);
    log_plugins(model, *logger);
    for (const auto& node : model.nodes)
        if (!node.needed) logger->info("skipping node '{}': {}", node.spec.id, node.prune_reason);
    RunResult result = run_model(model, store, options);
    // the validity of the models at the final state (a failed run's state is not a result)
    if (result.status != RunStatus::failed)
        for (auto& warning : validity_warnings(model, store)) {
            logger->warn("validity: {}", warning);
            result.warnings.push_back("validity: " + warning);
        }
    // the history first: a run that fails below (a summary that cannot be written) keeps it
    write_json(folder / "workflow.json", model.workflow.resolved);
    if (model.workflow.loop.type == LoopProgram::Type::increments) {
        const SeriesTable series = series_table(result, model.workflow.loop.load);
        write_series_csv(folder / "series.csv", series);
        const SeriesTable cycles = cycle_table(series, model.workflow.loop.load);
        if (!cycles.rows.empty()) write_series_csv(folder / "cycles.csv", cycles);
    }
    write_json(folder / "summary.json", summary_json(model, result));
    write_fields(folder / "fields", model, store, "", false);
    // figures of every field written, the increments' on the scale of the whole run
    draw_field_figures({folder});
    return result;
}

// Recursive: a worker holds it for its whole job (parallel_for), released only while it waits
// for its point's process, so that no parent thread allocates while another forks (an allocator
// without fork handlers, as AddressSanitizer's, would otherwise hand a child a held lock).
std::recursive_mutex& process_mutex() {
    static std::recursive_mutex mutex;
    return mutex;
}
thread_local std::unique_lock<std::recursive_mutex>* worker_lock = nullptr;
// numerics::wisdom_fingerprint() of this process's FFTW wisdom, what its points inherit (guarded
// by process_mutex: read before each fork, updated after each point's wisdom is read back)
std::uint64_t parent_wisdom = 0;
bool parent_wisdom_known = false;

// Runs jobs 0..count-1 on `threads` threads.
void parallel_for(int count, int threads, const std::function<void(int)>& job) {
    std::atomic<int> next{0};
    const int n = std::max(1, std::min(threads, count));
    std::atomic<int> started{0};
    auto worker = [&] {
        // every thread fully started (its start-up allocates) before the first fork
        ++started;
        while (started.load() < n) std::this_thread::yield();
        std::unique_lock lock(process_mutex());
        worker_lock = &lock;
        for (int i = next++; i < count; i = next++) job(i);
        worker_lock = nullptr;
    };
    std::vector<std::thread> pool;
    for (int t = 1; t < n; ++t) pool.emplace_back(worker);
    worker();
    for (auto& thread : pool) thread.join();
}

struct PointResult {
    RunStatus status = RunStatus::ok;
    std::string message;
    std::map<std::string, double> scalars;
    double seconds = 0.0;
    SeriesTable series;  // as in the point's series.csv; empty for a single solve
};

// --- Process isolation of sweep, map and variant points -------------------------------------
// Every point runs in a child process (fork), so that a plugin that crashes (SIGSEGV, abort) or
// ends its process (exit()) takes down that point only, reported with the plugin and the signal.
// Worker threads fork; everything the parent's threads do while a child may be forked (fork
// itself and logging to the run's sinks) holds process_mutex(), so that a child never inherits a
// lock held by another thread. The parent's threads load no plugin and plan no FFT meanwhile.

// Children alive, for the SIGINT / SIGTERM handler (which kills them before it keeps the folder).
constexpr int kMaxChildren = 256;
std::atomic<pid_t> live_children[kMaxChildren];

enum class Role : int { idle, running, point_child };
std::atomic<int> process_role{static_cast<int>(Role::idle)};

// Exit statuses of a point's process: done (result written), ended by exit() of a plugin.
constexpr int kChildDone = 0;
constexpr int kChildExitCalled = 86;

// std::exit / std::quick_exit called by a plugin: in a point's process the parent reports it;
// in a single run the run is marked failed (exit code 1) with its partial folder kept.
extern "C" void exit_guard() {
    const auto role = static_cast<Role>(process_role.load());
    if (role == Role::point_child) _exit(kChildExitCalled);
    if (role != Role::running) return;
    const char* kept = RunFolder::abandon_live(false, "the process was ended by exit() during the run");
    std::fprintf(stderr,
                 "error: the process was ended by exit() while running %s; the run did not finish%s%s (incomplete)\n",
                 current_activity(), kept ? "; what it wrote is kept in " : "", kept ? kept : "");
    std::fflush(stderr);
    _exit(kExitFailure);
}

void install_exit_guard() {
    static std::once_flag once;
    std::call_once(once, [] {
        std::atexit(exit_guard);
        std::at_quick_exit(exit_guard);
    });
}

void write_text_fd(int fd, const char* text) {
    for (std::size_t left = std::strlen(text); left > 0;) {
        ssize_t n = ::write(fd, text, left);
        if (n <= 0) return;
        text += n;
        left -= static_cast<std::size_t>(n);
    }
}

// SIGINT / SIGTERM: points' processes killed, the partial folder renamed to
// <out>.interrupted-<pid> (INCOMPLETE says why), exit code 128 + signal (130, 143).
std::atomic<bool> stopping{false};  // set by the handler: no new point is started

extern "C" void on_interrupt(int signal_number) {
    stopping = true;
    // a snapshot: a slot freed meanwhile may be taken by a child that a worker forks next (that
    // worker sees `stopping` and kills it itself)
    pid_t killed[kMaxChildren];
    int count = 0;
    for (auto& child : live_children)
        if (pid_t pid = child.load(); pid > 0) {
            ::kill(pid, SIGKILL);
            killed[count++] = pid;
        }
    for (int i = 0; i < count; ++i) ::waitpid(killed[i], nullptr, 0);
    // A worker that passed its `stopping` check just before may be forking a point now; its
    // child, registered a moment later, would go on writing into the folder renamed below and
    // recreate its old path. Give such forks time to register, and end them too.
    for (int round = 0; round < 10; ++round) {
        timespec pause{0, 10'000'000};
        ::nanosleep(&pause, nullptr);
        for (auto& child : live_children)
            if (pid_t pid = child.load(); pid > 0) {
                ::kill(pid, SIGKILL);
                ::waitpid(pid, nullptr, 0);  // -1 at once when its worker has reaped it
            }
    }
    const char* why = signal_number == SIGINT ? "interrupted by SIGINT" : "terminated by SIGTERM";
    const char* kept = RunFolder::abandon_live(true, why);
    write_text_fd(2, "\nerror: run ");
    write_text_fd(2, why);
    if (kept) {
        write_text_fd(2, "; the partial results are kept in ");
        write_text_fd(2, kept);
        write_text_fd(2, " (incomplete)");
    }
    write_text_fd(2, "\n");
    _exit(128 + signal_number);
}

// SIGSEGV, SIGBUS, SIGFPE, SIGILL, SIGABRT in the run itself (a point's process has its own
// report): what it wrote is kept as <out>.failed-<pid>, the plugin running is named, and the
// signal is raised again with its default action (so the exit status still tells the signal).
extern "C" void on_crash(int signal_number) {
    const char* kept = RunFolder::abandon_live(false, "the process crashed (a fatal signal) during the run");
    write_text_fd(2, "\nerror: crashed with signal ");
    char number[4] = {static_cast<char>('0' + signal_number / 10 % 10), static_cast<char>('0' + signal_number % 10),
                      '\0', '\0'};
    write_text_fd(2, signal_number < 10 ? number + 1 : number);
    write_text_fd(2, " while running ");
    write_text_fd(2, current_activity());
    if (kept) {
        write_text_fd(2, "; what it wrote is kept in ");
        write_text_fd(2, kept);
        write_text_fd(2, " (incomplete)");
    }
    write_text_fd(2, "\n");
    ::signal(signal_number, SIG_DFL);
    ::raise(signal_number);
}

void install_interrupt_handlers() {
    struct sigaction crash {};
    crash.sa_handler = on_crash;
    sigemptyset(&crash.sa_mask);
    crash.sa_flags = SA_RESETHAND | SA_NODEFER;
    for (int signal_number : {SIGSEGV, SIGBUS, SIGFPE, SIGILL, SIGABRT}) sigaction(signal_number, &crash, nullptr);
    struct sigaction action {};
    action.sa_handler = on_interrupt;
    sigemptyset(&action.sa_mask);
    sigaddset(&action.sa_mask, SIGINT);
    sigaddset(&action.sa_mask, SIGTERM);
    sigaction(SIGINT, &action, nullptr);
    sigaction(SIGTERM, &action, nullptr);
}

json encode_number(double value) {
    if (std::isfinite(value)) return value;
    return std::isnan(value) ? "nan" : value > 0 ? "inf" : "-inf";
}

double decode_number(const json& value) {
    if (value.is_number()) return value.get<double>();
    const std::string text = value.get<std::string>();
    return text == "inf" ? HUGE_VAL : text == "-inf" ? -HUGE_VAL : std::nan("");
}

RunStatus status_from(const std::string& text) {
    for (RunStatus status : {RunStatus::ok, RunStatus::not_converged, RunStatus::bad_input, RunStatus::failed})
        if (to_string(status) == text) return status;
    return RunStatus::failed;
}

json point_json(const PointResult& point) {
    json out = {{"status", std::string(to_string(point.status))},
                {"message", point.message},
                {"seconds", point.seconds},
                {"scalars", json::object()},
                {"columns", point.series.columns},
                {"rows", json::array()}};
    for (const auto& [name, value] : point.scalars) out["scalars"][name] = encode_number(value);
    for (const auto& row : point.series.rows) {
        json cells = json::array();
        for (double value : row) cells.push_back(encode_number(value));
        out["rows"].push_back(std::move(cells));
    }
    return out;
}

PointResult point_from_json(const json& in) {
    PointResult point;
    point.status = status_from(in.at("status").get<std::string>());
    point.message = in.at("message").get<std::string>();
    point.seconds = in.at("seconds").get<double>();
    for (const auto& [name, value] : in.at("scalars").items()) point.scalars[name] = decode_number(value);
    point.series.columns = in.at("columns").get<std::vector<std::string>>();
    for (const auto& cells : in.at("rows")) {
        std::vector<double> row;
        for (const auto& cell : cells) row.push_back(decode_number(cell));
        point.series.rows.push_back(std::move(row));
    }
    return point;
}

// The file of a point's folder with its outcome (point_json, with its name and overrides):
// written last, so a point folder that has it is complete (`tribosim run --resume` keeps it).
constexpr const char* kPointFile = "point.json";

// The overrides of a point as JSON: [[path, value], ...] (how point.json names the point).
json overrides_json(const std::vector<Override>& overrides) {
    json list = json::array();
    for (const auto& item : overrides) list.push_back({item.path, item.value});
    return list;
}

// A point's process is short-lived and touches most of its memory once. Its heap gets a reserve
// advised for transparent huge pages (where the system grants them on request, "madvise"), so that
// one 2 MiB fault replaces 512 small ones, and keeps what is freed: fields then come from this
// reserve instead of fresh mmaps of their own. On the VM of docs/performance.md a small fault costs
// about 15 us, a 200 kB field 0.75 ms to touch: a quarter of an asperity evaluation.
void prepare_point_heap() {
    constexpr std::size_t kReserve = std::size_t{64} << 20, kHugePage = std::size_t{2} << 20;
    mallopt(M_MMAP_THRESHOLD, 128 << 20);  // the reserve itself from the heap
    mallopt(M_TRIM_THRESHOLD, 1 << 30);    // freed memory stays in the heap
    void* reserve = std::malloc(kReserve);
    if (reserve != nullptr) {
        const auto begin = (reinterpret_cast<std::uintptr_t>(reserve) + kHugePage - 1) & ~(kHugePage - 1);
        const auto end = (reinterpret_cast<std::uintptr_t>(reserve) + kReserve) & ~(kHugePage - 1);
        if (end > begin) ::madvise(reinterpret_cast<void*>(begin), end - begin, MADV_HUGEPAGE);
        std::free(reserve);
    }
    mallopt(M_MMAP_THRESHOLD, 32 << 20);  // larger blocks than the reserve are mapped on their own
}

// Runs `work` in a child process with `<folder>.partial` (created here) as its point folder; the
// child's result comes back through a file in it. A child that crashes or calls exit() gives a
// failed point whose message names what it was running (the shared activity buffer) and the
// signal. The outcome is written to point.json (with `identity`: the point's name and overrides)
// and the folder renamed to `folder`, so that a point folder under its own name is complete.
PointResult run_isolated(const fs::path& folder, const json& identity,
                         const std::function<PointResult(const fs::path& working)>& work) {
    const auto started = std::chrono::steady_clock::now();
    PointResult point;
    point.status = RunStatus::failed;
    std::error_code error;
    fs::path working = folder;
    working += ".partial";
    fs::remove_all(working, error);  // what a killed rank or job left of this point
    fs::create_directories(working, error);
    if (error) {
        point.message = "cannot create " + working.string() + ": " + error.message();
        return point;
    }
    const fs::path result_file = working / ".point-result.json";
    // FFTW plans measured in the child come back as wisdom, so that later points (and the saved
    // wisdom file) do not measure them again
    const fs::path wisdom_file = working / ".point-wisdom";
    // and so do the tables its plugins computed (numerics/shared_tables.hpp)
    const fs::path tables_file = working / ".point-tables";
    void* mapping = ::mmap(nullptr, kActivitySize, PROT_READ | PROT_WRITE, MAP_SHARED | MAP_ANONYMOUS, -1, 0);
    char* shared = mapping == MAP_FAILED ? nullptr : static_cast<char*>(mapping);
    if (shared) std::strcpy(shared, "the kernel, before the model was built");
    pid_t pid;
    int slot = -1;
    const pid_t parent = ::getpid();
    {
        std::lock_guard lock(process_mutex());
        if (stopping) {
            if (shared) ::munmap(shared, kActivitySize);
            fs::remove_all(working, error);
            point.message = "not run: the run is being interrupted";
            return point;
        }
        if (!parent_wisdom_known) {  // what the points inherit, to tell whether they learnt more
            parent_wisdom = numerics::wisdom_fingerprint();
            parent_wisdom_known = true;
        }
        std::fflush(nullptr);  // nothing buffered in the parent is written twice
        pid = ::fork();
        if (pid == 0) {
            // the point's process: one thread, the parent's handlers off, gone with the parent
            for (int signal_number : {SIGINT, SIGTERM, SIGSEGV, SIGBUS, SIGFPE, SIGILL, SIGABRT})
                ::signal(signal_number, SIG_DFL);
            ::prctl(PR_SET_PDEATHSIG, SIGKILL);
            if (::getppid() != parent) _exit(kExitFailure);  // the parent ended before prctl
            process_role = static_cast<int>(Role::point_child);
            for (auto& child : live_children) child = 0;
            use_activity_buffer(shared);
            prepare_point_heap();
            numerics::mark_shared_tables_inherited();
            const std::uint64_t inherited_wisdom = parent_wisdom;
            PointResult result;
            try {
                result = work(working);
            } catch (...) {
                result.status = RunStatus::failed;
                result.message = exception_text(std::current_exception());
            }
            bool written = false;
            try {
                // written back only when the point learnt something (the job's process parses it)
                if (numerics::wisdom_fingerprint() != inherited_wisdom) numerics::export_wisdom(wisdom_file.string());
                numerics::export_new_shared_tables(tables_file.string());
                std::ofstream out(result_file);
                out << point_json(result).dump();
                written = static_cast<bool>(out);
            } catch (...) {
            }
            std::fflush(nullptr);
            _exit(written ? kChildDone : kExitFailure + 100);
        }
        if (pid > 0)
            for (int i = 0; i < kMaxChildren && slot < 0; ++i) {
                pid_t expected = 0;
                if (live_children[i].compare_exchange_strong(expected, pid)) slot = i;
            }
        if (pid > 0 && stopping) ::kill(pid, SIGKILL);  // forked while the handler ran
    }
    if (pid < 0) {
        if (shared) ::munmap(shared, kActivitySize);
        point.message = std::string("cannot start a process for the point: ") + std::strerror(errno);
        fs::remove_all(working, error);
        return point;
    }
    int status = 0;
    if (worker_lock) worker_lock->unlock();  // the only time a worker runs beside a fork
    while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
    }
    if (worker_lock) worker_lock->lock();
    if (slot >= 0) live_children[slot] = 0;
    const std::string activity = shared ? std::string(shared) : std::string("unknown");
    if (shared) ::munmap(shared, kActivitySize);
    if (WIFEXITED(status) && WEXITSTATUS(status) == kChildDone && fs::exists(result_file)) {
        try {
            std::ifstream in(result_file);
            point = point_from_json(json::parse(in));
        } catch (const std::exception& parse_error) {
            point.message = "the point's result could not be read back: " + std::string(parse_error.what());
        }
    } else if (WIFSIGNALED(status)) {
        const int signal_number = WTERMSIG(status);
        point.message = "crashed with signal " + std::to_string(signal_number) + " (" + strsignal(signal_number) +
                        ") while running " + activity + "; the other points are not affected";
    } else if (WIFEXITED(status) && WEXITSTATUS(status) == kChildExitCalled) {
        point.message = "ended its process with exit() while running " + activity + "; the point did not finish";
    } else {
        point.message = "its process ended with status " + std::to_string(WEXITSTATUS(status)) +
                        " and no result while running " + activity + " (a plugin called _exit()?)";
    }
    fs::remove(result_file, error);
    if (fs::exists(wisdom_file, error)) {
        std::lock_guard lock(process_mutex());  // the planner lock is never held across a fork
        numerics::import_wisdom(wisdom_file.string());
        parent_wisdom = numerics::wisdom_fingerprint();
    }
    fs::remove(wisdom_file, error);
    if (fs::exists(tables_file, error)) {
        std::lock_guard lock(process_mutex());  // as the wisdom: no store lock is held across a fork
        numerics::import_shared_tables(tables_file.string());
    }
    fs::remove(tables_file, error);
    if (stopping) return point;  // the run folder is being renamed: nothing more is written
    // the outcome last (written beside and renamed), then the folder under its own name
    json record = point_json(point);
    record["name"] = identity.at("name");
    record["overrides"] = identity.at("overrides");
    record["rank"] = cluster::rank();  // the MPI rank that ran it (0 without MPI)
    // the point's whole cost to its rank (process, model building, writing), what a schedule of
    // the points over ranks needs (docs/cluster_schedule.py); `seconds` is the run's own
    record["wall_seconds"] = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
    try {
        write_text(working / (std::string(kPointFile) + ".tmp"), record.dump());
        fs::rename(working / (std::string(kPointFile) + ".tmp"), working / kPointFile);
        fs::remove_all(folder, error);  // a failed point of an earlier, resumed run
        fs::rename(working, folder);
    } catch (const std::exception& write_error) {
        if (point.status != RunStatus::failed) point.message = "the point's outcome could not be written";
        point.status = RunStatus::failed;
        point.message += std::string(point.message.empty() ? "" : "; ") + write_error.what();
    }
    return point;
}

// The outcome of a point recorded by an earlier run into `folder` (--resume): when its point.json
// names the same overrides and it did not fail (a crash, a killed process: it runs again).
std::optional<PointResult> completed_point(const fs::path& folder, const json& identity) {
    std::error_code error;
    const fs::path file = folder / kPointFile;
    if (!fs::is_regular_file(file, error)) return std::nullopt;
    try {
        std::ifstream in(file);
        const json record = json::parse(in);
        if (record.at("overrides") != identity.at("overrides")) return std::nullopt;
        PointResult point = point_from_json(record);
        if (point.status == RunStatus::failed) return std::nullopt;
        return point;
    } catch (const std::exception&) {
        return std::nullopt;  // unreadable: run it again
    }
}

// The rank 0 of a job on several MPI ranks hands its points to this pool (null: every point runs
// in this process); --resume keeps the complete points of the run folder.
cluster::PointPool* point_pool = nullptr;
bool reuse_points = false;

// Points that run at once: the pool's slots over every rank, else --threads.
int point_slots(int threads) {
    return point_pool ? point_pool->slots() : threads;
}

// One point as a task that any rank can run: the workflow (sweep and variants still in it), the
// point's overrides, its folder (absolute: every rank sees the same file system), its name and
// the scalar that ends its loop.
json point_task(const Workflow& base, const std::vector<Override>& overrides, const fs::path& folder,
                const std::string& name, const std::string& stop_when_nonzero) {
    return {{"workflow", base.raw},
            {"file", fs::absolute(base.file).lexically_normal().string()},
            {"scalars", sweep_scalars(base)},
            {"overrides", overrides_json(overrides)},
            {"folder", fs::absolute(folder).lexically_normal().string()},
            {"name", name},
            {"stop_when", stop_when_nonzero}};
}

// Runs a point task (point_task) into its folder in a process of its own (run_isolated): the
// workflow with the point's overrides, sweep and variants removed.
PointResult run_point_task(const json& task, PluginRegistry& registry, const std::shared_ptr<spdlog::logger>& parent) {
    std::vector<Override> overrides;
    for (const auto& item : task.at("overrides")) overrides.push_back({item.at(0).get<std::string>(), item.at(1)});
    const std::string name = task.at("name").get<std::string>();
    const std::string stop_when_nonzero = task.at("stop_when").get<std::string>();
    const fs::path file = task.at("file").get<std::string>();
    const auto scalars = task.at("scalars").get<std::vector<std::string>>();
    const json identity = {{"name", name}, {"overrides", task.at("overrides")}};
    return run_isolated(task.at("folder").get<std::string>(), identity, [&](const fs::path& folder) {
        PointResult point;
        json raw = task.at("workflow");
        raw.erase("sweep");
        raw.erase("variants");
        try {
            Workflow workflow = build_workflow(file, raw, overrides);
            set_activity("the kernel, building the point's model (plugin constructors and configure())");
            auto model = build_model(std::move(workflow), registry, scalars);
            auto logger = make_logger(name, folder / "log.txt", "warn", false);
            for (auto& sink : parent->sinks()) logger->sinks().push_back(sink);
            RunResult result = execute(*model, folder, logger, false, stop_when_nonzero);
            logger->flush();
            point.status = result.status;
            point.message = result.message;
            point.scalars = result.scalars;
            point.seconds = result.seconds;
            if (model->workflow.loop.type == LoopProgram::Type::increments)
                point.series = series_table(result, model->workflow.loop.load);
        } catch (const InputError& error) {
            point.status = RunStatus::bad_input;
            point.message = error.what();
        } catch (...) {
            point.status = RunStatus::failed;
            point.message = exception_text(std::current_exception());
        }
        return point;
    });
}

// Runs the workflow with extra overrides into `folder`: here, or on the first rank with a free
// slot when the job runs on several MPI ranks. With --resume, a point that an earlier run
// completed is taken from its folder instead.
PointResult run_point(const Workflow& base, const std::vector<Override>& overrides, const fs::path& folder,
                      PluginRegistry& registry, const std::shared_ptr<spdlog::logger>& parent, const std::string& name,
                      const std::string& stop_when_nonzero = "") {
    if (reuse_points)
        if (auto kept = completed_point(folder, {{"name", name}, {"overrides", overrides_json(overrides)}})) {
            std::lock_guard lock(process_mutex());
            parent->debug("{}: complete in {}, kept (--resume)", name, folder.string());
            return *kept;
        }
    const json task = point_task(base, overrides, folder, name, stop_when_nonzero);
    if (!point_pool) return run_point_task(task, registry, parent);
    // a worker thread of parallel_for holds process_mutex(); it waits for another rank without it
    if (worker_lock) worker_lock->unlock();
    json result = point_pool->run(task, [&](const json& here) {
        if (worker_lock) worker_lock->lock();
        json out = point_json(run_point_task(here, registry, parent));
        if (worker_lock) worker_lock->unlock();
        return out;
    });
    if (worker_lock) worker_lock->lock();
    return point_from_json(result);
}

std::string value_text(const json& value) {
    if (value.is_number()) return format_double(value.get<double>());
    if (value.is_string()) return value.get<std::string>();
    return value.dump();
}

std::vector<std::string> requested_columns(const Workflow& workflow, const std::vector<PointResult>& points) {
    std::vector<std::string> columns;
    auto add = [&](const std::string& name) {
        if (std::find(columns.begin(), columns.end(), name) == columns.end()) columns.push_back(name);
    };
    for (const auto& pattern : workflow.outputs.scalars) {
        if (pattern.size() > 2 && pattern.substr(pattern.size() - 2) == ".*") {
            std::string prefix = pattern.substr(0, pattern.size() - 1);
            for (const auto& point : points)
                for (const auto& [name, value] : point.scalars)
                    if (name.rfind(prefix, 0) == 0) add(name);
        } else {
            add(pattern);
        }
    }
    return columns;
}

// "name (unit)" with the unit from outputs.units, else a unit the transition diagram also
// assumes for a path ending in load (N) or speed (m/s), else the name alone.
std::string axis_label(const Workflow& workflow, const std::string& name) {
    if (auto it = workflow.outputs.units.find(name); it != workflow.outputs.units.end())
        return it->second.empty() ? name : name + " (" + it->second + ")";
    const std::string last = split_path(name).back();
    if (name.rfind("parameters.", 0) == 0 && last == "load") return name + " (N)";
    if (name.rfind("parameters.", 0) == 0 && (last == "speed" || last == "sliding_speed")) return name + " (m/s)";
    return name;
}

int run_bisection(const Workflow& workflow, const fs::path& folder, int threads, PluginRegistry& registry,
                  const std::shared_ptr<spdlog::logger>& logger);

// A transition line for a map: transition.csv of a bisection (or the run folder holding it),
// relative to the workflow file. Its first column is the `over` path, `transition` the
// bisected value and `<path>_low` names the bisected path; returned as (x, y) of the map.
std::vector<std::pair<double, double>> read_transition_line(const Workflow& workflow, const std::string& x_path,
                                                            const std::string& y_path,
                                                            const fs::path& run_folder = {}) {
    const std::string key = "sweep.map.transition";
    const json& source = workflow.sweep["map"]["transition"];
    // {"bisect": ...}: the bisection this run made in its transition/ folder
    fs::path file = source.is_object() ? run_folder / "transition" : fs::path(source.get<std::string>());
    if (file.is_relative()) file = workflow.directory() / file;
    if (fs::is_directory(file)) file /= "transition.csv";
    std::ifstream in(file);
    if (!in)
        throw InputError(key, "cannot read '" + file.string() + "' (a transition.csv or a run folder holding one)");
    const auto split = split_csv_line;
    std::string line;
    std::getline(in, line);
    const auto header = split(line);
    int transition = -1;
    std::string bisected;
    for (std::size_t c = 0; c < header.size(); ++c) {
        if (header[c] == "transition") transition = static_cast<int>(c);
        if (bisected.empty() && header[c].size() > 4 && header[c].substr(header[c].size() - 4) == "_low")
            bisected = header[c].substr(0, header[c].size() - 4);
    }
    if (header.empty() || transition < 0 || bisected.empty())
        throw InputError(key,
                         "'" + file.string() + "' is not a transition.csv (no 'transition' and '<path>_low' columns)");
    const std::string& over = header[0];
    const bool over_is_y = over == y_path && bisected == x_path;
    if (!over_is_y && !(over == x_path && bisected == y_path))
        throw InputError(key, "'" + file.string() + "' gives " + over + " against " + bisected +
                                  "; the map's axes are " + x_path + " and " + y_path);
    std::vector<std::pair<double, double>> points;
    while (std::getline(in, line)) {
        const auto cells = split(line);
        if (cells.size() <= static_cast<std::size_t>(transition) || cells[transition].empty()) continue;
        try {
            const double over_value = std::stod(cells[0]), value = std::stod(cells[transition]);
            points.push_back(over_is_y ? std::pair{value, over_value} : std::pair{over_value, value});
        } catch (const std::exception&) {
            throw InputError(key, "'" + file.string() + "': not a number in line '" + line + "'");
        }
    }
    std::sort(points.begin(), points.end(), [over_is_y](const auto& a, const auto& b) {
        return over_is_y ? a.second < b.second : a.first < b.first;
    });
    return points;
}

// wear_map.csv and figures/wear_map.svg of a grid sweep with sweep.map.
void write_map(const Workflow& workflow, const fs::path& folder, const std::vector<std::string>& paths,
               const std::vector<std::vector<json>>& values, const std::vector<std::vector<std::size_t>>& combinations,
               const std::vector<PointResult>& points, const std::vector<std::pair<double, double>>& transition) {
    const json& request = workflow.sweep["map"];
    const std::string x_path = request["x"].get<std::string>(), y_path = request["y"].get<std::string>();
    const std::string scalar = request["scalar"].get<std::string>();
    const std::string failed = request.value("failed", std::string());
    const std::size_t px = std::find(paths.begin(), paths.end(), x_path) - paths.begin();
    const std::size_t py = std::find(paths.begin(), paths.end(), y_path) - paths.begin();
    MapFigure map;
    map.log = request.value("log", false);
    if (request.contains("levels")) map.levels = request["levels"].get<std::vector<double>>();
    auto sorted_unique = [](const std::vector<json>& list) {
        std::vector<double> result;
        for (const auto& v : list) result.push_back(v.get<double>());
        std::sort(result.begin(), result.end());
        result.erase(std::unique(result.begin(), result.end()), result.end());
        return result;
    };
    map.x = sorted_unique(values[px]);
    map.y = sorted_unique(values[py]);
    map.values.assign(map.x.size() * map.y.size(), NAN);
    map.severe.assign(map.values.size(), false);
    std::ostringstream csv;
    csv << x_path << "," << y_path << "," << scalar << ",status,severe\n";
    for (std::size_t index = 0; index < points.size(); ++index) {
        const double xv = values[px][combinations[index][px]].get<double>();
        const double yv = values[py][combinations[index][py]].get<double>();
        const std::size_t i = std::lower_bound(map.x.begin(), map.x.end(), xv) - map.x.begin();
        const std::size_t j = std::lower_bound(map.y.begin(), map.y.end(), yv) - map.y.begin();
        const PointResult& point = points[index];
        auto value = point.scalars.find(scalar);
        auto flag = failed.empty() ? point.scalars.end() : point.scalars.find(failed);
        const bool severe = flag != point.scalars.end() && flag->second != 0.0;
        const double v = value == point.scalars.end() ? NAN : value->second;
        // a point that did not end ok has no value on the map (its status is in the CSV)
        if (point.status == RunStatus::ok) map.values[j * map.x.size() + i] = v;
        map.severe[j * map.x.size() + i] = severe;
        csv << format_double(xv) << "," << format_double(yv) << "," << format_double(v) << ","
            << to_string(point.status) << "," << (severe ? 1 : 0) << "\n";
    }
    // a name no point produced is a typo, not a map of empty values
    if (std::none_of(points.begin(), points.end(), [&](const PointResult& p) { return p.scalars.count(scalar) > 0; })) {
        std::string produced;
        for (const auto& point : points)
            if (point.status == RunStatus::ok) {
                for (const auto& [name, value] : point.scalars) produced += (produced.empty() ? "" : ", ") + name;
                break;
            }
        throw InputError("sweep.map.scalar",
                         "'" + scalar + "' was produced by no point" +
                             (produced.empty() ? std::string() : " (a point gives: " + produced + ")"));
    }
    write_text(folder / "wear_map.csv", csv.str());
    map.title = workflow.resolved.value("description", "map of " + scalar).substr(0, 80);
    map.x_label = axis_label(workflow, x_path);
    map.y_label = axis_label(workflow, y_path);
    map.value_label = axis_label(workflow, scalar);
    map.transition = transition;
    if (workflow.sweep.contains("reference_points")) {
        const std::string x_key = split_path(x_path).back(), y_key = split_path(y_path).back();
        json sets = workflow.sweep["reference_points"];
        if (sets.is_object()) sets = json::array({sets});
        for (const auto& set : sets) {
            if (!set.contains(x_key) || !set.contains(y_key)) continue;
            std::vector<std::pair<double, double>> references;
            for (std::size_t k = 0; k < set[x_key].size() && k < set[y_key].size(); ++k)
                references.emplace_back(set[x_key][k].get<double>(), set[y_key][k].get<double>());
            map.references.emplace_back(set.value("label", std::string("reference")), references);
        }
    }
    fs::create_directories(folder / "figures");
    write_map_svg(folder / "figures" / "wear_map.svg", map);
}

int run_grid_sweep(const Workflow& workflow, const fs::path& folder, int threads, PluginRegistry& registry,
                   const std::shared_ptr<spdlog::logger>& logger) {
    std::vector<std::string> paths;
    std::vector<std::vector<json>> values;
    for (const auto& [path, list] : workflow.sweep["grid"].items()) {
        paths.push_back(path);
        values.emplace_back(list.begin(), list.end());
    }
    std::vector<std::vector<std::size_t>> combinations{{}};
    for (const auto& list : values) {
        std::vector<std::vector<std::size_t>> next;
        for (const auto& combination : combinations)
            for (std::size_t i = 0; i < list.size(); ++i) {
                auto extended = combination;
                extended.push_back(i);
                next.push_back(extended);
            }
        combinations = next;
    }
    const int count = static_cast<int>(combinations.size());
    // a map's criterion failed at any increment is a failed point, as in a bisection
    const bool with_map = workflow.sweep.contains("map");
    const std::string stop_when = with_map ? workflow.sweep["map"].value("failed", std::string()) : std::string();
    std::vector<std::pair<double, double>> transition;
    const bool with_line = with_map && workflow.sweep["map"].contains("transition");
    // the map's own transition line: the bisection over the map's y values into transition/ (its
    // transition.csv, evaluations and diagram). On one process it runs first; on several MPI
    // ranks beside the grid points (the pool bounds the points at once), so that its chains of
    // evaluations do not wait for the grid: only the map's figure needs the line
    std::optional<Workflow> bisection;
    std::thread line_thread;
    std::exception_ptr line_error;
    if (with_line && workflow.sweep["map"]["transition"].is_object()) {
        const json& map = workflow.sweep["map"];
        const std::string y = map["y"].get<std::string>();
        json raw = workflow.raw;
        raw["sweep"] = json{{"bisect", map["transition"]["bisect"]}, {"over", {{y, workflow.sweep["grid"][y]}}}};
        if (workflow.sweep.contains("reference_points"))
            raw["sweep"]["reference_points"] = workflow.sweep["reference_points"];
        raw.erase("variants");
        bisection = build_workflow(workflow.file, raw, {});
        logger->info("transition line: bisection of '{}' over '{}'",
                     map["transition"]["bisect"]["path"].get<std::string>(), y);
        auto bisect = [&] {
            try {
                run_bisection(*bisection, folder / "transition", threads, registry, logger);
            } catch (...) {
                line_error = std::current_exception();
            }
        };
        if (point_pool)
            line_thread = std::thread(bisect);
        else
            bisect();
    }
    std::vector<PointResult> points(count);
    std::atomic<int> done{0};
    parallel_for(count, point_slots(threads), [&](int index) {
        std::vector<Override> overrides;
        for (std::size_t p = 0; p < paths.size(); ++p)
            overrides.push_back({paths[p], values[p][combinations[index][p]]});
        char name[32];
        std::snprintf(name, sizeof name, "point_%04d", index);
        points[index] = run_point(workflow, overrides, folder / "points" / name, registry, logger, name, stop_when);
        std::lock_guard lock(process_mutex());
        logger->info("sweep point {}/{} ({}): {} in {:.2f} s", ++done, count, name, to_string(points[index].status),
                     points[index].seconds);
        if (!points[index].message.empty()) logger->warn("{}: {}", name, points[index].message);
        notify_point(name, points[index].status, points[index].seconds);
    });
    if (line_thread.joinable()) line_thread.join();
    if (line_error) std::rethrow_exception(line_error);
    if (with_line)
        transition = read_transition_line(workflow, workflow.sweep["map"]["x"].get<std::string>(),
                                          workflow.sweep["map"]["y"].get<std::string>(), folder);
    auto columns = requested_columns(workflow, points);
    std::ostringstream csv;
    csv << "point";
    for (const auto& path : paths) csv << "," << path;
    csv << ",status,seconds";
    for (const auto& column : columns) csv << "," << column;
    csv << "\n";
    int worst = kExitOk;
    for (int index = 0; index < count; ++index) {
        csv << index;
        for (std::size_t p = 0; p < paths.size(); ++p) csv << "," << value_text(values[p][combinations[index][p]]);
        csv << "," << to_string(points[index].status) << "," << format_double(points[index].seconds);
        for (const auto& column : columns) {
            auto it = points[index].scalars.find(column);
            csv << "," << (it == points[index].scalars.end() ? "" : format_double(it->second));
        }
        csv << "\n";
        worst = combine_exit_codes(worst, points[index].status);
    }
    write_text(folder / "sweep.csv", csv.str());
    if (with_map) write_map(workflow, folder, paths, values, combinations, points, transition);
    return worst;
}

// A bisection of the transition value (sweep.bisect.path) per value of sweep.over: each line
// brackets the value at which the criterion `until` first fails, to the resolution. A point that
// did not converge (a solver or a coupled group stopped before its tolerance) is neither passed
// nor failed: it is undetermined (sweep.bisect.not_converged "undetermined", the default), listed
// in transition.csv, and the line keeps the bracket of its determined points; with "failed" it
// counts as failed (an avalanche that never settles is the severe regime).
class Bisection {
public:
    Bisection(const Workflow& workflow, const fs::path& folder, PluginRegistry& registry,
              const std::shared_ptr<spdlog::logger>& logger)
        : workflow_(workflow),
          bisect_(workflow.sweep["bisect"]),
          folder_(folder),
          registry_(registry),
          logger_(logger),
          path_(bisect_["path"].get<std::string>()),
          until_(bisect_["until"].get<std::string>()),
          resolution_(bisect_["resolution"].get<double>()),
          not_converged_(bisect_.value("not_converged", std::string("undetermined"))) {
        if (workflow.sweep.contains("over"))
            for (const auto& [p, list] : workflow.sweep["over"].items()) {
                over_paths_.push_back(p);
                over_values_.emplace_back(list.begin(), list.end());
            }
        if (over_paths_.size() > 1) throw InputError("sweep.over", "bisection takes one 'over' path");
        if (not_converged_ != "undetermined" && not_converged_ != "failed")
            throw InputError("sweep.bisect.not_converged", "must be \"undetermined\" or \"failed\"");
        lines_.resize(over_paths_.empty() ? 1 : over_values_[0].size());
        evaluations_csv_ << over_name() << "," << path_ << ",status,failed,verdict,seconds\n";
    }

    int run(int threads) {
        logger_->info("bisection: a point that did not converge counts as {} (sweep.bisect.not_converged)",
                      not_converged_);
        parallel_for(static_cast<int>(lines_.size()), point_slots(threads), [this](int index) { run_line(index); });
        int worst = write_transition_csv();
        write_diagram();
        // line by line, each in the order of its evaluations: the same table however many lines
        // ran at once, on however many ranks
        for (const auto& line : lines_)
            for (const auto& row : line.evaluation_rows) evaluations_csv_ << row;
        write_text(folder_ / "evaluations.csv", evaluations_csv_.str());
        if (workflow_.sweep.contains("reference_points"))
            write_json(folder_ / "reference_points.json", workflow_.sweep["reference_points"]);
        return worst;
    }

private:
    enum class Verdict { passed, failed, undetermined, error };
    static const char* text(Verdict verdict) {
        switch (verdict) {
            case Verdict::passed: return "passed";
            case Verdict::failed: return "failed";
            case Verdict::undetermined: return "undetermined";
            case Verdict::error: return "error";
        }
        return "error";
    }

    struct Line {
        double low = 0, high = 0;
        Verdict at_low = Verdict::error, at_high = Verdict::error;
        std::vector<double> undetermined;  // values whose point did not converge
        int evaluations = 0;
        double seconds = 0;
        RunStatus status = RunStatus::ok;
        std::string message;
        std::vector<std::string> evaluation_rows;  // of evaluations.csv, in evaluation order
        bool failed_low() const { return at_low == Verdict::failed; }
        // a transition between two determined points: passed at low, failed at high
        bool bracketed() const { return at_low == Verdict::passed && at_high == Verdict::failed; }
    };

    std::string over_name() const { return over_paths_.empty() ? "over" : over_paths_[0]; }
    std::string over_text(int index) const { return over_paths_.empty() ? "" : value_text(over_values_[0][index]); }

    // Both ends first; a transition inside the range is then halved down to the resolution. An
    // undetermined point stops the halving: the bracket stays that of the determined points.
    void run_line(int index) {
        Line& line = lines_[index];
        line.low = bisect_["low"].get<double>();
        line.high = bisect_["high"].get<double>();
        line.at_low = evaluate(index, line.low);
        if (line.at_low == Verdict::error || line.at_low == Verdict::failed) return;  // failed: below the range
        line.at_high = evaluate(index, line.high);
        if (line.at_high != Verdict::failed || line.at_low != Verdict::passed) return;
        // (relative slack: 2.6 - 2.5 must count as a resolution of 0.1)
        while (line.high - line.low > resolution_ * (1.0 + 1e-9)) {
            double middle = 0.5 * (line.low + line.high);
            Verdict verdict = evaluate(index, middle);
            if (verdict == Verdict::error || verdict == Verdict::undetermined) return;
            (verdict == Verdict::failed ? line.high : line.low) = middle;
        }
    }

    // One run at `value` and its verdict; error when the run did not end ok or converge.
    Verdict evaluate(int index, double value) {
        Line& line = lines_[index];
        std::vector<Override> overrides;
        if (!over_paths_.empty()) overrides.push_back({over_paths_[0], over_values_[0][index]});
        overrides.push_back({path_, value});
        char name[64];
        std::snprintf(name, sizeof name, "line_%02d/eval_%02d", index, line.evaluations);
        // the criterion failed at any increment is a failed point: stop its loop there
        PointResult point =
            run_point(workflow_, overrides, folder_ / "points" / name, registry_, logger_, name, until_);
        ++line.evaluations;
        line.seconds += point.seconds;
        auto it = point.scalars.find(until_);
        const bool failed = it != point.scalars.end() && it->second != 0.0;
        Verdict verdict = failed ? Verdict::failed : Verdict::passed;
        if (point.status == RunStatus::not_converged) {
            verdict = not_converged_ == "failed" ? Verdict::failed : Verdict::undetermined;
            if (verdict == Verdict::undetermined) line.undetermined.push_back(value);
        } else if (point.status != RunStatus::ok) {
            verdict = Verdict::error;
            line.status = point.status;
            line.message = point.message;
        } else if (it == point.scalars.end()) {
            verdict = Verdict::error;
            line.status = RunStatus::bad_input;
            std::string produced;
            for (const auto& [scalar, v] : point.scalars) produced += (produced.empty() ? "" : ", ") + scalar;
            line.message = "sweep.bisect.until: the scalar '" + until_ + "' was not produced by the point" +
                           (produced.empty() ? std::string() : " (it gives: " + produced + ")");
        }
        record(index, value, point, failed, verdict);
        notify_point(name, point.status, point.seconds);
        return verdict;
    }

    void record(int index, double value, const PointResult& point, bool failed, Verdict verdict) {
        std::lock_guard lock(process_mutex());
        lines_[index].evaluation_rows.push_back(over_text(index) + "," + format_double(value) + "," +
                                                std::string(to_string(point.status)) + "," + (failed ? "1" : "0") +
                                                "," + text(verdict) + "," + format_double(point.seconds) + "\n");
        if (point.status == RunStatus::not_converged)
            logger_->warn("bisection {}={} {}={}: did not converge, counted as {}: {}",
                          over_paths_.empty() ? "" : over_paths_[0], over_text(index), path_, format_double(value),
                          text(verdict), point.message);
        else
            logger_->info("bisection {}={} {}={}: {} ({}), {:.2f} s", over_paths_.empty() ? "" : over_paths_[0],
                          over_text(index), path_, format_double(value), text(verdict), to_string(point.status),
                          point.seconds);
    }

    static const char* bracket_text(const Line& line, double resolution) {
        if (line.bracketed()) return line.high - line.low > resolution * (1.0 + 1e-9) ? "wider" : "yes";
        if (line.failed_low()) return "below_low";
        if (line.at_high == Verdict::passed) return "above_high";
        if (line.at_low == Verdict::undetermined || line.at_high == Verdict::undetermined) return "undetermined";
        return "no";
    }

    // transition.csv; returns the combined exit code of the lines. `bracketed`: yes (to the
    // resolution), wider (a point inside did not converge), below_low, above_high,
    // undetermined (an end did not converge) or no (a run ended in error).
    int write_transition_csv() {
        std::ostringstream csv;
        csv << over_name() << ",transition," << path_ << "_low," << path_
            << "_high,bracketed,undetermined,not_converged,evaluations,seconds,status\n";
        int worst = kExitOk;
        for (std::size_t index = 0; index < lines_.size(); ++index) {
            Line& line = lines_[index];
            std::string undetermined;
            for (double value : line.undetermined) {
                if (!undetermined.empty()) undetermined += ';';
                undetermined += format_double(value);
            }
            if (!line.undetermined.empty() && line.status == RunStatus::ok) {
                line.status = RunStatus::not_converged;
                line.message = std::to_string(line.undetermined.size()) + " point" +
                               (line.undetermined.size() == 1 ? "" : "s") + " did not converge (" + undetermined +
                               "): undetermined, neither passed nor failed; the bracket is that of the determined "
                               "points (sweep.bisect.not_converged \"failed\" counts them as failed)";
            }
            csv << over_text(static_cast<int>(index)) << ","
                << (line.bracketed() ? format_double(0.5 * (line.low + line.high)) : "") << ","
                << format_double(line.low) << "," << format_double(line.high) << "," << bracket_text(line, resolution_)
                << "," << undetermined << "," << not_converged_ << "," << line.evaluations << ","
                << format_double(line.seconds) << "," << to_string(line.status) << "\n";
            if (line.status != RunStatus::ok) {
                logger_->error("bisection line {}: {}", index, line.message);
                worst = combine_exit_codes(worst, line.status);
            }
        }
        write_text(folder_ / "transition.csv", csv.str());
        return worst;
    }

    // The diagram: the over value (e.g. load) against the transition value (e.g. speed), with the
    // reference sets whose keys are the last parts of the two paths.
    void write_diagram() const {
        std::vector<DiagramPoint> diagram;
        for (std::size_t index = 0; index < lines_.size(); ++index) {
            const Line& line = lines_[index];
            if (!over_paths_.empty() && line.bracketed() && over_values_[0][index].is_number())
                diagram.push_back({over_values_[0][index].get<double>(), 0.5 * (line.low + line.high)});
        }
        auto references = reference_sets();
        if (diagram.empty() && references.empty()) return;
        std::filesystem::create_directories(folder_ / "figures");
        write_transition_svg(folder_ / "figures" / "transition.svg",
                             workflow_.resolved.value("description", std::string("transition diagram")).substr(0, 80),
                             diagram, references);
    }

    std::vector<std::pair<std::string, std::vector<DiagramPoint>>> reference_sets() const {
        std::vector<std::pair<std::string, std::vector<DiagramPoint>>> references;
        if (over_paths_.empty() || !workflow_.sweep.contains("reference_points")) return references;
        const std::string over_key = split_path(over_paths_[0]).back(), value_key = split_path(path_).back();
        json sets = workflow_.sweep["reference_points"];
        if (sets.is_object()) sets = json::array({sets});
        for (const auto& set : sets) {
            if (!set.contains(over_key) || !set.contains(value_key)) continue;
            std::vector<DiagramPoint> points;
            for (std::size_t i = 0; i < set[over_key].size() && i < set[value_key].size(); ++i)
                points.push_back({set[over_key][i].get<double>(), set[value_key][i].get<double>()});
            references.emplace_back(set.value("label", std::string("reference")), points);
        }
        return references;
    }

    const Workflow& workflow_;
    const json& bisect_;
    fs::path folder_;
    PluginRegistry& registry_;
    std::shared_ptr<spdlog::logger> logger_;
    std::string path_, until_;
    double resolution_;
    std::string not_converged_;  // "undetermined" or "failed"
    std::vector<std::string> over_paths_;
    std::vector<std::vector<json>> over_values_;
    std::vector<Line> lines_;
    std::ostringstream evaluations_csv_;
};

int run_bisection(const Workflow& workflow, const fs::path& folder, int threads, PluginRegistry& registry,
                  const std::shared_ptr<spdlog::logger>& logger) {
    return Bisection(workflow, folder, registry, logger).run(threads);
}

// The series scalars requested (outputs.series, node.* expanded over every history).
std::vector<std::string> requested_series(const Workflow& workflow, const std::vector<PointResult>& points) {
    std::vector<std::string> columns;
    auto add = [&](const std::string& name) {
        if (std::find(columns.begin(), columns.end(), name) == columns.end()) columns.push_back(name);
    };
    for (const auto& pattern : workflow.outputs.series) {
        if (pattern.size() > 2 && pattern.substr(pattern.size() - 2) == ".*") {
            std::string prefix = pattern.substr(0, pattern.size() - 1);
            for (const auto& point : points)
                for (const auto& name : point.series.columns)
                    if (name.rfind(prefix, 0) == 0) add(name);
        } else {
            add(pattern);
        }
    }
    return columns;
}

// variants_series.csv (one block of rows per variant, its own series.csv values) and one figure
// per requested series scalar with every variant's history, figures/variants/<scalar>.svg.
void write_variant_histories(const Workflow& workflow, const fs::path& folder, const std::vector<std::string>& names,
                             const std::vector<PointResult>& points, spdlog::logger& logger) {
    const auto scalars = requested_series(workflow, points);
    bool with_cycle = false, all_cycles = true, sliding = false;
    for (const auto& point : points) {
        if (point.series.rows.empty()) continue;
        const bool cycles = point.series.column("cycle") >= 0;
        with_cycle = with_cycle || cycles;
        all_cycles = all_cycles && cycles;
        if (int c = point.series.column("sliding_distance"); c >= 0)
            for (const auto& row : point.series.rows) sliding = sliding || (std::isfinite(row[c]) && row[c] != 0.0);
    }
    std::vector<std::string> columns{"increment", "time", "load"};
    if (with_cycle) columns.push_back("cycle");
    columns.insert(columns.end(), scalars.begin(), scalars.end());
    std::ostringstream csv;
    csv << "variant";
    for (const auto& column : columns) csv << "," << column;
    csv << "\n";
    for (std::size_t v = 0; v < points.size(); ++v) {
        const SeriesTable& series = points[v].series;
        std::vector<int> index;
        for (const auto& column : columns) index.push_back(series.column(column));
        for (const auto& row : series.rows) {
            csv << names[v];
            for (int c : index) csv << "," << (c < 0 ? "" : format_double(row[c]));
            csv << "\n";
        }
    }
    write_text(folder / "variants_series.csv", csv.str());

    const bool have_rows =
        std::any_of(points.begin(), points.end(), [](const PointResult& p) { return !p.series.rows.empty(); });
    if (scalars.empty() || !have_rows) return;
    const std::string x_column = with_cycle && all_cycles ? "cycle" : sliding ? "sliding_distance" : "increment";
    const std::string x_label = x_column == "cycle"              ? "load cycles, time / period (1)"
                                : x_column == "sliding_distance" ? "sliding distance (m)"
                                                                 : "increment";
    const fs::path figures = folder / "figures" / "variants";
    fs::create_directories(figures);
    const std::string description = workflow.resolved.value("description", std::string("variants"));
    for (const auto& scalar : scalars) {
        if (std::none_of(points.begin(), points.end(),
                         [&](const PointResult& p) { return p.series.column(scalar) >= 0; })) {
            logger.warn("outputs.series: no variant has a history of '{}'; no figure drawn", scalar);
            continue;
        }
        std::vector<HistoryLine> lines;
        for (std::size_t v = 0; v < points.size(); ++v) {
            HistoryLine line{names[v], std::string(to_string(points[v].status)), {}, {}};
            const SeriesTable& series = points[v].series;
            const int cx = series.column(x_column), cy = series.column(scalar);
            if (cx >= 0 && cy >= 0)
                for (const auto& row : series.rows) {
                    line.x.push_back(row[cx]);
                    line.y.push_back(row[cy]);
                }
            lines.push_back(std::move(line));
        }
        write_history_svg(figures / (scalar + ".svg"), description.substr(0, 60) + ": " + scalar, x_label,
                          axis_label(workflow, scalar), lines, workflow.outputs.log_y(scalar));
    }
}

int run_variants(const Workflow& workflow, const fs::path& folder, int threads, PluginRegistry& registry,
                 const std::shared_ptr<spdlog::logger>& logger) {
    // The workflow as written runs too, as variant "base", so every variant has its reference.
    std::vector<std::string> names;
    std::vector<std::vector<Override>> sets;
    for (auto& [name, overrides] : variant_sets(workflow)) {
        names.push_back(name);
        sets.push_back(std::move(overrides));
    }
    const int count = static_cast<int>(names.size());
    std::vector<PointResult> points(count);
    parallel_for(count, point_slots(threads), [&](int index) {
        points[index] =
            run_point(workflow, sets[index], folder / "variants" / names[index], registry, logger, names[index]);
        std::lock_guard lock(process_mutex());
        logger->info("variant {}: {} in {:.2f} s", names[index], to_string(points[index].status),
                     points[index].seconds);
        if (!points[index].message.empty()) logger->warn("{}: {}", names[index], points[index].message);
        notify_point(names[index], points[index].status, points[index].seconds);
    });
    auto columns = requested_columns(workflow, points);
    std::ostringstream csv;
    csv << "variant,status,seconds";
    for (const auto& column : columns) csv << "," << column;
    csv << "\n";
    int worst = kExitOk;
    for (int index = 0; index < count; ++index) {
        csv << names[index] << "," << to_string(points[index].status) << "," << format_double(points[index].seconds);
        for (const auto& column : columns) {
            auto it = points[index].scalars.find(column);
            csv << "," << (it == points[index].scalars.end() ? "" : format_double(it->second));
        }
        csv << "\n";
        worst = combine_exit_codes(worst, points[index].status);
    }
    write_text(folder / "variants.csv", csv.str());
    if (!workflow.outputs.series.empty() && workflow.loop.type == LoopProgram::Type::increments)
        write_variant_histories(workflow, folder, names, points, *logger);
    // the variants compared with the first (base): comparison.csv, the fields side by side, and
    // every variant's field figures redrawn on one colour scale per quantity
    std::vector<fs::path> compared;
    std::vector<std::string> labels;
    for (const auto& name : names)
        if (fs::exists(folder / "variants" / name / "summary.json")) {
            compared.push_back(folder / "variants" / name);
            labels.push_back(name);
        }
    try {
        if (!compared.empty()) draw_field_figures(compared);
        if (compared.size() >= 2 && labels.front() == "base")
            write_comparison(compared, labels, folder, {}, "", *logger);
    } catch (const std::exception& error) {
        // the variants' own results stand; only their comparison is missing
        logger->warn("the variants could not be compared: {}", error.what());
    }
    return worst;
}

// Lines of a CSV file (the header first); empty when the file is absent.
std::vector<std::string> csv_lines(const fs::path& file) {
    std::vector<std::string> lines;
    std::ifstream in(file);
    for (std::string line; std::getline(in, line);)
        if (!line.empty()) lines.push_back(line);
    return lines;
}

// One CSV of every variant's `file`, with a first column `variant`. Every variant runs the same
// sweep, so the files have the same columns; a variant whose columns differ (a plugin with
// other scalars) gets its own header line before its rows.
void combine_variant_csv(const fs::path& folder, const std::vector<std::string>& names, const std::string& file) {
    std::ostringstream csv;
    std::string header;
    bool any = false;
    for (const auto& name : names) {
        const auto lines = csv_lines(folder / "variants" / name / file);
        if (lines.empty()) continue;
        any = true;
        if (header.empty()) {
            header = lines[0];
            csv << "variant," << header << "\n";
        } else if (lines[0] != header) {
            // a variant with other columns (other scalars): its rows under a header of their own
            csv << "variant," << lines[0] << "\n";
        }
        for (std::size_t i = 1; i < lines.size(); ++i) csv << name << "," << lines[i] << "\n";
    }
    if (any) write_text(folder / file, csv.str());
}

int run_bisection(const Workflow& workflow, const fs::path& folder, int threads, PluginRegistry& registry,
                  const std::shared_ptr<spdlog::logger>& logger);
int run_grid_sweep(const Workflow& workflow, const fs::path& folder, int threads, PluginRegistry& registry,
                   const std::shared_ptr<spdlog::logger>& logger);

// Variants x a sweep (grid, map or bisection): each variant runs the whole sweep in
// variants/<name>/; the results are combined with a `variant` column (sweep.csv, wear_map.csv,
// transition.csv, evaluations.csv; a map's bisected line in transition/) and the transition
// diagram of a bisection or of a map's line gets one line per variant.
int run_variant_sweeps(const Workflow& workflow, const fs::path& folder, int threads, PluginRegistry& registry,
                       const std::shared_ptr<spdlog::logger>& logger) {
    const auto sets = variant_sets(workflow);
    const bool bisection = workflow.sweep.contains("bisect");
    std::vector<std::string> names;
    int worst = kExitOk;
    auto rank = [](int c) { return c == kExitFailure ? 3 : c == kExitBadInput ? 2 : c == kExitNotConverged ? 1 : 0; };
    for (const auto& [name, overrides] : sets) {
        names.push_back(name);
        const Workflow variant = variant_workflow(workflow, overrides);
        const fs::path dir = folder / "variants" / name;
        fs::create_directories(dir);
        write_json(dir / "workflow.json", variant.raw);
        logger->info("variant {}: the whole sweep in variants/{}/", name, name);
        const int code = bisection ? run_bisection(variant, dir, threads, registry, logger)
                                   : run_grid_sweep(variant, dir, threads, registry, logger);
        logger->info("variant {}: sweep done, exit code {}", name, code);
        if (rank(code) > rank(worst)) worst = code;
    }
    for (const char* file : {"sweep.csv", "wear_map.csv", "transition.csv", "evaluations.csv"})
        combine_variant_csv(folder, names, file);
    // a map's transition line bisected in the same job: in each variant's transition/
    const bool map_line = workflow.sweep.contains("map") && workflow.sweep["map"].contains("transition") &&
                          workflow.sweep["map"]["transition"].is_object();
    if (map_line) {
        fs::create_directories(folder / "transition");
        for (const char* file : {"transition/transition.csv", "transition/evaluations.csv"})
            combine_variant_csv(folder, names, file);
    }
    if (bisection || map_line) {
        const std::string line_file = bisection ? "transition.csv" : "transition/transition.csv";
        // one transition line per variant: over value against the bisected transition value
        std::vector<std::pair<std::string, std::vector<DiagramPoint>>> curves;
        for (const auto& name : names) {
            std::vector<DiagramPoint> points;
            const auto lines = csv_lines(folder / "variants" / name / line_file);
            for (std::size_t i = 1; i < lines.size(); ++i) {
                const std::vector<std::string> cells = split_csv_line(lines[i]);
                if (cells.size() < 2 || cells[0].empty() || cells[1].empty()) continue;
                try {
                    points.push_back({std::stod(cells[0]), std::stod(cells[1])});
                } catch (const std::exception&) {
                }
            }
            curves.emplace_back(name, std::move(points));
        }
        std::vector<std::pair<std::string, std::vector<DiagramPoint>>> references;
        const bool over_known = map_line || (workflow.sweep.contains("over") && !workflow.sweep["over"].empty());
        if (workflow.sweep.contains("reference_points") && over_known) {
            // a map's line runs over its y with its x bisected
            const std::string over_key = split_path(map_line ? workflow.sweep["map"]["y"].get<std::string>()
                                                             : workflow.sweep["over"].begin().key())
                                             .back();
            const std::string value_key = split_path(map_line ? workflow.sweep["map"]["x"].get<std::string>()
                                                              : workflow.sweep["bisect"]["path"].get<std::string>())
                                              .back();
            json reference_sets = workflow.sweep["reference_points"];
            if (reference_sets.is_object()) reference_sets = json::array({reference_sets});
            for (const auto& set : reference_sets) {
                if (!set.contains(over_key) || !set.contains(value_key)) continue;
                std::vector<DiagramPoint> points;
                for (std::size_t i = 0; i < set[over_key].size() && i < set[value_key].size(); ++i)
                    points.push_back({set[over_key][i].get<double>(), set[value_key][i].get<double>()});
                references.emplace_back(set.value("label", std::string("reference")), points);
            }
        }
        fs::create_directories(folder / "figures");
        write_transition_svg(folder / "figures" / "transition.svg",
                             workflow.resolved.value("description", std::string("transition diagram")).substr(0, 80),
                             curves, references);
    }
    return worst;
}

// Inputs of a sweep read from other files (a map's transition line): checked before anything runs.
void check_sweep_files(const Workflow& workflow) {
    if (!workflow.sweep.is_object() || !workflow.sweep.contains("map")) return;
    const json& map = workflow.sweep["map"];
    if (map.contains("transition") && map["transition"].is_string())
        read_transition_line(workflow, map["x"].get<std::string>(), map["y"].get<std::string>());
}

// Every variant checked as the workflow is (its plugins, parameters, references, a sweep's
// files), before anything runs: a problem is reported at `variants.<name>` with its key.
void check_variant_models(const Workflow& workflow, PluginRegistry& registry) {
    if (!workflow.variants.is_object()) return;
    std::vector<Diagnostic> problems;
    for (const auto& [name, overrides] : variant_sets(workflow)) {
        if (name == "base") continue;
        try {
            const Workflow variant = variant_workflow(workflow, overrides);
            build_model(variant, registry, sweep_scalars(variant));
            check_sweep_files(variant);
        } catch (const WorkflowError& error) {
            for (const auto& problem : error.diagnostics())
                problems.push_back({"variants." + name,
                                    problem.where.empty() ? problem.message : problem.where + ": " + problem.message});
        } catch (const InputError& error) {
            problems.push_back({"variants." + name, error.what()});
        }
    }
    if (!problems.empty()) throw WorkflowError(workflow.file.string(), problems);
}

void print_error(const std::exception& error) {
    std::cerr << "error: " << error.what() << std::endl;
}

// FFTW wisdom is kept between runs so that planning does not dominate many small solves
// (numerics::default_wisdom_path()).
fs::path wisdom_file() {
    return numerics::default_wisdom_path();
}

// FNV-1a, 64 bits, in hex: the same text gives the same hash on every machine and build.
std::string text_hash(const std::string& text) {
    std::uint64_t hash = 14695981039346656037ull;
    for (unsigned char c : text) {
        hash ^= c;
        hash *= 1099511628211ull;
    }
    char hex[17];
    std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(hash));
    return hex;
}

// The workflow a run folder is made with, after --set (its keys sorted): what --resume checks.
std::string workflow_hash(const Workflow& workflow) {
    return text_hash(workflow.raw.dump());
}

// --resume: the earlier folder to continue, checked to be of the same workflow; empty when there
// is none (the run starts afresh). Throws InputError naming --resume when the workflow differs.
fs::path folder_to_resume(const fs::path& out, const std::string& hash) {
    const fs::path earlier = RunFolder::resumable(out);
    if (earlier.empty()) return earlier;
    std::string recorded;
    try {
        std::ifstream in(earlier / RunFolder::kResumeFile);
        recorded = json::parse(in).at("workflow_hash").get<std::string>();
    } catch (const std::exception& error) {
        throw InputError("--resume",
                         "cannot read " + (earlier / RunFolder::kResumeFile).string() + ": " + error.what());
    }
    if (recorded != hash)
        throw InputError("--resume", "the workflow (after --set) differs from the one " + earlier.string() +
                                         " was made with (hash " + hash + ", recorded " + recorded +
                                         "); resume with the same workflow and --set values, or choose another --out");
    return earlier;
}

void save_wisdom(const fs::path& file) {
    std::error_code error;
    // a FIFO, device or folder at the wisdom path is left alone (never replaced by a file)
    if (file.empty() || (fs::exists(fs::symlink_status(file, error)) && !fs::is_regular_file(file, error))) return;
    fs::create_directories(file.parent_path(), error);
    // written beside and renamed, so that concurrent runs never read a half-written file
    fs::path temporary = file;
    temporary += ".tmp-" + std::to_string(getpid());
    if (numerics::export_wisdom(temporary.string())) fs::rename(temporary, file, error);
    fs::remove(temporary, error);
}

}  // namespace

// What was read and how it was changed, in the log of the run ("workflow").
static void log_workflow(const JobOptions& options, const fs::path& out, const spdlog::logger& parent) {
    auto logger = child_logger("workflow", parent);
    logger->info("workflow {} -> {}", options.workflow.string(), out.string());
    for (const auto& item : options.overrides) logger->debug("--set {}={}", item.path, item.value.dump());
}

std::unique_ptr<Model> check_job(const JobOptions& options, PluginRegistry& registry) {
    Workflow workflow = options.document.is_null()
                            ? read_workflow(options.workflow, options.overrides)
                            : build_workflow(options.workflow, options.document, options.overrides);
    const std::vector<std::string> extra_scalars = sweep_scalars(workflow);
    auto model = build_model(std::move(workflow), registry, extra_scalars);
    check_sweep_files(model->workflow);
    check_variant_models(model->workflow, registry);
    return model;
}

RunResult run_model_into(Model& model, const fs::path& folder, const std::shared_ptr<spdlog::logger>& logger) {
    return execute(model, folder, logger, false);
}

namespace {

// At most 2 + ceil(log2((high - low) / resolution)) evaluations per bisection line: both ends,
// then one halving per evaluation until the bracket is no wider than the resolution.
int bisection_evaluations(const json& bisect) {
    const double width = bisect["high"].get<double>() - bisect["low"].get<double>();
    const double resolution = bisect["resolution"].get<double>();
    int halvings = 0;
    for (double bracket = width; bracket > resolution && halvings < 200; bracket /= 2.0) ++halvings;
    return 2 + halvings;
}

std::string values_text(const json& list) {
    std::string text;
    for (const auto& value : list) text += (text.empty() ? "" : ", ") + value.dump();
    return text;
}

// What one workflow (one variant) would evaluate; returns the most runs it can take.
long long describe_sweep(const Workflow& workflow, std::ostream& out) {
    const json& sweep = workflow.sweep;
    if (!sweep.is_object() || sweep.empty()) {
        out << "  one run (no sweep)\n";
        return 1;
    }
    long long runs = 0;
    const auto describe_bisection = [&](const json& bisect, const std::string& over, const json& values,
                                        const char* what) {
        const long long lines = values.is_array() ? static_cast<long long>(values.size()) : 1;
        const int evaluations = bisection_evaluations(bisect);
        out << "  " << what << "bisection of " << bisect["path"].get<std::string>() << " in [" << bisect["low"].dump()
            << ", " << bisect["high"].dump() << "] to " << bisect["resolution"].dump() << " until "
            << bisect["until"].get<std::string>();
        if (!over.empty()) out << ", over " << over << " = " << values_text(values);
        out << ": " << lines << (lines == 1 ? " line" : " lines") << " of at most " << evaluations
            << " evaluations (2 when the transition lies outside the range)\n";
        runs += lines * evaluations;
    };
    if (sweep.contains("bisect")) {
        std::string over;
        json values = json::array();
        if (sweep.contains("over") && !sweep["over"].empty()) {
            over = sweep["over"].begin().key();
            values = sweep["over"].begin().value();
        }
        describe_bisection(sweep["bisect"], over, values, "");
    }
    if (sweep.contains("grid")) {
        long long points = 1;
        std::string axes;
        for (const auto& [path, list] : sweep["grid"].items()) {
            points *= static_cast<long long>(list.size());
            out << "  grid " << path << " = " << values_text(list) << "\n";
            axes += (axes.empty() ? "" : " x ") + std::to_string(list.size());
        }
        out << "  grid sweep: " << points << " points (" << axes << ")\n";
        runs += points;
        if (sweep.contains("map") && sweep["map"].contains("transition")) {
            const json& map = sweep["map"];
            if (map["transition"].is_object()) {
                const std::string y = map["y"].get<std::string>();
                describe_bisection(map["transition"]["bisect"], y, sweep["grid"][y], "transition line: ");
            } else {
                out << "  transition line: read from " << map["transition"].get<std::string>() << "\n";
            }
        }
    }
    return runs;
}

}  // namespace

int dry_run_job(const JobOptions& options, PluginRegistry& registry) {
    if (cluster::rank() > 0) return kExitOk;  // rank 0 tells
    try {
        auto model = check_job(options, registry);
        const Workflow& workflow = model->workflow;
        std::cout << options.workflow.string() << ": valid; a dry run: nothing runs, nothing is written\n";
        long long runs = 0;
        const auto sets = variant_sets(workflow);
        for (const auto& [name, overrides] : sets) {
            if (sets.size() > 1) std::cout << "variant " << name << ":\n";
            const Workflow variant = sets.size() > 1 ? variant_workflow(workflow, overrides) : workflow;
            runs += describe_sweep(variant, std::cout);
        }
        std::cout << "at most " << runs << (runs == 1 ? " run" : " runs");
        if (sets.size() > 1) std::cout << " over " << sets.size() << " variants";
        std::cout << "\n";
        if (cluster::size() > 1)
            std::cout << "on " << cluster::size() << " MPI ranks x " << options.threads << " thread"
                      << (options.threads == 1 ? "" : "s") << ": " << cluster::size() * options.threads
                      << " points at a time, handed out one by one as ranks finish\n";
        return kExitOk;
    } catch (const InputError& error) {
        print_error(error);
        return kExitBadInput;
    }
}

int validate_job(const JobOptions& options, PluginRegistry& registry) {
    try {
        auto model = check_job(options, registry);
        std::cout << options.workflow.string() << ": valid\n";
        for (const auto& node : model->nodes)
            std::cout << "  " << (node.needed ? "run " : "skip") << "  " << node.spec.id << " (" << node.spec.plugin
                      << ")" << (node.needed ? "" : ": " + node.prune_reason) << "\n";
        return kExitOk;
    } catch (const InputError& error) {
        print_error(error);
        return kExitBadInput;
    }
}

int serve_job(const JobOptions& options, PluginRegistry& registry) {
    auto logger = make_logger("rank " + std::to_string(cluster::rank()), {}, "warn", true);
    install_exit_guard();
    const fs::path wisdom = wisdom_file();  // rank 0 saves it after the job
    if (!wisdom.empty()) numerics::import_wisdom(wisdom.string());
    cluster::serve_points(options.threads, [&](const json& task) {
        try {
            return point_json(run_point_task(task, registry, logger));
        } catch (...) {
            PointResult point;
            point.status = RunStatus::failed;
            point.message = "rank " + std::to_string(cluster::rank()) + ": " + exception_text(std::current_exception());
            return point_json(point);
        }
    });
    return kExitOk;
}

int run_job(const JobOptions& options, PluginRegistry& registry) {
    // the wisdom before the check builds the model (its plugins plan their transforms): the
    // plans of every point, on every rank, then come from the same file, so that they round
    // alike (docs/cluster.md)
    const fs::path wisdom = wisdom_file();
    const bool wisdom_read = !wisdom.empty() && numerics::import_wisdom(wisdom.string());
    std::unique_ptr<Model> model;
    try {
        // Everything is checked before anything is written.
        model = check_job(options, registry);
    } catch (const InputError& error) {
        print_error(error);
        return kExitBadInput;
    }
    fs::path out =
        options.out.empty() ? fs::path("runs") / (options.workflow.stem().string() + "-" + timestamp()) : options.out;
    // From here a signal or a plugin's exit() keeps the partial folder under a name that never
    // looks complete (RunFolder::abandon_live).
    install_exit_guard();
    install_interrupt_handlers();
    std::unique_ptr<RunFolder> folder;
    const std::string hash = workflow_hash(model->workflow);
    fs::path resumed;
    try {
        if (options.resume) resumed = folder_to_resume(out, hash);
        folder = std::make_unique<RunFolder>(out, options.force, resumed);
        write_json(folder->path() / RunFolder::kResumeFile,
                   {{"workflow_hash", hash},
                    {"workflow", fs::absolute(options.workflow).lexically_normal().string()},
                    {"resumed_from", resumed.empty() ? json(nullptr) : json(resumed.string())}});
    } catch (const InputError& error) {
        print_error(error);
        return kExitBadInput;
    }
    // the points of sweeps and variants: kept from the resumed folder where complete, handed to
    // the other MPI ranks too when there are several
    std::unique_ptr<cluster::PointPool> pool;
    if (cluster::size() > 1) pool = std::make_unique<cluster::PointPool>(options.threads, options.threads);
    struct PointScope {
        PointScope(cluster::PointPool* pool, bool resume) {
            point_pool = pool;
            reuse_points = resume;
        }
        ~PointScope() {
            point_pool = nullptr;
            reuse_points = false;
        }
    } point_scope(pool.get(), options.resume);
    struct RoleScope {
        RoleScope() { process_role = static_cast<int>(Role::running); }
        ~RoleScope() { process_role = static_cast<int>(Role::idle); }
    } role_scope;
    auto logger = make_logger("tribosim", folder->path() / "log.txt", options.quiet ? "warn" : options.log_level, true);
    if (wisdom_read) logger->debug("FFTW wisdom read from {}", wisdom.string());
    // A failed run (exit code 1) keeps what it wrote, renamed so that it never looks complete.
    auto keep_failed = [&](const std::string& reason) {
        try {
            logger->error("run failed; what it wrote is kept, marked incomplete");
            logger->flush();
            const fs::path kept = folder->keep_incomplete(reason);
            std::cerr << "error: run failed; what it wrote is kept in " << kept.string() << " (incomplete)"
                      << std::endl;
        } catch (const std::exception& error) {
            std::cerr << "error: the partial results could not be kept: " << error.what() << std::endl;
        }
    };
    struct ObserverScope {
        explicit ObserverScope(JobObserver* observer) { job_observer = observer; }
        ~ObserverScope() { job_observer = nullptr; }
    } observer_scope(options.observer);
    int code = kExitOk;
    std::string failure;
    try {
        const Workflow& workflow = model->workflow;
        log_workflow(options, out, *logger);
        if (!resumed.empty()) logger->info("resuming {}: its complete points are kept", resumed.string());
        if (pool) {
            logger->info("{} MPI ranks x {} thread{}: {} points at a time", cluster::size(), options.threads,
                         options.threads == 1 ? "" : "s", pool->slots());
            if (!workflow.sweep.is_object() && !workflow.variants.is_object())
                logger->warn("a single run (no sweep, no variants) runs on rank 0 alone; the other ranks wait");
        }
        if (workflow.sweep.is_object() && workflow.variants.is_object()) {
            write_json(folder->path() / "workflow.json", workflow.raw);
            code = run_variant_sweeps(workflow, folder->path(), options.threads, registry, logger);
            failure = "a point of a variant failed (see the log)";
        } else if (workflow.sweep.is_object()) {
            write_json(folder->path() / "workflow.json", workflow.raw);
            code = workflow.sweep.contains("bisect")
                       ? run_bisection(workflow, folder->path(), options.threads, registry, logger)
                       : run_grid_sweep(workflow, folder->path(), options.threads, registry, logger);
            failure = "a point failed (see the log)";
        } else if (workflow.variants.is_object()) {
            write_json(folder->path() / "workflow.json", workflow.raw);
            code = run_variants(workflow, folder->path(), options.threads, registry, logger);
            failure = "a variant failed (see variants.csv and the log)";
        } else {
            // a single run gives its threads to the FFTs; sweeps run points in parallel instead
            if (options.threads > 1) numerics::set_transform_threads(options.threads);
            RunResult result = execute(*model, folder->path(), logger, !options.quiet, "", options.observer);
            code = exit_code_of(result.status);
            failure = result.message;
            if (code == kExitOk)
                logger->info("done in {:.2f} s ({} increment{})", result.seconds, result.increments_done,
                             result.increments_done == 1 ? "" : "s");
        }
        logger->flush();
        if (code == kExitFailure) {
            keep_failed(failure);
            return code;
        }
        folder->commit();
        save_wisdom(wisdom);
        std::cout << "results: " << fs::absolute(out).lexically_normal().string() << std::endl;
        // the headline figures of a map or a diagram, where to look first
        for (const char* figure : {"figures/wear_map.svg", "figures/transition.svg"})
            if (fs::exists(out / figure))
                std::cout << "figure: " << (fs::absolute(out) / figure).lexically_normal().string() << std::endl;
    } catch (const InputError& error) {
        print_error(error);
        return kExitBadInput;
    } catch (...) {
        const std::string message = exception_text(std::current_exception());
        std::cerr << "error: " << message << std::endl;
        keep_failed(message);
        return kExitFailure;
    }
    return code;
}

}  // namespace tribosim::kernel
