// Requirement: no run ends unclean. A plugin exception of any type is an error naming the plugin
// and the phase; a plugin that crashes or calls exit() fails its own sweep point only (points run
// in child processes) and is named with the signal; a single run that crashes, is ended by a
// plugin's exit(), fails (exit code 1), or is interrupted (SIGINT 130, SIGTERM 143) keeps what it
// wrote as <out>.failed-<pid> / <out>.interrupted-<pid> with a file INCOMPLETE, never at <out>;
// a second run to the same --out is refused while the first runs; `tribosim plugins` names the
// libraries that crash or throw instead of failing; in a bisection a point that did not
// converge is undetermined unless sweep.bisect.not_converged is "failed".
// (docs/workflows.md "Exit codes, failed and killed runs", docs/architecture.md "Isolation")
#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>
#include <catch2/catch.hpp>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <string>
#include <thread>
#include <vector>

#include "cli.hpp"

extern char** environ;

using namespace tribosim::testing;
namespace fs = std::filesystem;

namespace {

const std::string kPlugins = std::string(TRIBOSIM_TEST_PLUGIN_DIR) + ":" + TRIBOSIM_FAULTY_PLUGIN_DIR;

std::string workflow(const std::string& name) {
    return std::string(TRIBOSIM_TEST_WORKFLOWS) + "/" + name;
}

// The folders next to `out` whose name starts with "<name of out>.<what>-".
std::vector<fs::path> kept(const fs::path& out, const std::string& what) {
    std::vector<fs::path> found;
    for (const auto& entry : fs::directory_iterator(out.parent_path()))
        if (entry.path().filename().string().rfind(out.filename().string() + "." + what + "-", 0) == 0)
            found.push_back(entry.path());
    return found;
}

// Hidden leftovers (".<name>.partial-*", ".<name>.lock") next to `out`.
int hidden_leftovers(const fs::path& out) {
    int count = 0;
    for (const auto& entry : fs::directory_iterator(out.parent_path()))
        if (entry.path().filename().string().rfind("." + out.filename().string() + ".", 0) == 0) ++count;
    return count;
}

std::string run_base(const std::string& out, const std::string& extra) {
    return "run " + shell_quote(workflow("base.json")) + " --quiet --out " + shell_quote(out) + " " + extra;
}

// tribosim started in the background (its output to a file), for the signal and lock cases.
struct Background {
    pid_t pid = -1;
    explicit Background(const std::vector<std::string>& arguments, const std::string& log) {
        std::vector<std::string> words{TRIBOSIM_EXECUTABLE};
        words.insert(words.end(), arguments.begin(), arguments.end());
        std::vector<char*> argv;
        for (auto& word : words) argv.push_back(word.data());
        argv.push_back(nullptr);
        std::vector<std::string> environment{"TRIBOSIM_PLUGIN_PATH=" + kPlugins};
        for (char** e = environ; *e; ++e)
            if (std::string(*e).rfind("TRIBOSIM_PLUGIN_PATH=", 0) != 0) environment.emplace_back(*e);
        std::vector<char*> envp;
        for (auto& entry : environment) envp.push_back(entry.data());
        envp.push_back(nullptr);
        posix_spawn_file_actions_t actions;
        posix_spawn_file_actions_init(&actions);
        posix_spawn_file_actions_addopen(&actions, 1, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
        posix_spawn_file_actions_adddup2(&actions, 1, 2);
        REQUIRE(posix_spawn(&pid, argv[0], &actions, nullptr, argv.data(), envp.data()) == 0);
        posix_spawn_file_actions_destroy(&actions);
    }
    // exit status (or 128 + signal)
    int wait() {
        int status = 0;
        waitpid(pid, &status, 0);
        return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    }
};

// Waits (up to 20 s) until `file` exists: the run has its folder and its lock.
bool appears(const fs::path& file) {
    for (int i = 0; i < 2000; ++i) {
        if (fs::exists(file)) return true;
        std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    return false;
}

}  // namespace

TEST_CASE(
    "plugin faults: `throw 42` from the constructor, configure() or run() is a clean error naming plugin and "
    "phase") {
    const std::string dir = fresh_directory("fault_throw_int");
    struct Case {
        std::string plugin, phase;
        int exit_code;
    };
    // a plugin that cannot be made or run is a fault (1); configure() refusing is bad input (2)
    for (const Case& c : {Case{"surface.test_throw_int_constructor", "could not be created", 1},
                          Case{"surface.test_throw_int_configure", "failed in configure", 2},
                          Case{"surface.test_throw_int_run", "failed in run()", 1},
                          Case{"surface.test_schema_throws", "failed in schema()", 1}}) {
        const std::string out = dir + "/" + c.plugin;
        CliResult result = run_tribosim(run_base(out, "--set nodes.top.plugin=" + c.plugin), kPlugins);
        INFO(c.plugin << ": " << result.output);
        CHECK(result.exit_code == c.exit_code);
        CHECK_THAT(result.output, Catch::Contains(c.plugin));
        CHECK_THAT(result.output, Catch::Contains(c.phase));
        CHECK_FALSE(fs::exists(out));
        CHECK_THAT(result.output, !Catch::Contains("terminate"));
    }
}

TEST_CASE("a failed run keeps its partial record as <out>.failed-<pid>: log, summary with status failed, INCOMPLETE") {
    const fs::path out = fresh_directory("failed_keeps") + "/run";
    CliResult result = run_tribosim(run_base(out, "--set nodes.top.plugin=surface.test_throw_int_run"), kPlugins);
    INFO(result.output);
    CHECK(result.exit_code == 1);
    CHECK_FALSE(fs::exists(out));
    auto folders = kept(out, "failed");
    REQUIRE(folders.size() == 1);
    CHECK_THAT(result.output, Catch::Contains(folders[0].string()));
    CHECK_THAT(read_file((folders[0] / "INCOMPLETE").string()), Catch::Contains("surface.test_throw_int_run"));
    CHECK_THAT(read_file((folders[0] / "summary.json").string()), Catch::Contains("\"failed\""));
    CHECK_THAT(read_file((folders[0] / "log.txt").string()), Catch::Contains("failed in run()"));
    CHECK(fs::exists(folders[0] / "series.csv"));
    CHECK(hidden_leftovers(out) == 0);
}

TEST_CASE("a single run whose plugin segfaults or calls exit(0) ends with a failure naming it, never exit 0") {
    const std::string dir = fresh_directory("fault_single");
    for (const std::string plugin : {"surface.test_segfault_run", "surface.test_exit_run"}) {
        const fs::path out = dir + "/" + plugin;
        CliResult result = run_tribosim(run_base(out, "--set nodes.top.plugin=" + plugin), kPlugins);
        INFO(result.output);
        CHECK(result.exit_code != 0);
        CHECK_THAT(result.output, Catch::Contains("node 'top' (" + plugin + ") in run()"));
        CHECK_THAT(result.output, Catch::Contains(plugin == "surface.test_exit_run" ? "ended by exit()" : "signal 11"));
        CHECK_FALSE(fs::exists(out));
        auto folders = kept(out, "failed");
        REQUIRE(folders.size() == 1);
        CHECK(fs::exists(folders[0] / "INCOMPLETE"));
        CHECK(hidden_leftovers(out) == 0);
    }
    CHECK(run_tribosim(run_base(dir + "/exit", "--set nodes.top.plugin=surface.test_exit_run"), kPlugins).exit_code ==
          1);
}

TEST_CASE("a sweep point whose plugin segfaults or exits fails alone; the other points keep their results") {
    const std::string dir = fresh_directory("fault_sweep");
    for (const std::string plugin : {"surface.test_segfault_run", "surface.test_exit_run"}) {
        const fs::path out = dir + "/" + plugin;
        // heights 0, 1, 2 um; the fault fires from 1.5 um on: point 2 only
        CliResult result =
            run_tribosim(run_base(out, "--threads 2 --set nodes.top.plugin=" + plugin +
                                           " --set nodes.top.params.trigger=1.5e-6"
                                           " --set 'sweep={\"grid\": {\"nodes.top.params.height\": [0, 1e-6, 2e-6]}}'"),
                         kPlugins);
        INFO(result.output);
        CHECK(result.exit_code == 1);
        CHECK_THAT(result.output, Catch::Contains("point_0002"));
        CHECK_THAT(result.output, Catch::Contains(plugin));
        if (plugin == "surface.test_segfault_run") CHECK_THAT(result.output, Catch::Contains("signal 11"));
        auto folders = kept(out, "failed");
        REQUIRE(folders.size() == 1);
        auto rows = read_csv_rows((folders[0] / "sweep.csv").string());
        REQUIRE(rows.size() == 3);
        // the good points: the test contact's mean pressure, load / area = 100 N / 1 mm^2
        for (int point : {0, 1}) CHECK(rows[point]["contact.mean_pressure"] == Approx(1e8).epsilon(1e-12));
        CHECK(rows[2].count("contact.mean_pressure") == 0);
        const std::string table = read_file((folders[0] / "sweep.csv").string());
        CHECK_THAT(table, Catch::Contains("0,ok,"));
        CHECK_THAT(table, Catch::Contains("2e-06,failed,"));
    }
}

TEST_CASE("a variant whose plugin calls exit(0) fails alone, named; base and the other variant are ok") {
    const fs::path out = fresh_directory("fault_variants") + "/run";
    CliResult result =
        run_tribosim(run_base(out,
                              "--set 'variants={\"bad\": {\"nodes.top.plugin\": \"surface.test_exit_run\"}, "
                              "\"good\": {\"parameters.load\": 50}}'"),
                     kPlugins);
    INFO(result.output);
    CHECK(result.exit_code == 1);
    CHECK_THAT(result.output, Catch::Contains("ended its process with exit() while running node 'top' "
                                              "(surface.test_exit_run) in run()"));
    auto folders = kept(out, "failed");
    REQUIRE(folders.size() == 1);
    const std::string table = read_file((folders[0] / "variants.csv").string());
    CHECK_THAT(table, Catch::Contains("base,ok,"));
    CHECK_THAT(table, Catch::Contains("good,ok,"));
    CHECK_THAT(table, Catch::Contains("bad,failed,"));
}

TEST_CASE("plugins: a library that crashes when opened and a schema() that throws are named; the rest is listed") {
    CliResult text = run_tribosim("plugins", kPlugins);
    INFO(text.output);
    CHECK(text.exit_code == 2);
    CHECK_THAT(text.output, Catch::Contains("surface.test_crash_on_load"));
    CHECK_THAT(text.output, Catch::Contains("crashed with signal 11"));
    CHECK_THAT(text.output, Catch::Contains("surface.test_schema_throws"));
    CHECK_THAT(text.output, Catch::Contains("failed in schema()"));
    CHECK_THAT(text.output, Catch::Contains("surface.test_constant 1.0.0"));

    CliResult listing = run_tribosim("plugins --json 2>/dev/null", kPlugins);
    auto begin = listing.output.find('{');
    REQUIRE(begin != std::string::npos);
    const std::string json_text = listing.output.substr(begin);
    CHECK_THAT(json_text, Catch::Contains("\"surface.test_segfault_run\""));  // loads; crashes only in run()
    CHECK_THAT(json_text, Catch::Contains("\"problems\""));
    CHECK_THAT(json_text, Catch::Contains("surface.test_crash_on_load"));
    CHECK_THAT(json_text, !Catch::Contains("\"name\": \"surface.test_schema_throws\""));
}

TEST_CASE("SIGTERM and SIGINT during a run: exit 143 / 130, the partial folder kept as <out>.interrupted-<pid>") {
    const std::string dir = fresh_directory("interrupted");
    for (int signal_number : {SIGTERM, SIGINT}) {
        const fs::path out = dir + "/run" + std::to_string(signal_number);
        const fs::path lock = out.parent_path() / ("." + out.filename().string() + ".lock");
        Background run({"run", workflow("base.json"), "--quiet", "--out", out.string(), "--set",
                        "nodes.top.plugin=surface.test_slow", "--set", "nodes.top.params.sleep=30"},
                       dir + "/log" + std::to_string(signal_number));
        REQUIRE(appears(lock));
        std::this_thread::sleep_for(std::chrono::milliseconds(200));  // inside run() of the slow node
        ::kill(run.pid, signal_number);
        CHECK(run.wait() == 128 + signal_number);
        const std::string log = read_file(dir + "/log" + std::to_string(signal_number));
        INFO(log);
        CHECK_THAT(log, Catch::Contains(signal_number == SIGTERM ? "terminated by SIGTERM" : "interrupted by SIGINT"));
        CHECK_FALSE(fs::exists(out));
        auto folders = kept(out, "interrupted");
        REQUIRE(folders.size() == 1);
        CHECK_THAT(read_file((folders[0] / "INCOMPLETE").string()), Catch::Contains("SIG"));
        CHECK(fs::exists(folders[0] / "log.txt"));
        CHECK(hidden_leftovers(out) == 0);  // no .partial folder, no lock
    }
}

TEST_CASE("SIGTERM during a sweep kills the points' processes and keeps the partial sweep") {
    const std::string dir = fresh_directory("interrupted_sweep");
    const fs::path out = dir + "/run";
    Background run({"run", workflow("base.json"), "--quiet", "--threads", "2", "--out", out.string(), "--set",
                    "nodes.top.plugin=surface.test_slow", "--set", "nodes.top.params.sleep=30", "--set",
                    R"(sweep={"grid": {"parameters.load": [10, 20, 30]}})"},
                   dir + "/log");
    REQUIRE(appears(out.parent_path() / ".run.lock"));
    std::this_thread::sleep_for(std::chrono::milliseconds(300));
    const auto start = std::chrono::steady_clock::now();
    ::kill(run.pid, SIGTERM);
    CHECK(run.wait() == 143);
    CHECK(std::chrono::steady_clock::now() - start < std::chrono::seconds(10));  // the sleeping points were killed
    CHECK_FALSE(fs::exists(out));
    CHECK(kept(out, "interrupted").size() == 1);
    CHECK(hidden_leftovers(out) == 0);
}

TEST_CASE("two runs to the same --out: the second is refused (exit 2) while the first runs; the first completes") {
    const std::string dir = fresh_directory("concurrent");
    const fs::path out = dir + "/run";
    Background first({"run", workflow("base.json"), "--quiet", "--out", out.string(), "--set",
                      "nodes.top.plugin=surface.test_slow", "--set", "nodes.top.params.sleep=1.5"},
                     dir + "/log");
    REQUIRE(appears(out.parent_path() / ".run.lock"));
    for (const std::string force : {"", "--force"}) {
        CliResult second = run_tribosim(run_base(out.string(), force), kPlugins);
        INFO(second.output);
        CHECK(second.exit_code == 2);
        CHECK_THAT(second.output, Catch::Contains("another tribosim run (pid " + std::to_string(first.pid) + ")"));
    }
    CHECK(first.wait() == 0);
    CHECK(fs::exists(out / "summary.json"));
    CHECK_THAT(read_file((out / "summary.json").string()), Catch::Contains("\"ok\""));
    CHECK(hidden_leftovers(out) == 0);
    // once the first has finished, a forced run replaces it as before
    CHECK(run_tribosim(run_base(out.string(), "--force"), kPlugins).exit_code == 0);
}

TEST_CASE("bisection: a point that did not converge is undetermined (default) or failed (not_converged: failed)") {
    // tests/workflows/bisect_not_converged.json: the coupled group contracts by r(x) = 0.001 a(x),
    // a(x) = 2000 - 8000 (x - 0.5)^2; 60 iterations reach the tolerance 1e-10 only where r^59 <~ 1e-10.
    const std::string dir = fresh_directory("bisect_not_converged");
    CliResult undetermined = run_tribosim(
        "run " + shell_quote(workflow("bisect_not_converged.json")) + " --quiet --out " + shell_quote(dir + "/u"),
        kPlugins);
    INFO(undetermined.output);
    CHECK(undetermined.exit_code == 3);  // not converged points remain: reported as such
    CHECK_THAT(undetermined.output, Catch::Contains("counted as undetermined"));
    const std::string table = read_file(dir + "/u/transition.csv");
    INFO(table);
    CHECK_THAT(table, Catch::StartsWith("over,transition,parameters.x_low,parameters.x_high,bracketed,undetermined,"
                                        "not_converged,"));
    // ends determined (passed at 0, failed at 1), the middle 0.5 undetermined: the halving stops there
    CHECK_THAT(table, Catch::Contains(",0.5,0,1,wider,0.5,undetermined,3,"));
    const std::string evaluations = read_file(dir + "/u/evaluations.csv");
    CHECK_THAT(evaluations, Catch::Contains(",0.5,not_converged,0,undetermined,"));
    CHECK_THAT(evaluations, !Catch::Contains("not_converged,0,passed"));

    CliResult failed =
        run_tribosim("run " + shell_quote(workflow("bisect_not_converged.json")) +
                         " --quiet --set sweep.bisect.not_converged=failed --out " + shell_quote(dir + "/f"),
                     kPlugins);
    INFO(failed.output);
    CHECK(failed.exit_code == 0);
    auto rows = read_csv_rows(dir + "/f/transition.csv");
    REQUIRE(rows.size() == 1);
    // The transition found is the edge of convergence, not the criterion's 0.7: where the
    // contraction r = 0.001 a(x) satisfies r^59 = 1e-10 (the first change is of order one).
    const double r = std::pow(1e-10, 1.0 / 59.0);
    const double edge = 0.5 - std::sqrt((2000.0 - 1000.0 * r) / 8000.0);
    CHECK(rows[0]["parameters.x_low"] < rows[0]["parameters.x_high"]);
    CHECK(rows[0]["parameters.x_high"] - rows[0]["parameters.x_low"] <= 0.01 * (1 + 1e-9));
    CHECK(rows[0]["transition"] == Approx(edge).margin(0.01));
    CHECK_THAT(read_file(dir + "/f/transition.csv"), Catch::Contains(",yes,,failed,"));
    CHECK_THAT(read_file(dir + "/f/log.txt"), Catch::Contains("counts as failed (sweep.bisect.not_converged)"));

    CliResult bad = run_tribosim(
        "validate " + shell_quote(workflow("bisect_not_converged.json")) + " --set sweep.bisect.not_converged=maybe",
        kPlugins);
    CHECK(bad.exit_code == 2);
    CHECK_THAT(bad.output, Catch::Contains("sweep.bisect.not_converged"));
}

TEST_CASE("bisection: an `until` scalar that no point produces is bad input naming sweep.bisect.until") {
    const fs::path out = fresh_directory("bisect_until_typo") + "/run";
    CliResult result =
        run_tribosim(run_base(out.string(),
                              "--set 'sweep={\"bisect\": {\"path\": \"parameters.load\", \"low\": 10, \"high\": 400, "
                              "\"resolution\": 10, \"until\": \"limit.faild\"}}'"),
                     kPlugins);
    INFO(result.output);
    CHECK(result.exit_code == 2);
    // refused before any point runs (the reader knows every criterion writes `failed`)
    CHECK_THAT(result.output, Catch::Contains("sweep.bisect.until: 'limit.faild'"));
    CHECK_THAT(result.output, Catch::Contains("limit.failed"));  // what the node does give
    CHECK(!fs::exists(out));
}
