// Requirements: the runner reports how a run ended as a status (text only in summary.json);
// an InputError raised inside a node's run() is bad input (status bad_input, exit code 2);
// a scene problem found by a plugin is reported at the scene key; coupled groups are steps
// of the order by their index; loop events reach observers; each node logs under its own
// name "node.<id>" into the run's log; workflow keys and plugin parameters share one value
// checker and its messages. (docs/workflows.md, docs/architecture.md)
#include <catch2/catch.hpp>
#include <filesystem>
#include <nlohmann/json.hpp>

#include <spdlog/sinks/ostream_sink.h>

#include "checker.hpp"
#include "cli.hpp"
#include "model.hpp"
#include "runner.hpp"

using namespace tribosim::testing;
using namespace tribosim::kernel;

namespace {

const std::string kWorkflows = TRIBOSIM_TEST_WORKFLOWS;
const std::string kPlugins = TRIBOSIM_TEST_PLUGIN_DIR;

const std::string kRefusingContact =
    "nodes.contact={\"plugin\": \"contact.test_input_error\", \"params\": {\"max_load\": 55}}";

struct CountingObserver final : RunObserver {
    std::vector<int> started, finished;
    std::vector<std::pair<int, int>> converged;  // group, iterations
    void increment_started(int increment, int) override { started.push_back(increment); }
    void increment_finished(int increment, int, const Store&) override { finished.push_back(increment); }
    void group_converged(int group, int iterations, double) override { converged.emplace_back(group, iterations); }
};

std::unique_ptr<Model> model_of(const std::string& file, const std::vector<Override>& overrides = {}) {
    PluginRegistry registry({kPlugins});
    return build_model(read_workflow(kWorkflows + "/" + file, overrides), registry);
}

}  // namespace

TEST_CASE("a run status is written as its name") {
    CHECK(to_string(RunStatus::ok) == "ok");
    CHECK(to_string(RunStatus::not_converged) == "not_converged");
    CHECK(to_string(RunStatus::bad_input) == "bad_input");
    CHECK(to_string(RunStatus::failed) == "failed");
}

TEST_CASE("an InputError in run() ends the run with status bad_input, exit code 2 and the node named") {
    std::string out = fresh_directory("bad_input_run") + "/run";
    CliResult result = run_tribosim("run " + shell_quote(kWorkflows + "/base.json") + " --quiet --set " +
                                        shell_quote(kRefusingContact) + " --out " + shell_quote(out),
                                    kPlugins);
    INFO(result.output);
    CHECK(result.exit_code == 2);
    CHECK_THAT(result.output, Catch::Contains("contact (contact.test_input_error): bad input: load"));
    json summary = json::parse(read_file(out + "/summary.json"));
    CHECK(summary["status"] == "bad_input");
    // loads 10, 20, ... N: the sixth increment (60 N) is refused, five are done
    CHECK(summary["scalars"]["contact.load"].get<double>() == Approx(50.0));

    PluginRegistry registry({kPlugins});
    auto model = build_model(read_workflow(kWorkflows + "/base.json", {parse_override(kRefusingContact)}), registry);
    Store store;
    RunResult direct = run_model(*model, store, {});
    CHECK(direct.status == RunStatus::bad_input);
    CHECK(direct.increments_done == 5);
    CHECK_THAT(direct.message, Catch::Contains("above what the surface can carry"));
}

TEST_CASE("a scene problem found by a plugin is reported at the scene key, not under the node") {
    CliResult result = run_tribosim("validate " + shell_quote(kWorkflows + "/base.json") + " --set " +
                                        shell_quote("nodes.contact={\"plugin\": \"contact.test_input_error\", "
                                                    "\"params\": {\"scene_problem\": true}}"),
                                    kPlugins);
    INFO(result.output);
    CHECK(result.exit_code == 2);
    CHECK_THAT(result.output, Catch::Contains("scene.bodies.upper.material: has no hardness"));
    CHECK_THAT(result.output, Catch::Contains("found by node 'contact'"));
    CHECK(result.output.find("nodes.contact.params.scene") == std::string::npos);
    CHECK(result.output.find("nodes.contact: scene") == std::string::npos);
}

TEST_CASE("a coupled group is one step of the order, named by its index") {
    auto model = model_of("coupled.json");
    REQUIRE(model->increment_steps.size() == 2);
    CHECK_FALSE(model->increment_steps[0].group);
    CHECK(model->increment_steps[0].nodes == std::vector<std::string>{"contact"});
    REQUIRE(model->increment_steps[1].group);
    CHECK(model->increment_steps[1].group->index == 0);
    CHECK(model->increment_steps[1].nodes == std::vector<std::string>{"friction", "thermal"});
}

TEST_CASE("observers are told of increments and converged coupled groups") {
    SECTION("increments") {
        auto model = model_of("base.json");
        CountingObserver observer;
        RunOptions options;
        options.observers = {&observer};
        Store store;
        RunResult result = run_model(*model, store, options);
        CHECK(result.status == RunStatus::ok);
        CHECK(observer.started == std::vector<int>{0, 1, 2, 3, 4, 5, 6, 7, 8, 9});
        CHECK(observer.finished == observer.started);
        CHECK(observer.converged.empty());
    }
    SECTION("a coupled group") {
        auto model = model_of("coupled.json");
        CountingObserver observer;
        RunOptions options;
        options.observers = {&observer};
        Store store;
        RunResult result = run_model(*model, store, options);
        CHECK(result.status == RunStatus::ok);
        REQUIRE(observer.converged.size() == 1);
        CHECK(observer.converged[0].first == 0);
        CHECK(observer.converged[0].second == result.group_stats[0].max_iterations_used);
    }
}

TEST_CASE("each node logs under its own name into the run's sinks") {
    std::ostringstream text;
    auto sink = std::make_shared<spdlog::sinks::ostream_sink_mt>(text);
    sink->set_pattern("[%n] %v");
    auto logger = std::make_shared<spdlog::logger>("tribosim", sink);
    logger->set_level(spdlog::level::debug);
    auto child = child_logger("node.contact", *logger);
    child->info("hello");
    CHECK_THAT(text.str(), Catch::Contains("[node.contact] hello"));

    std::string out = fresh_directory("named_loggers") + "/run";
    CliResult result = run_tribosim(
        "run " + shell_quote(kWorkflows + "/coupled.json") + " --quiet --out " + shell_quote(out), kPlugins);
    INFO(result.output);
    REQUIRE(result.exit_code == 0);
    std::string log = read_file(out + "/log.txt");
    CHECK_THAT(log, Catch::Contains("[workflow] [info] workflow "));
    CHECK_THAT(log, Catch::Contains("[registry] [debug] contact: contact.test_linear 1.0.0 from "));
}

TEST_CASE("workflow keys and plugin parameters are checked by one value checker, with one message") {
    Diagnostics diagnostics;
    const json loop = json::object({{"increments", 0}});
    ObjectChecker checker(loop, "loop", diagnostics, {"increments"});
    CHECK_FALSE(checker.integer("increments", true, 1, 1000000));
    CHECK_FALSE(check_integer(json(0), "nodes.x.params.n", {1, 1e9}, diagnostics));
    REQUIRE(diagnostics.list().size() == 2);
    CHECK(diagnostics.list()[0].where == "loop.increments");
    CHECK(diagnostics.list()[0].message == "value 0 is out of range: must be >= 1");
    CHECK(diagnostics.list()[1].message == diagnostics.list()[0].message);
    CHECK(check_number(json(2.5), "k", "Pa", {0, 1e9, true}, diagnostics) == 2.5);
    CHECK(check_integer(json(3.0), "n", {}, diagnostics) == 3);
    CHECK(diagnostics.list().size() == 2);

    CliResult key =
        run_tribosim("validate " + shell_quote(kWorkflows + "/base.json") + " --set loop.increments=0", kPlugins);
    CliResult parameter = run_tribosim(
        "validate " + shell_quote(kWorkflows + "/base.json") + " --set nodes.contact.params.fail_at_increment=-1",
        kPlugins);
    CHECK(key.exit_code == 2);
    CHECK(parameter.exit_code == 2);
    CHECK_THAT(key.output, Catch::Contains("loop.increments: value 0 is out of range: must be >= 1"));
    CHECK_THAT(parameter.output,
               Catch::Contains("nodes.contact.params.fail_at_increment: value -1 is out of range: must be >= 0"));
}
