// Hostile input through the command line: broken and adversarial workflows and surface files
// (as data in workflow_cases.json and surface_cases.json: exit code, fragments the output
// contains, and optionally fragments it must not contain) and the cases too big to keep as
// files (generated here). Each must end with its exit code and a message naming the file and
// key, never a crash, a hang, or an allocation of the size the input declares; each within
// kCaseSeconds. The limits are those of docs/workflows.md, "Limits".
#include <sys/stat.h>

#include <catch2/catch.hpp>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "cli.hpp"

using namespace tribosim::testing;
using json = nlohmann::json;
namespace fs = std::filesystem;

namespace {

const std::string kHostile = TRIBOSIM_HOSTILE_DIR;
const std::string kPlugins = TRIBOSIM_TEST_PLUGIN_DIR;
// Well under a second each on an idle machine; the bound leaves room for a loaded one and
// still catches a parse quadratic in the input (200 000 keys took minutes).
constexpr double kCaseSeconds = 3.0;

struct Timed {
    CliResult result;
    double seconds;
};

Timed timed_run(const std::string& arguments) {
    const auto start = std::chrono::steady_clock::now();
    CliResult result = run_tribosim(arguments, kPlugins);
    return {result, std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count()};
}

void write_text_file(const std::string& path, const std::string& text) {
    std::ofstream out(path, std::ios::binary);
    out << text;
}

// The base workflow with `marker` replaced by `replacement`.
std::string base_with(const std::string& marker, const std::string& replacement) {
    std::string text = read_file(kHostile + "/../workflows/base.json");  // as written, one key a line
    auto at = text.find(marker);
    REQUIRE(at != std::string::npos);
    return text.replace(at, marker.size(), replacement);
}

// Exit code 2, every fragment in the output, no crash, in time.
void check_refused(const Timed& run, const std::vector<std::string>& fragments, int exit_code = 2) {
    INFO(run.result.output.substr(0, 2000));
    CHECK(run.result.exit_code == exit_code);
    for (const auto& fragment : fragments) CHECK_THAT(run.result.output, Catch::Contains(fragment));
    CHECK(run.result.output.find("Segmentation") == std::string::npos);
    CHECK(run.result.output.find("bad_alloc") == std::string::npos);
    CHECK(run.seconds < kCaseSeconds);
}

void run_case_file(const std::string& file, std::size_t minimum_cases) {
    json cases = json::parse(read_file(kHostile + "/" + file));
    REQUIRE(cases.size() >= minimum_cases);
    for (const auto& item : cases) {
        SECTION(item["name"].get<std::string>()) {
            const std::string command = item.value("command", "validate");
            std::string args = command + " " + shell_quote(kHostile + "/" + item["workflow"].get<std::string>());
            for (const auto& set : item.value("set", json::array()))
                args += " --set " + shell_quote(set.get<std::string>());
            if (command == "run") args += " --quiet --out " + shell_quote(fresh_directory("hostile") + "/run");
            std::vector<std::string> fragments;
            for (const auto& fragment : item["contains"]) fragments.push_back(fragment.get<std::string>());
            const Timed run = timed_run(args);
            check_refused(run, fragments, item["exit"].get<int>());
            for (const auto& fragment : item.value("absent", json::array())) {
                INFO(run.result.output);
                CHECK(run.result.output.find(fragment.get<std::string>()) == std::string::npos);
            }
        }
    }
}

}  // namespace

TEST_CASE("broken workflows fail with their exit code and a message naming file and key") {
    run_case_file("workflow_cases.json", 40);
}

TEST_CASE("broken surface files fail with their exit code and a message naming the file") {
    run_case_file("surface_cases.json", 20);
}

TEST_CASE("nesting 10^5 deep is refused before anything recurses") {
    const std::string dir = fresh_directory("hostile_deep");
    const std::size_t depth = 100000;
    const std::string arrays = std::string(depth, '[') + std::string(depth, ']');
    std::string objects;
    for (std::size_t i = 0; i < depth; ++i) objects += "{\"a\": ";
    objects += "1" + std::string(depth, '}');
    write_text_file(dir + "/parameter.json", base_with("\"points\": 8}", "\"points\": 8, \"deep\": " + arrays + "}"));
    write_text_file(dir + "/unknown.json", base_with("\"outputs\":", "\"extra\": " + objects + ", \"outputs\":"));
    for (const std::string command : {"validate", "graph", "run"}) {
        CAPTURE(command);
        check_refused(timed_run(command + " " + shell_quote(dir + "/parameter.json")),
                      {"parameter.json", "nested deeper than 64", "at 'parameters.deep.0.0"});
        check_refused(timed_run(command + " " + shell_quote(dir + "/unknown.json")),
                      {"unknown.json", "nested deeper than 64", "at 'extra.a.a"});
    }
    // the same through --set (50 000 deep: one argument is at most 128 kB)
    check_refused(timed_run("validate " + shell_quote(kHostile + "/workflows/base.json") + " --set " +
                            shell_quote("parameters.load=" + std::string(50000, '[') + std::string(50000, ']'))),
                  {"--set parameters.load", "nested deeper than 64"});
}

TEST_CASE("expressions nested or chained past the bound are refused, not recursed into") {
    const std::string dir = fresh_directory("hostile_expressions");
    auto threshold = [&](const std::string& expression) {
        write_text_file(dir + "/expression.json", base_with("\"= 150 / 1e-6\"", "\"" + expression + "\""));
        return timed_run("validate " + shell_quote(dir + "/expression.json"));
    };
    check_refused(threshold("= " + std::string(100000, '(') + "1" + std::string(100000, ')')),
                  {"nodes.limit.params.threshold", "expression of 200002 characters: at most 1000"});
    std::string minus_chain = "= ", power_chain = "= 2";
    for (int i = 0; i < 300; ++i) minus_chain += "-";
    minus_chain += "1";
    for (int i = 0; i < 250; ++i) power_chain += "^1";
    check_refused(threshold(minus_chain), {"nodes.limit.params.threshold", "nested deeper than 200"});
    check_refused(threshold(power_chain), {"nodes.limit.params.threshold", "nested deeper than 200"});
    // within the bound the same shapes evaluate: 60 parentheses, 100 signs (an even count)
    std::string fine = "= " + std::string(60, '(') + "150 / 1e-6" + std::string(60, ')') + " * ";
    for (int i = 0; i < 100; ++i) fine += "-";
    fine += "1";
    const Timed valid = threshold(fine);
    INFO(valid.result.output);
    CHECK(valid.result.exit_code == 0);
}

TEST_CASE("names of 30 000 characters are refused without std::regex") {
    const std::string dir = fresh_directory("hostile_names");
    const std::string name(30000, 'a');
    write_text_file(dir + "/node.json", base_with("\"wear\": {\"plugin\"", "\"" + name + "\": {\"plugin\""));
    write_text_file(dir + "/body.json", base_with("\"upper\": {\"material\"", "\"" + name + "\": {\"material\""));
    write_text_file(dir + "/parameter.json", base_with("\"points\": 8}", "\"points\": 8, \"" + name + "\": 1}"));
    for (const char* file : {"node.json", "body.json", "parameter.json"}) {
        CAPTURE(file);
        check_refused(timed_run("validate " + shell_quote(dir + "/" + file)), {file, "a key of 30000 characters"});
    }
    // the NAME of new-plugin is no JSON key: checked by hand against [a-z][a-z0-9_]*, 64 characters
    check_refused(timed_run("new-plugin surface " + name + " --dir " + shell_quote(dir + "/plugin")),
                  {"new-plugin", "at most 64 characters"});
    CHECK_FALSE(fs::exists(dir + "/plugin"));
    check_refused(timed_run("new-plugin surface Bad-Name --dir " + shell_quote(dir + "/plugin")),
                  {"new-plugin", "NAME must match"});
}

TEST_CASE("an object of 200 000 keys and a file over 4 MiB are refused in time") {
    const std::string dir = fresh_directory("hostile_size");
    std::string keys = "{";
    for (int i = 0; i < 200000; ++i) keys += (i ? ", \"k" : "\"k") + std::to_string(i) + "\": 1";
    keys += "}";
    write_text_file(dir + "/keys.json", base_with("\"outputs\":", "\"extra\": " + keys + ", \"outputs\":"));
    check_refused(timed_run("validate " + shell_quote(dir + "/keys.json")),
                  {"keys.json", "an object of more than 1000 keys", "at 'extra'"});
    std::string big = "[";
    while (big.size() < (5u << 20)) big += "0.125, ";
    big += "0]";
    write_text_file(dir + "/big.json", base_with("\"points\": 8}", "\"points\": 8, \"list\": " + big + "}"));
    check_refused(timed_run("validate " + shell_quote(dir + "/big.json")), {"big.json", "at most 4194304 bytes"});
}

TEST_CASE("a workflow that is a FIFO, a device or a directory is refused without reading it") {
    const std::string dir = fresh_directory("hostile_special");
    const std::string fifo = dir + "/workflow.json";
    REQUIRE(mkfifo(fifo.c_str(), 0600) == 0);  // opening it would block until a writer comes
    check_refused(timed_run("validate " + shell_quote(fifo)), {"workflow.json", "is a FIFO"});
    check_refused(timed_run("run " + shell_quote(fifo) + " --quiet --out " + shell_quote(dir + "/run")), {"is a FIFO"});
    for (const char* device : {"/dev/zero", "/dev/urandom"}) {
        CAPTURE(device);
        check_refused(timed_run(std::string("validate ") + device), {device, "not a regular file"});
    }
    check_refused(timed_run("validate " + shell_quote(dir)), {"is a directory"});
    check_refused(timed_run("validate " + shell_quote(dir + "/absent.json")), {"absent.json", "no such file"});
    // as a surface file: the kernel checks file parameters the same way
    const std::string surface = kHostile + "/surface_workflow.json";
    check_refused(
        timed_run("validate " + shell_quote(surface) + " --set " + shell_quote("nodes.top.params.file=" + fifo)),
        {"nodes.top.params.file", "not a regular file"});
    check_refused(timed_run("validate " + shell_quote(surface) + " --set nodes.top.params.file=/dev/zero"),
                  {"nodes.top.params.file", "not a regular file"});
}

TEST_CASE("a FIFO or a device as the FFTW wisdom file is neither read nor replaced") {
    const std::string dir = fresh_directory("hostile_wisdom");
    const std::string fifo = dir + "/wisdom";
    REQUIRE(mkfifo(fifo.c_str(), 0600) == 0);  // reading it would block until a writer comes
    const char* previous = std::getenv("TRIBOSIM_FFTW_WISDOM");
    const std::string saved = previous != nullptr ? previous : "";
    const std::string workflow = kHostile + "/surface_workflow.json";
    for (const std::string& path : {fifo, std::string("/dev/zero")}) {
        CAPTURE(path);
        setenv("TRIBOSIM_FFTW_WISDOM", path.c_str(), 1);
        const std::string out = dir + "/run" + std::to_string(path.size());
        const Timed run = timed_run("run " + shell_quote(workflow) + " --quiet --out " + shell_quote(out));
        INFO(run.result.output);
        CHECK(run.result.exit_code == 0);
        CHECK(run.seconds < 60.0);
        CHECK(std::filesystem::exists(out + "/summary.json"));
    }
    if (previous != nullptr)
        setenv("TRIBOSIM_FFTW_WISDOM", saved.c_str(), 1);
    else
        unsetenv("TRIBOSIM_FFTW_WISDOM");
    CHECK(std::filesystem::is_fifo(fifo));  // still the FIFO, not replaced by a file
}

TEST_CASE("a 138 kB x-y-z file of scattered points is refused before its grid is allocated") {
    // 6 000 points on distinct x and y: the grid inferred from the coordinates would have
    // 3.6e7 cells (0.4 GB with its bookkeeping); the reader compares counts first
    const std::string dir = fresh_directory("hostile_xyz");
    std::string text;
    for (int k = 0; k < 6000; ++k) text += std::to_string(k) + " " + std::to_string((k * 4099) % 6000) + " 0.5\n";
    REQUIRE(text.size() > 60000);
    write_text_file(dir + "/scattered.xyz", text);
    check_refused(timed_run("validate " + shell_quote(kHostile + "/surface_workflow.json") + " --set " +
                            shell_quote("nodes.top.params.file=" + dir + "/scattered.xyz") +
                            " --set nodes.top.params.pixel_size=[] --set nodes.top.params.lateral_unit=1.25e-4"),
                  {"scattered.xyz", "grid points are missing", "6000 points for a 6000 x 6000 grid"});
}

TEST_CASE("bench options that are not numbers are bad input") {
    check_refused(timed_run("bench contact --size abc"), {"--size", "'abc' is not an integer"});
    check_refused(timed_run("bench contact --size 12abc"), {"--size", "'12abc' is not an integer"});
    check_refused(timed_run("bench contact --size 99999999999999999999"), {"--size", "is not an integer"});
    check_refused(timed_run("bench contact stray"), {"unexpected argument 'stray'"});
}
