// Requirement: every plugin README's parameter table is the one `tribosim plugins --markdown NAME`
// generates from the plugin's schema, so that schema and documentation cannot drift; every plugin
// folder is an installed plugin and every installed plugin has its folder. (docs/plugins.md)
#include <catch2/catch.hpp>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <set>
#include <string>

#include "cli.hpp"
#include "plugin_docs.hpp"

using namespace tribosim::testing;
namespace fs = std::filesystem;

namespace {

// The plugin folders of the source tree: plugins/<kind>/<name>/ with a CMakeLists.txt.
std::set<std::string> plugin_folders() {
    std::set<std::string> names;
    for (const auto& kind : fs::directory_iterator(fs::path(TRIBOSIM_SOURCE_DIR) / "plugins")) {
        if (!kind.is_directory()) continue;
        for (const auto& plugin : fs::directory_iterator(kind.path()))
            if (fs::exists(plugin.path() / "CMakeLists.txt"))
                names.insert(kind.path().filename().string() + "." + plugin.path().filename().string());
    }
    return names;
}

fs::path readme_of(const std::string& name) {
    auto dot = name.find('.');
    return fs::path(TRIBOSIM_SOURCE_DIR) / "plugins" / name.substr(0, dot) / name.substr(dot + 1) / "README.md";
}

// The text between the markers of the generated table, without the marker lines.
std::string generated_section(const std::string& readme, const std::string& name) {
    const std::string begin = std::string(tribosim::kernel::kReadmeTableBegin) + " " + name + "`";
    auto start = readme.find(begin);
    if (start == std::string::npos) return "(no line starting with '" + begin + "')";
    start = readme.find('\n', start);
    auto end = readme.find(tribosim::kernel::kReadmeTableEnd, start);
    if (start == std::string::npos || end == std::string::npos) return "(no end marker)";
    return readme.substr(start + 1, end - start - 1);
}

}  // namespace

TEST_CASE("every plugin folder is an installed plugin and every installed plugin has its folder") {
    CliResult listing = run_tribosim("plugins --json");  // the build tree's own plugins
    REQUIRE(listing.exit_code == 0);
    const nlohmann::json listed = nlohmann::json::parse(listing.output);
    std::set<std::string> installed;
    for (const auto& plugin : listed["plugins"]) installed.insert(plugin["name"].get<std::string>());
    const std::set<std::string> folders = plugin_folders();
    CHECK(folders.size() >= 20);
    CHECK(installed == folders);
}

TEST_CASE("every plugin README's parameter table equals the one generated from its schema") {
    for (const auto& name : plugin_folders()) {
        SECTION(name) {
            CliResult table = run_tribosim("plugins --markdown " + shell_quote(name));
            REQUIRE(table.exit_code == 0);
            INFO(readme_of(name).string() << " should hold, between its markers:\n" << table.output);
            CHECK(generated_section(read_file(readme_of(name).string()), name) == table.output);
        }
    }
}
