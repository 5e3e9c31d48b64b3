#include "scaffold.hpp"

#include <filesystem>
#include <iostream>
#include <map>

#include "json_util.hpp"
#include "output.hpp"
#include "tribosim/errors.hpp"
#include "tribosim/kinds.hpp"

namespace tribosim::kernel {

namespace fs = std::filesystem;

int scaffold_plugin(const std::string& kind, const std::string& name, const std::string& directory) {
    static const std::map<std::string, std::string> interfaces{{"surface", "SurfaceModel"}, {"contact", "ContactModel"},
                                                               {"stress", "StressModel"},   {"thermal", "ThermalModel"},
                                                               {"friction", "FrictionLaw"}, {"wear", "WearLaw"},
                                                               {"criterion", "Criterion"}};
    auto it = interfaces.find(kind);
    if (it == interfaces.end())
        throw InputError("new-plugin",
                         "KIND must be one of surface, contact, stress, thermal, friction, wear, "
                         "criterion (service kinds: write them by hand from kinds.hpp)");
    if (!is_identifier(name))
        throw InputError("new-plugin", "NAME must match [a-z][a-z0-9_]* and have at most " +
                                           std::to_string(limits::kMaxNameLength) + " characters");
    const std::string full = kind + "." + name;
    fs::path root = directory.empty() ? fs::path(name) : fs::path(directory);
    if (fs::exists(root)) throw InputError(root.string(), "exists already; not overwritten");
    fs::create_directories(root / "src");
    fs::create_directories(root / "tests");
    const std::string cls = it->second;
    const std::string target = kind + "_" + name;
    write_text(root / "CMakeLists.txt",
               "cmake_minimum_required(VERSION 3.25)\nproject(" + name +
                   " LANGUAGES CXX)\n"
                   "set(CMAKE_CXX_STANDARD 20)\n"
                   "find_package(tribosim REQUIRED)\n"
                   "tribosim_add_plugin(" +
                   full + " SOURCES src/" + name +
                   ".cpp)\n"
                   "target_compile_options(" +
                   target +
                   " PRIVATE -Wall -Wextra)\n"
                   "# the unit test: <tribosim/testing.hpp> and the precompiled test main shipped with tribosim\n"
                   "enable_testing()\n"
                   "tribosim_add_plugin_test(" +
                   full + " SOURCES tests/test_" + name + ".cpp)\n");
    write_text(root / "src" / (name + ".cpp"),
               "// " + full +
                   ": say in one line what it models (equation and source: README.md).\n"
                   "#include \"tribosim/sdk.hpp\"\n\n"
                   "namespace {\n\nclass Plugin final : public tribosim::" +
                   cls +
                   " {\npublic:\n"
                   "    static tribosim::ParameterSchema schema() {\n"
                   "        return tribosim::ParameterSchema().number(\"coefficient\", \"1\", \"what it means\", 1.0,\n"
                   "                                                   {0.0, 1e3});\n    }\n"
                   "    void configure(const tribosim::Params& params, const tribosim::Scene&) override {\n"
                   "        coefficient_ = params.number(\"coefficient\");\n    }\n"
                   "    tribosim::NodeIo io() const override { return {.reads = {\"pressure\"}, .writes = {\"" +
                   name +
                   "_field\"}}; }\n"
                   "    void run(tribosim::NodeContext& context) override {\n"
                   "        context.output(\"" +
                   name +
                   "_field\") = coefficient_ * context.field(\"pressure\");\n"
                   "        context.set_scalar(\"max\", context.output(\"" +
                   name +
                   "_field\").maxCoeff());\n    }\n\n"
                   "private:\n    double coefficient_ = 1.0;\n};\n\n}  // namespace\n\n"
                   "TRIBOSIM_PLUGIN(Plugin, \"" +
                   name + "\", \"0.1.0\", \"describe it in one line\")\n");
    write_text(root / "tests" / ("test_" + name + ".cpp"),
               "// Requirement: " + full +
                   " reproduces its closed-form case (README: Validation).\n"
                   "#include <catch2/catch.hpp>\n\n"
                   "#include \"tribosim/testing.hpp\"\n\n"
                   "using namespace tribosim;\nusing namespace tribosim::testing;\n\n"
                   "TEST_CASE(\"" +
                   full +
                   " matches its closed-form case\") {\n"
                   "    const Scene scene = make_scene(8, 8, 1e-6, Boundary::non_periodic, steel(), steel());\n"
                   "    auto node = configured_plugin<" +
                   cls +
                   ">({{\"coefficient\", 2.0}}, scene);\n"
                   "    TestContext context(scene);\n"
                   "    context.fields[\"pressure\"] = Field::Constant(8, 8, 1e9);\n"
                   "    node->run(context);\n"
                   "    CHECK(context.scalar(\"max\") == Approx(2e9));\n"
                   "    // Replace with a check against a closed form or a published value, with a tolerance.\n"
                   "    FAIL(\"write the validation test of " +
                   full + "\");\n}\n");
    write_text(root / "README.md",
               "# " + full +
                   "\n\nWhat it models.\n\n## Equations\n\nThe equations coded, with their source.\n\n"
                   "## Parameters\n\n| name | type | unit | default | range | meaning |\n|---|---|---|---|---|---|\n"
                   "| coefficient | number | 1 | 1.0 | [0, 1000] | what it means |\n\n## Outputs\n\n## Validity\n\n"
                   "## Validation\n\n## Files\n\n`src/" +
                   name +
                   ".cpp` holds the class, in an anonymous namespace, and its "
                   "`TRIBOSIM_PLUGIN` entry point; `tests/test_" +
                   name +
                   ".cpp` reaches it only through that entry point "
                   "(`configured_plugin<>`) and the in-memory context of `<tribosim/testing.hpp>`.\n\n"
                   "## Build\n\n```sh\ncmake -S . -B build -DCMAKE_PREFIX_PATH=<tribosim install prefix>\n"
                   "cmake --build build && ctest --test-dir build   # fails until the test is written\n"
                   "TRIBOSIM_PLUGIN_PATH=$PWD/build tribosim plugins\n```\n");
    std::cout << "created " << root.string() << " (" << full << ")\n";
    return 0;
}

}  // namespace tribosim::kernel
