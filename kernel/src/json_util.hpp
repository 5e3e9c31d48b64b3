#pragma once
// JSON helpers of the workflow reader: locations, suggestions, expressions, dot paths.
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace tribosim::kernel {

using json = nlohmann::ordered_json;

// Limits of what the workflow reader accepts (docs/workflows.md, "Limits"). Each is checked
// before the memory or the recursion it bounds is spent.
namespace limits {
inline constexpr std::size_t kMaxWorkflowBytes = 4u << 20;  // a workflow file, bytes
inline constexpr std::size_t kMaxJsonDepth = 64;            // nested arrays and objects
inline constexpr std::size_t kMaxObjectKeys = 1000;         // keys of one JSON object
inline constexpr std::size_t kMaxKeyLength = 256;           // characters of one key
inline constexpr std::size_t kMaxNameLength = 64;           // node ids, body, parameter, variant names
inline constexpr std::size_t kMaxExpressionLength = 1000;   // characters of an "= ..." expression
inline constexpr std::size_t kMaxExpressionDepth = 200;     // parser levels: 66 nested (), or 200 signs or powers
inline constexpr long long kMaxGridPoints = 1ll << 22;      // nx * ny (2048 x 2048)
inline constexpr long long kMaxGridAxisPoints = 16384;      // nx or ny
inline constexpr long long kMaxSweepPoints = 100000;        // points of a grid sweep, lines of a bisection
}  // namespace limits

// Parses a JSON document, first checking in one pass over the text, before anything is
// built: nesting depth, keys per object, key length, a key given twice in one object, and
// numbers that overflow a double. Problems and JSON syntax errors are thrown as WorkflowError
// of `label`, located by line and column.
json parse_json_document(const std::string& text, const std::string& label);
// The checks of parse_json_document alone (for --set values, which may be plain strings).
void check_json_text(const std::string& text, const std::string& label);

// [a-z][a-z0-9_]* (capitals allowed with `capitals`), at most limits::kMaxNameLength
// characters; checked by hand, as std::regex recurses once per character.
bool is_identifier(const std::string& name, bool capitals = false);

// Line and column (1-based) of a byte offset in a text.
std::pair<int, int> line_and_column(const std::string& text, std::size_t byte_offset);

// Candidates close to `name` (edit distance), best first, at most `limit`.
std::vector<std::string> closest_names(const std::string& name, const std::vector<std::string>& candidates,
                                       std::size_t limit = 3);
// " (did you mean 'a', 'b'?)" or "" when nothing is close.
std::string suggestion(const std::string& name, const std::vector<std::string>& candidates);

// Evaluates an arithmetic expression: numbers, $name (looked up in `parameters`), + - * / ^,
// parentheses, unary minus, sqrt exp log sin cos abs, pi. Throws std::invalid_argument.
double evaluate_expression(const std::string& expression, const json& parameters);

// "a.b.c" -> ["a", "b", "c"]; numeric parts index arrays.
std::vector<std::string> split_path(const std::string& path);
// The cells of one line of the CSV files tribosim writes (no quoting); a trailing comma is a
// last, empty cell.
std::vector<std::string> split_csv_line(const std::string& line);
// Pointer to the element at `path`, or nullptr.
const json* find_path(const json& root, const std::string& path);
// Sets `path` to `value`; parents must exist (the leaf may be new). Throws std::invalid_argument.
void set_path(json& root, const std::string& path, const json& value);

// Parses a --set value: JSON if it parses, else the plain string.
json parse_value(const std::string& text);

std::string type_name(const json& value);

}  // namespace tribosim::kernel
