// Requirement: no input crashes or hangs the workflow reader or the expression parser. A bounded
// random-mutation test with a fixed seed: 2000 workflows mutated from the shipped ones (byte
// flips, insertions of JSON punctuation, deletions, duplicated and spliced ranges) read with
// read_workflow, and 5000 expressions mutated from the shipped ones evaluated with
// evaluate_expression. Each must end in a valid result or the documented clean error (InputError,
// e.g. WorkflowError, for a workflow; std::invalid_argument for an expression), each within a
// second. Run under the sanitizers in CI (docs/performance.md, "Sanitizers").
#include <catch2/catch.hpp>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <random>
#include <regex>
#include <stdexcept>
#include <string>
#include <vector>

#include "cli.hpp"
#include "json_util.hpp"
#include "tribosim/errors.hpp"
#include "workflow.hpp"

namespace fs = std::filesystem;
using tribosim::kernel::json;

namespace {

constexpr unsigned kSeed = 20261216;
constexpr int kWorkflows = 2000;
constexpr int kExpressions = 5000;
constexpr double kSecondsPerInput = 1.0;

std::vector<std::string> shipped_workflows() {
    std::vector<std::string> texts;
    std::vector<fs::path> files;
    for (const auto& entry : fs::recursive_directory_iterator(fs::path(TRIBOSIM_SOURCE_DIR) / "workflows"))
        if (entry.path().extension() == ".json") files.push_back(entry.path());
    std::sort(files.begin(), files.end());  // the same inputs on every machine
    for (const auto& file : files) texts.push_back(tribosim::testing::read_file(file.string()));
    return texts;
}

// One random edit of `text`: pieces of JSON and of expressions are favoured over plain bytes, so
// that mutants reach past the syntax check into the reader's own checks.
void mutate(std::string& text, std::mt19937& random, const std::vector<std::string>& pieces) {
    if (text.empty()) text = "{}";
    std::uniform_int_distribution<std::size_t> position(0, text.size() - 1);
    std::uniform_int_distribution<int> kind(0, 5);
    const std::size_t at = position(random);
    switch (kind(random)) {
        case 0: text[at] = static_cast<char>(std::uniform_int_distribution<int>(0, 255)(random)); break;
        case 1:
            text.insert(at, pieces[std::uniform_int_distribution<std::size_t>(0, pieces.size() - 1)(random)]);
            break;
        case 2: text.erase(at, std::uniform_int_distribution<std::size_t>(1, 16)(random)); break;
        case 3: {  // a range duplicated in place (repeated keys, nested brackets)
            const std::size_t length =
                std::min<std::size_t>(text.size() - at, std::uniform_int_distribution<std::size_t>(1, 64)(random));
            text.insert(at, text.substr(at, length));
            break;
        }
        case 4: {  // a range moved elsewhere
            const std::size_t length =
                std::min<std::size_t>(text.size() - at, std::uniform_int_distribution<std::size_t>(1, 32)(random));
            std::string range = text.substr(at, length);
            text.erase(at, length);
            text.insert(std::min(text.size(), position(random)), range);
            break;
        }
        default: {  // a number replaced by an extreme one
            static const char* extremes[] = {"1e308",
                                             "-1e308",
                                             "1e-320",
                                             "0",
                                             "-0",
                                             "4294967296",
                                             "-2147483649",
                                             "9.3e18",
                                             "1e309",
                                             "NaN",
                                             "123456789012345678901234567890"};
            text.insert(at, extremes[std::uniform_int_distribution<int>(0, 10)(random)]);
            break;
        }
    }
}

double seconds_since(std::chrono::steady_clock::time_point start) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace

TEST_CASE("fuzz: 2000 mutated shipped workflows are read or refused with an InputError, none crashes or hangs") {
    const auto originals = shipped_workflows();
    REQUIRE(originals.size() >= 5);
    const std::vector<std::string> pieces{"{",
                                          "}",
                                          "[",
                                          "]",
                                          ",",
                                          ":",
                                          "\"",
                                          "\"$",
                                          "\"= ",
                                          "null",
                                          "true",
                                          "-",
                                          "e",
                                          ".",
                                          "\\u0000",
                                          "\"nodes\"",
                                          "\"plugin\": \"\"",
                                          "{}",
                                          "[]"};
    std::mt19937 random(kSeed);
    const fs::path folder = tribosim::testing::fresh_directory("fuzz_workflows");
    int read = 0, refused = 0;
    double slowest = 0.0;
    std::vector<std::string> failures;  // every mutant that ended otherwise, kept for a look
    for (int i = 0; i < kWorkflows; ++i) {
        std::string text = originals[static_cast<std::size_t>(i) % originals.size()];
        const int edits = std::uniform_int_distribution<int>(1, 4)(random);
        for (int e = 0; e < edits; ++e) mutate(text, random, pieces);
        const fs::path file = folder / "mutant.json";
        std::ofstream(file, std::ios::binary) << text;
        const auto start = std::chrono::steady_clock::now();
        try {
            tribosim::kernel::read_workflow(file);
            ++read;
        } catch (const tribosim::InputError&) {
            ++refused;
        } catch (const std::exception& error) {
            fs::copy_file(file, folder / ("failing_" + std::to_string(i) + ".json"));
            failures.push_back("mutant " + std::to_string(i) + " (kept as failing_" + std::to_string(i) +
                               ".json): not an InputError: " + error.what());
        }
        slowest = std::max(slowest, seconds_since(start));
    }
    INFO("read " << read << ", refused " << refused << ", slowest " << slowest << " s");
    for (const auto& failure : failures) UNSCOPED_INFO(failure);
    CHECK(failures.empty());
    CHECK(read + refused == kWorkflows);
    CHECK(refused > kWorkflows / 4);  // the mutations do reach the checks
    CHECK(read > 0);
    CHECK(slowest < kSecondsPerInput);
}

TEST_CASE("fuzz: 5000 mutated shipped expressions evaluate or are refused with std::invalid_argument") {
    std::vector<std::string> expressions;
    const std::regex expression_pattern("\"(= [^\"]*)\"");
    for (const auto& text : shipped_workflows())
        for (std::sregex_iterator it(text.begin(), text.end(), expression_pattern), end; it != end; ++it)
            expressions.push_back((*it)[1].str().substr(2));
    expressions.insert(expressions.end(), {"1 + 2 * 3", "-(2 ^ 3) / $load", "sqrt(abs(-4)) * pi", "exp(log(2))"});
    const json parameters = {{"load", 100.0},           {"radius", 0.01}, {"poisson_ratio", 0.3},
                             {"youngs_modulus", 210e9}, {"speed", 1.0},   {"zero", 0.0}};
    const std::vector<std::string> pieces{"(", ")",     "+",        "-",     "*",    "/",     "^",
                                          "$", "$load", "$nothing", "sqrt(", "pi",   "1e308", "0",
                                          ".", "e",     " ",        "abs",   "0x10", "--",    "^-"};
    std::mt19937 random(kSeed + 1);
    int evaluated = 0, refused = 0;
    double slowest = 0.0;
    std::vector<std::string> failures;
    for (int i = 0; i < kExpressions; ++i) {
        std::string text = expressions[static_cast<std::size_t>(i) % expressions.size()];
        const int edits = std::uniform_int_distribution<int>(1, 3)(random);
        for (int e = 0; e < edits; ++e) mutate(text, random, pieces);
        const auto start = std::chrono::steady_clock::now();
        try {
            tribosim::kernel::evaluate_expression(text, parameters);
            ++evaluated;
        } catch (const std::invalid_argument&) {
            ++refused;
        } catch (const tribosim::InputError&) {
            ++refused;
        } catch (const std::exception& error) {
            failures.push_back("expression '" + text + "': not a clean refusal: " + error.what());
        }
        slowest = std::max(slowest, seconds_since(start));
    }
    INFO("evaluated " << evaluated << ", refused " << refused << ", slowest " << slowest << " s");
    for (const auto& failure : failures) UNSCOPED_INFO(failure);
    CHECK(failures.empty());
    CHECK(evaluated + refused == kExpressions);
    CHECK(evaluated > 0);
    CHECK(refused > 0);
    CHECK(slowest < kSecondsPerInput);
}
