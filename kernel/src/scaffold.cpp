#include "scaffold.hpp"

#include <filesystem>
#include <iostream>
#include <map>
#include <regex>

#include "output.hpp"
#include "tribosim/errors.hpp"
#include "tribosim/kinds.hpp"

namespace tribosim::kernel {

namespace fs = std::filesystem;

int scaffold_plugin(const std::string& kind, const std::string& name, const std::string& directory) {
    static const std::map<std::string, std::string> interfaces{
        {"surface", "SurfaceModel"}, {"contact", "ContactModel"}, {"stress", "StressModel"},
        {"thermal", "ThermalModel"}, {"friction", "FrictionLaw"}, {"wear", "WearLaw"},
        {"criterion", "Criterion"}};
    auto it = interfaces.find(kind);
    if (it == interfaces.end())
        throw InputError("new-plugin", "KIND must be one of surface, contact, stress, thermal, friction, wear, "
                                       "criterion (service kinds: write them by hand from kinds.hpp)");
    if (!std::regex_match(name, std::regex("[a-z][a-z0-9_]*")))
        throw InputError("new-plugin", "NAME must match [a-z][a-z0-9_]*");
    const std::string full = kind + "." + name;
    fs::path root = directory.empty() ? fs::path(name) : fs::path(directory);
    if (fs::exists(root)) throw InputError(root.string(), "exists already; not overwritten");
    fs::create_directories(root / "src");
    fs::create_directories(root / "tests");
    std::string cls = it->second;
    write_text(root / "CMakeLists.txt",
               "cmake_minimum_required(VERSION 3.25)\nproject(" + name + " LANGUAGES CXX)\n"
               "set(CMAKE_CXX_STANDARD 20)\n"
               "find_package(tribosim REQUIRED)\n"
               "tribosim_add_plugin(" + full + " SOURCES src/" + name + ".cpp)\n"
               "find_package(Catch2 2 REQUIRED)\nenable_testing()\n"
               "add_executable(" + name + "_tests tests/test_" + name + ".cpp src/" + name + ".cpp)\n"
               "target_link_libraries(" + name + "_tests PRIVATE tribosim::sdk Catch2::Catch2)\n"
               "add_test(NAME " + name + " COMMAND " + name + "_tests)\n");
    write_text(root / "src" / (name + ".cpp"),
               "// " + full + ": say in one line what it models.\n"
               "#include \"tribosim/sdk.hpp\"\n\n"
               "namespace {\n\nclass Plugin final : public tribosim::" + cls + " {\npublic:\n"
               "    static tribosim::ParameterSchema schema() {\n"
               "        return tribosim::ParameterSchema().number(\"coefficient\", \"1\", \"what it means\", 1.0,\n"
               "                                                   {0.0, 1e3});\n    }\n"
               "    void configure(const tribosim::Params& params, const tribosim::Scene&) override {\n"
               "        coefficient_ = params.number(\"coefficient\");\n    }\n"
               "    tribosim::NodeIo io() const override { return {{\"pressure\"}, {}, {}, {\"" + name + "_field\"}, {}}; }\n"
               "    void run(tribosim::NodeContext& context) override {\n"
               "        context.output(\"" + name + "_field\") = coefficient_ * context.field(\"pressure\");\n"
               "        context.set_scalar(\"max\", context.output(\"" + name + "_field\").maxCoeff());\n    }\n\n"
               "private:\n    double coefficient_ = 1.0;\n};\n\n}  // namespace\n\n"
               "TRIBOSIM_PLUGIN(Plugin, \"" + name + "\", \"0.1.0\", \"describe it in one line\")\n");
    write_text(root / "tests" / ("test_" + name + ".cpp"),
               "#define CATCH_CONFIG_MAIN\n#include <catch2/catch.hpp>\n\n"
               "TEST_CASE(\"" + full + " matches its closed-form case\") {\n"
               "    // Replace with a check against a closed form or a published value, with a tolerance.\n"
               "    FAIL(\"write the validation test of " + full + "\");\n}\n");
    write_text(root / "README.md",
               "# " + full + "\n\nWhat it models.\n\n## Equations\n\nThe equations coded, with their source.\n\n"
               "## Parameters\n\n| name | type | unit | default | range | meaning |\n|---|---|---|---|---|---|\n"
               "| coefficient | number | 1 | 1.0 | [0, 1000] | what it means |\n\n## Outputs\n\n## Validity\n\n"
               "## Validation\n\n## Build\n\n```sh\ncmake -S . -B build -DCMAKE_PREFIX_PATH=<tribosim install prefix>\n"
               "cmake --build build && ctest --test-dir build\n"
               "TRIBOSIM_PLUGIN_PATH=$PWD/build tribosim plugins\n```\n");
    std::cout << "created " << root.string() << " (" << full << ")\n";
    return 0;
}

}  // namespace tribosim::kernel
