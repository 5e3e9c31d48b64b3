// Requirement: the loader refuses every malformed plugin library with one clear message that
// names the file and what is wrong, before it calls anything of the plugin but its entry point;
// a plugin whose constructor or run() throws ends the run with exit code 1 and a message naming
// the node and the plugin. One deliberately broken library per path (tests/plugins/broken/).
// (docs/architecture.md, "The plugin loader")
#include <catch2/catch.hpp>
#include <filesystem>
#include <string>

#include "cli.hpp"
#include "plugin_registry.hpp"
#include "tribosim/abi.hpp"
#include "tribosim/errors.hpp"

using namespace tribosim::testing;
using tribosim::kernel::PluginRegistry;
namespace fs = std::filesystem;

namespace {

const std::string kBroken = TRIBOSIM_BROKEN_PLUGIN_DIR;
const std::string kPlugins = TRIBOSIM_TEST_PLUGIN_DIR;
const std::string kDuplicate = TRIBOSIM_DUPLICATE_PLUGIN_DIR;

// The message of the InputError that loading `name` from the broken folder raises.
std::string refusal(const std::string& name, std::vector<fs::path> directories = {kBroken}) {
    PluginRegistry registry(std::move(directories));
    try {
        registry.load(name);
    } catch (const tribosim::InputError& error) {
        return error.what();
    }
    FAIL("plugin " << name << " was loaded; it should have been refused");
    return "";
}

std::string file_of(const std::string& name) {
    return (fs::path(kBroken) / (name + ".so")).string();
}

std::string workflow(const std::string& name) {
    return shell_quote(std::string(TRIBOSIM_TEST_WORKFLOWS) + "/" + name);
}

}  // namespace

TEST_CASE("loader: a file that is no shared library is refused, naming the file") {
    std::string message = refusal("contact.test_not_a_library");
    CHECK_THAT(message, Catch::Contains("cannot open plugin library"));
    CHECK_THAT(message, Catch::Contains(file_of("contact.test_not_a_library")));
}

TEST_CASE("loader: a library without the entry point is no tribosim plugin") {
    std::string message = refusal("contact.test_no_entry_point");
    CHECK_THAT(message, Catch::Contains(file_of("contact.test_no_entry_point")));
    CHECK_THAT(message, Catch::Contains("is not a tribosim plugin"));
    CHECK_THAT(message, Catch::Contains("no entry point 'tribosim_plugin_info'"));
    CHECK_THAT(message, Catch::Contains("TRIBOSIM_PLUGIN"));
}

TEST_CASE("loader: an entry point that returns no PluginInfo is refused") {
    std::string message = refusal("contact.test_null_info");
    CHECK_THAT(message, Catch::Contains(file_of("contact.test_null_info")));
    CHECK_THAT(message, Catch::Contains("returned no PluginInfo"));
}

TEST_CASE("loader: a plugin of another ABI is refused with the file and both versions") {
    const std::string ours = "ABI version " + std::to_string(tribosim::kAbiVersion);
    SECTION("a version that never existed") {
        std::string message = refusal("contact.test_abi_mismatch");
        CHECK_THAT(message, Catch::Contains(file_of("contact.test_abi_mismatch")));
        CHECK_THAT(message, Catch::Contains("built for tribosim ABI version 1001,"));
        CHECK_THAT(message, Catch::Contains("this tribosim has " + ours));
        CHECK_THAT(message, Catch::Contains("rebuild the plugin"));
    }
    SECTION("the previous ABI, a plugin built before the contract changed") {
        std::string message = refusal("contact.test_old_abi");
        CHECK_THAT(message, Catch::Contains(file_of("contact.test_old_abi")));
        CHECK_THAT(message, Catch::Contains("built for tribosim ABI version " +
                                            std::to_string(tribosim::kAbiVersion - 1) + ","));
        CHECK_THAT(message, Catch::Contains("this tribosim has " + ours));
        CHECK_THAT(message, Catch::Contains("rebuild the plugin against this SDK"));
    }
}

TEST_CASE("loader: a PluginInfo of another size is refused before it is read") {
    std::string message = refusal("contact.test_info_size");
    CHECK_THAT(message, Catch::Contains(file_of("contact.test_info_size")));
    CHECK_THAT(message,
               Catch::Contains("PluginInfo of " + std::to_string(sizeof(tribosim::PluginInfo) + 8) + " bytes"));
    CHECK_THAT(message, Catch::Contains("expects " + std::to_string(sizeof(tribosim::PluginInfo))));
}

TEST_CASE("loader: a plugin whose declared name is not its file name is refused") {
    std::string message = refusal("contact.test_misnamed");
    CHECK_THAT(message, Catch::Contains(file_of("contact.test_misnamed")));
    CHECK_THAT(message, Catch::Contains("declares the name 'contact.test_other_name'"));
    CHECK_THAT(message, Catch::Contains("contact.test_other_name.so"));
}

TEST_CASE("loader: a plugin of an unknown kind is refused, listing the kinds") {
    std::string message = refusal("lubricant.test_unknown_kind");
    CHECK_THAT(message, Catch::Contains(file_of("lubricant.test_unknown_kind")));
    CHECK_THAT(message, Catch::Contains("unknown kind 'lubricant'"));
    CHECK_THAT(message, Catch::Contains("contact, stress"));
}

TEST_CASE("loader: a plugin whose name does not start with its kind is refused") {
    std::string message = refusal("friction.test_kind_prefix");
    CHECK_THAT(message, Catch::Contains(file_of("friction.test_kind_prefix")));
    CHECK_THAT(message, Catch::Contains("name 'friction.test_kind_prefix' must start with its kind 'contact.'"));
}

TEST_CASE("loader: the same plugin name in two directories is refused, naming both files") {
    std::string message = refusal("surface.test_constant", {kPlugins, kDuplicate});
    CHECK_THAT(message, Catch::Contains("plugin 'surface.test_constant' is provided twice"));
    CHECK_THAT(message, Catch::Contains((fs::path(kPlugins) / "surface.test_constant.so").string()));
    CHECK_THAT(message, Catch::Contains((fs::path(kDuplicate) / "surface.test_constant.so").string()));
}

TEST_CASE("loader: a well-formed plugin of the broken folder loads; a refused one is not cached") {
    PluginRegistry registry({kBroken});
    CHECK(registry.load("surface.test_throwing_run")->info->name == std::string("surface.test_throwing_run"));
    CHECK_THROWS_AS(registry.load("contact.test_abi_mismatch"), tribosim::InputError);
    CHECK_THROWS_AS(registry.load("contact.test_abi_mismatch"), tribosim::InputError);
}

TEST_CASE("kernel: a plugin whose factory makes another kind than it declares is refused (exit 2)") {
    CliResult result =
        run_tribosim("validate " + workflow("base.json") + " --set nodes.contact.plugin=contact.test_wrong_interface",
                     kPlugins + ":" + kBroken);
    INFO(result.output);
    CHECK(result.exit_code == 2);
    CHECK_THAT(result.output, Catch::Contains("nodes.contact"));
    CHECK_THAT(result.output, Catch::Contains(file_of("contact.test_wrong_interface")));
    CHECK_THAT(result.output, Catch::Contains("does not implement the 'contact' interface"));
}

TEST_CASE("kernel: a plugin whose constructor throws ends the run with exit 1, naming node and plugin") {
    std::string out = fresh_directory("throwing_constructor") + "/run";
    CliResult result = run_tribosim("run " + workflow("base.json") + " --quiet --out " + shell_quote(out) +
                                        " --set nodes.top.plugin=surface.test_throwing_constructor",
                                    kPlugins + ":" + kBroken);
    INFO(result.output);
    CHECK(result.exit_code == 1);
    CHECK_THAT(result.output, Catch::Contains("nodes.top"));
    CHECK_THAT(result.output, Catch::Contains("surface.test_throwing_constructor"));
    CHECK_THAT(result.output, Catch::Contains("could not be created"));
    CHECK_THAT(result.output, Catch::Contains("failing in the constructor on purpose"));
    CHECK_FALSE(fs::exists(out));
}

TEST_CASE("kernel: a plugin whose run() throws ends the run with exit 1, naming node and plugin") {
    std::string out = fresh_directory("throwing_run") + "/run";
    CliResult result = run_tribosim("run " + workflow("base.json") + " --quiet --out " + shell_quote(out) +
                                        " --set nodes.top.plugin=surface.test_throwing_run",
                                    kPlugins + ":" + kBroken);
    INFO(result.output);
    CHECK(result.exit_code == 1);
    CHECK_THAT(result.output, Catch::Contains("top (surface.test_throwing_run) failed"));
    CHECK_THAT(result.output, Catch::Contains("failing in run() on purpose"));
    CHECK_FALSE(fs::exists(out));
}
