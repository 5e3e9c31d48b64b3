#include "json_util.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <numbers>
#include <stdexcept>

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
    for (const auto& candidate : candidates) {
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
        double value = sum();
        skip_space();
        if (position_ != text_.size()) fail("unexpected '" + text_.substr(position_, 1) + "'");
        return value;
    }

private:
    [[noreturn]] void fail(const std::string& message) const {
        throw std::invalid_argument("in expression '" + text_ + "': " + message);
    }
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
        double base = unary();
        if (accept('^')) return std::pow(base, power());  // right associative
        return base;
    }
    double unary() {
        if (accept('-')) return -unary();
        if (accept('+')) return unary();
        return primary();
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
        if (position_ < text_.size() &&
            (std::isdigit(static_cast<unsigned char>(text_[position_])) || text_[position_] == '.')) {
            const char* begin = text_.c_str() + position_;
            char* end = nullptr;
            double value = std::strtod(begin, &end);
            if (end == begin) fail("bad number");
            position_ += static_cast<std::size_t>(end - begin);
            return value;
        }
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
};

}  // namespace

double evaluate_expression(const std::string& expression, const json& parameters) {
    double value = ExpressionParser(expression, parameters).parse();
    if (!std::isfinite(value)) throw std::invalid_argument("expression '" + expression + "' is not finite");
    return value;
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

static bool is_index(const std::string& part) {
    return !part.empty() && std::all_of(part.begin(), part.end(), [](char c) { return std::isdigit(c); });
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
    } catch (const json::parse_error&) {
        return json(text);
    }
}

std::string type_name(const json& value) {
    if (value.is_number_integer()) return "integer";
    if (value.is_number()) return "number";
    return value.type_name();
}

}  // namespace tribosim::kernel
