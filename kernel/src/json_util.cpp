#include "json_util.hpp"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <numbers>
#include <sstream>
#include <stdexcept>
#include <unordered_map>

#include "diagnostics.hpp"

namespace tribosim::kernel {

WorkflowError::WorkflowError(const std::string& file, std::vector<Diagnostic> diagnostics)
    : InputError(file,
                 [&] {
                     std::string text;
                     for (std::size_t i = 0; i < diagnostics.size(); ++i) {
                         if (i) text += "\n" + file + ": ";
                         text += diagnostics[i].where.empty() ? diagnostics[i].message
                                                              : diagnostics[i].where + ": " + diagnostics[i].message;
                     }
                     return text;
                 }()),
      file_(file),
      diagnostics_(std::move(diagnostics)) {
}

void Diagnostics::throw_if_any(const std::string& file) const {
    if (!list_.empty()) throw WorkflowError(file, list_);
}

std::pair<int, int> line_and_column(const std::string& text, std::size_t byte_offset) {
    int line = 1, column = 1;
    for (std::size_t i = 0; i < std::min(byte_offset, text.size()); ++i) {
        if (text[i] == '\n') {
            ++line;
            column = 1;
        } else {
            ++column;
        }
    }
    return {line, column};
}

static std::size_t edit_distance(const std::string& a, const std::string& b) {
    std::vector<std::size_t> previous(b.size() + 1), current(b.size() + 1);
    for (std::size_t j = 0; j <= b.size(); ++j) previous[j] = j;
    for (std::size_t i = 1; i <= a.size(); ++i) {
        current[0] = i;
        for (std::size_t j = 1; j <= b.size(); ++j) {
            std::size_t substitution = previous[j - 1] + (a[i - 1] == b[j - 1] ? 0 : 1);
            current[j] = std::min({previous[j] + 1, current[j - 1] + 1, substitution});
        }
        std::swap(previous, current);
    }
    return previous[b.size()];
}

std::vector<std::string> closest_names(const std::string& name, const std::vector<std::string>& candidates,
                                       std::size_t limit) {
    std::vector<std::pair<std::size_t, std::string>> scored;
    // the edit distance costs |name| x |candidate|: no suggestion for names no one types
    if (name.size() > limits::kMaxKeyLength) return {};
    for (const auto& candidate : candidates) {
        if (candidate.size() > limits::kMaxKeyLength) continue;
        std::size_t distance = edit_distance(name, candidate);
        // a name that contains the query (or the part after the kind) is also close
        bool contains =
            !name.empty() && (candidate.find(name) != std::string::npos || name.find(candidate) != std::string::npos);
        std::size_t allowed = std::max<std::size_t>(2, std::max(name.size(), candidate.size()) / 3);
        if (distance <= allowed || contains) scored.emplace_back(contains ? 0 : distance, candidate);
    }
    std::sort(scored.begin(), scored.end());
    std::vector<std::string> result;
    for (const auto& [score, candidate] : scored) {
        if (result.size() >= limit) break;
        result.push_back(candidate);
    }
    return result;
}

std::string suggestion(const std::string& name, const std::vector<std::string>& candidates) {
    auto close = closest_names(name, candidates);
    if (close.empty()) return "";
    std::string text = " (did you mean ";
    for (std::size_t i = 0; i < close.size(); ++i) text += (i ? ", '" : "'") + close[i] + "'";
    return text + "?)";
}

namespace {

class ExpressionParser {
public:
    ExpressionParser(const std::string& text, const json& parameters) : text_(text), parameters_(parameters) {}

    double parse() {
        if (text_.size() > limits::kMaxExpressionLength)
            throw std::invalid_argument("expression of " + std::to_string(text_.size()) + " characters: at most " +
                                        std::to_string(limits::kMaxExpressionLength));
        double value = sum();
        skip_space();
        if (position_ != text_.size()) fail("unexpected '" + text_.substr(position_, 1) + "'");
        return value;
    }

private:
    [[noreturn]] void fail(const std::string& message) const {
        throw std::invalid_argument("in expression '" + text_ + "': " + message);
    }
    // Bounds the recursion of sum / power / unary: each nested (), sign or ^ is one level.
    struct Nesting {
        explicit Nesting(ExpressionParser& parser) : parser_(parser) {
            if (++parser_.depth_ > limits::kMaxExpressionDepth)
                parser_.fail("nested deeper than " + std::to_string(limits::kMaxExpressionDepth) +
                             " levels (parentheses, signs, powers)");
        }
        ~Nesting() { --parser_.depth_; }
        Nesting(const Nesting&) = delete;
        Nesting& operator=(const Nesting&) = delete;
        ExpressionParser& parser_;
    };
    void skip_space() {
        while (position_ < text_.size() && std::isspace(static_cast<unsigned char>(text_[position_]))) ++position_;
    }
    bool accept(char c) {
        skip_space();
        if (position_ < text_.size() && text_[position_] == c) {
            ++position_;
            return true;
        }
        return false;
    }
    double sum() {
        Nesting nesting(*this);
        double value = product();
        for (;;) {
            if (accept('+'))
                value += product();
            else if (accept('-'))
                value -= product();
            else
                return value;
        }
    }
    double product() {
        double value = power();
        for (;;) {
            if (accept('*'))
                value *= power();
            else if (accept('/'))
                value /= power();
            else
                return value;
        }
    }
    double power() {
        Nesting nesting(*this);
        double base = unary();
        if (accept('^')) return std::pow(base, power());  // right associative
        return base;
    }
    double unary() {
        Nesting nesting(*this);
        if (accept('-')) return -unary();
        if (accept('+')) return unary();
        return primary();
    }
    bool is_digit(std::size_t at) const {
        return at < text_.size() && std::isdigit(static_cast<unsigned char>(text_[at]));
    }
    // A decimal number: digits [. digits] [e|E [+|-] digits]. Scanned by hand because strtod
    // also takes hexadecimal (0x10), inf and nan.
    double number() {
        const std::size_t start = position_;
        std::size_t end = start, digits = 0;
        for (; is_digit(end); ++end) ++digits;
        if (end < text_.size() && text_[end] == '.')
            for (++end; is_digit(end); ++end) ++digits;
        if (digits == 0) fail("bad number '" + text_.substr(start, end - start) + "'");
        if (end < text_.size() && (text_[end] == 'e' || text_[end] == 'E')) {
            std::size_t exponent = end + 1;
            if (exponent < text_.size() && (text_[exponent] == '+' || text_[exponent] == '-')) ++exponent;
            if (!is_digit(exponent)) fail("bad exponent in '" + text_.substr(start, exponent - start + 1) + "'");
            for (end = exponent; is_digit(end); ++end) {
            }
        }
        if (end < text_.size() && (std::isalpha(static_cast<unsigned char>(text_[end])) || text_[end] == '_'))
            fail("bad number '" + text_.substr(start, end - start + 1) +
                 "...' (decimal numbers only, e.g. 16 or 1.6e1)");
        const std::string token = text_.substr(start, end - start);
        errno = 0;
        const double value = std::strtod(token.c_str(), nullptr);
        if (errno == ERANGE && std::isinf(value)) fail("number " + token + " overflows a double");
        position_ = end;
        return value;
    }
    std::string identifier() {
        std::size_t start = position_;
        while (position_ < text_.size() &&
               (std::isalnum(static_cast<unsigned char>(text_[position_])) || text_[position_] == '_'))
            ++position_;
        return text_.substr(start, position_ - start);
    }
    double primary() {
        skip_space();
        if (accept('(')) {
            double value = sum();
            if (!accept(')')) fail("missing ')'");
            return value;
        }
        if (accept('$')) {
            std::string name = identifier();
            if (name.empty()) fail("'$' without a parameter name");
            if (!parameters_.is_object() || !parameters_.contains(name)) fail("unknown parameter '" + name + "'");
            const json& value = parameters_.at(name);
            if (!value.is_number()) fail("parameter '" + name + "' is not a number");
            return value.get<double>();
        }
        if (position_ < text_.size() && (is_digit(position_) || text_[position_] == '.')) return number();
        std::string name = identifier();
        if (name == "pi") return std::numbers::pi;
        if (name.empty())
            fail(position_ < text_.size() ? "unexpected '" + text_.substr(position_, 1) + "'" : "unexpected end");
        if (!accept('(')) fail("unknown name '" + name + "'");
        double argument = sum();
        if (!accept(')')) fail("missing ')'");
        if (name == "sqrt") return std::sqrt(argument);
        if (name == "exp") return std::exp(argument);
        if (name == "log") return std::log(argument);
        if (name == "sin") return std::sin(argument);
        if (name == "cos") return std::cos(argument);
        if (name == "abs") return std::abs(argument);
        fail("unknown function '" + name + "'");
    }

    const std::string& text_;
    const json& parameters_;
    std::size_t position_ = 0;
    std::size_t depth_ = 0;
};

}  // namespace

double evaluate_expression(const std::string& expression, const json& parameters) {
    double value = ExpressionParser(expression, parameters).parse();
    if (!std::isfinite(value)) throw std::invalid_argument("expression '" + expression + "' is not finite");
    return value;
}

std::vector<std::string> split_csv_line(const std::string& line) {
    std::vector<std::string> cells;
    std::stringstream stream(line);
    for (std::string cell; std::getline(stream, cell, ',');) cells.push_back(cell);
    if (!line.empty() && line.back() == ',') cells.emplace_back();
    return cells;
}

std::vector<std::string> split_path(const std::string& path) {
    std::vector<std::string> parts;
    std::string current;
    for (char c : path) {
        if (c == '.') {
            parts.push_back(current);
            current.clear();
        } else {
            current += c;
        }
    }
    parts.push_back(current);
    return parts;
}

// An array index of a dot path: at most 9 digits, so that std::stoul cannot overflow (no
// workflow array comes near 10^9 elements).
static bool is_index(const std::string& part) {
    return !part.empty() && part.size() <= 9 &&
           std::all_of(part.begin(), part.end(), [](char c) { return std::isdigit(static_cast<unsigned char>(c)); });
}

const json* find_path(const json& root, const std::string& path) {
    const json* node = &root;
    for (const auto& part : split_path(path)) {
        if (node->is_object()) {
            auto it = node->find(part);
            if (it == node->end()) return nullptr;
            node = &*it;
        } else if (node->is_array() && is_index(part)) {
            std::size_t index = std::stoul(part);
            if (index >= node->size()) return nullptr;
            node = &(*node)[index];
        } else {
            return nullptr;
        }
    }
    return node;
}

void set_path(json& root, const std::string& path, const json& value) {
    auto parts = split_path(path);
    json* node = &root;
    for (std::size_t i = 0; i + 1 < parts.size(); ++i) {
        const auto& part = parts[i];
        if (node->is_object() && node->contains(part)) {
            node = &(*node)[part];
        } else if (node->is_array() && is_index(part) && std::stoul(part) < node->size()) {
            node = &(*node)[std::stoul(part)];
        } else {
            std::string parent;
            for (std::size_t k = 0; k <= i; ++k) parent += (k ? "." : "") + parts[k];
            throw std::invalid_argument("'" + parent + "' does not exist");
        }
    }
    const auto& leaf = parts.back();
    if (node->is_object()) {
        (*node)[leaf] = value;
    } else if (node->is_array() && is_index(leaf) && std::stoul(leaf) < node->size()) {
        (*node)[std::stoul(leaf)] = value;
    } else {
        throw std::invalid_argument("cannot set '" + path + "'");
    }
}

json parse_value(const std::string& text) {
    try {
        return json::parse(text);
    } catch (const json::exception&) {
        return json(text);
    }
}

std::string type_name(const json& value) {
    if (value.is_number_integer()) return "integer";
    if (value.is_number()) return "number";
    return value.type_name();
}

bool is_identifier(const std::string& name, bool capitals) {
    if (name.empty() || name.size() > limits::kMaxNameLength) return false;
    auto letter = [&](char c) { return (c >= 'a' && c <= 'z') || (capitals && c >= 'A' && c <= 'Z'); };
    if (!letter(name[0])) return false;
    return std::all_of(name.begin() + 1, name.end(),
                       [&](char c) { return letter(c) || (c >= '0' && c <= '9') || c == '_'; });
}

namespace {

// One pass over a JSON text that checks what nlohmann's parser would accept without bound:
// depth, keys per object and their length, duplicate keys (the parser keeps the last one
// silently), numbers beyond the range of a double. It follows the structure only; syntax
// errors are left to the parser.
class JsonPrescan {
public:
    JsonPrescan(const std::string& text, const std::string& label) : text_(text), label_(label) {}

    void run() {
        for (std::size_t i = 0; i < text_.size();) {
            const char c = text_[i];
            if (c == '{' || c == '[') {
                if (frames_.size() >= limits::kMaxJsonDepth)
                    fail(i, "nested deeper than " + std::to_string(limits::kMaxJsonDepth) + " arrays and objects");
                frames_.push_back({c == '{', {}, "", 0});
                expect_key_ = c == '{';
                ++i;
            } else if (c == '}' || c == ']') {
                if (!frames_.empty()) frames_.pop_back();
                expect_key_ = false;
                ++i;
            } else if (c == ',') {
                if (!frames_.empty()) {
                    if (frames_.back().object)
                        expect_key_ = true;
                    else
                        ++frames_.back().index;
                }
                ++i;
            } else if (c == '"') {
                i = string_token(i);
            } else if (c == '-' || (c >= '0' && c <= '9')) {
                i = number_token(i);
            } else {
                ++i;
            }
        }
    }

private:
    struct Frame {
        bool object;
        std::unordered_map<std::string, std::size_t> keys;  // key -> byte offset of its first use
        std::string key;                                    // current key (objects)
        std::size_t index;                                  // current element (arrays)
    };

    [[noreturn]] void fail(std::size_t offset, const std::string& message) const {
        auto [line, column] = line_and_column(text_, offset);
        throw WorkflowError(
            label_, {{"line " + std::to_string(line) + ", column " + std::to_string(column), message + where()}});
    }
    // " at 'a.b.0'" for messages; long paths are cut.
    std::string where() const {
        std::string path;
        for (const auto& frame : frames_) {
            std::string part = frame.object ? frame.key : std::to_string(frame.index);
            if (frame.object && frame.key.empty()) break;
            path += (path.empty() ? "" : ".") + part;
            if (path.size() > 120) return " at '" + path.substr(0, 120) + "...'";
        }
        return path.empty() ? "" : " at '" + path + "'";
    }

    std::size_t string_token(std::size_t start) {
        std::size_t i = start + 1;
        bool escaped = false;
        while (i < text_.size() && text_[i] != '"') i += text_[i] == '\\' ? (escaped = true, 2) : 1;
        const std::size_t end = std::min(i, text_.size());
        if (expect_key_ && !frames_.empty() && frames_.back().object) {
            expect_key_ = false;
            std::string key = text_.substr(start + 1, end - start - 1);
            if (escaped) {
                try {
                    key = nlohmann::json::parse(text_.substr(start, end - start + 1)).get<std::string>();
                } catch (const nlohmann::json::exception&) {
                    // a bad escape: the parser reports it
                }
            }
            Frame& frame = frames_.back();
            frame.key.clear();  // the path of a message names the object, not the refused key
            if (key.size() > limits::kMaxKeyLength)
                fail(start, "a key of " + std::to_string(key.size()) + " characters (at most " +
                                std::to_string(limits::kMaxKeyLength) + ")");
            if (auto it = frame.keys.find(key); it != frame.keys.end())
                fail(start, "duplicate key '" + key + "' (first given at line " +
                                std::to_string(line_and_column(text_, it->second).first) + ")");
            if (frame.keys.size() >= limits::kMaxObjectKeys)
                fail(start, "an object of more than " + std::to_string(limits::kMaxObjectKeys) + " keys");
            frame.keys.emplace(key, start);
            frame.key = std::move(key);
        }
        return end + 1;
    }

    std::size_t number_token(std::size_t start) {
        std::size_t end = start;
        while (end < text_.size() && (std::isdigit(static_cast<unsigned char>(text_[end])) || text_[end] == '.' ||
                                      text_[end] == 'e' || text_[end] == 'E' || text_[end] == '+' || text_[end] == '-'))
            ++end;
        const std::string token = text_.substr(start, std::min<std::size_t>(end - start, 400));
        errno = 0;
        const double value = std::strtod(token.c_str(), nullptr);
        if (errno == ERANGE && std::isinf(value))
            fail(start, "the number " + token.substr(0, 40) + " overflows a double (largest about 1.8e308)");
        return end;
    }

    const std::string& text_;
    const std::string& label_;
    std::vector<Frame> frames_;
    bool expect_key_ = false;
};

}  // namespace

void check_json_text(const std::string& text, const std::string& label) {
    JsonPrescan(text, label).run();
}

json parse_json_document(const std::string& text, const std::string& label) {
    JsonPrescan(text, label).run();
    try {
        return json::parse(text);
    } catch (const json::exception& error) {
        std::size_t byte = 0;
        if (const auto* parse_error = dynamic_cast<const json::parse_error*>(&error)) byte = parse_error->byte;
        auto [line, column] = line_and_column(text, byte == 0 ? 0 : byte - 1);
        std::string message = error.what();
        auto pos = message.find("syntax error");
        if (pos == std::string::npos) pos = message.find("] ");
        if (pos != std::string::npos) message = message.substr(pos == message.find("] ") ? pos + 2 : pos);
        throw WorkflowError(label, {{"line " + std::to_string(line) + ", column " + std::to_string(column),
                                     "invalid JSON: " + message}});
    }
}

}  // namespace tribosim::kernel
