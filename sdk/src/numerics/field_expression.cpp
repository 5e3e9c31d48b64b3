#include "tribosim/numerics/field_expression.hpp"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <numbers>
#include <stdexcept>

#include "tribosim/errors.hpp"

namespace tribosim::numerics {
namespace {

using Operation = FieldExpression::Operation;

struct Function {
    const char* name;
    Operation operation;
    int arguments;
};
constexpr Function kFunctions[] = {
    {"sqrt", Operation::square_root, 1}, {"exp", Operation::exponential, 1}, {"log", Operation::logarithm, 1},
    {"sin", Operation::sine, 1},         {"cos", Operation::cosine, 1},      {"abs", Operation::absolute, 1},
    {"min", Operation::minimum, 2},      {"max", Operation::maximum, 2},
};

bool is_name_start(char c) {
    return std::isalpha(static_cast<unsigned char>(c)) || c == '_';
}
bool is_name_char(char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || c == '_';
}

// Recursive descent straight to postfix; every level of recursion passes through unary(),
// whose depth is bounded, so no input overflows the stack.
class Compiler {
public:
    Compiler(const std::string& text, const std::map<std::string, double>& constants, const std::string& parameter,
             std::vector<std::string>& field_names, std::vector<double>& constant_values,
             std::vector<FieldExpression::Instruction>& program)
        : text_(text),
          constants_(constants),
          parameter_(parameter),
          field_names_(field_names),
          constant_values_(constant_values),
          program_(program) {}

    std::size_t compile() {
        if (text_.size() > FieldExpression::kMaxLength)
            fail_at(FieldExpression::kMaxLength, "longer than " + std::to_string(FieldExpression::kMaxLength) +
                                                     " characters (" + std::to_string(text_.size()) + ")");
        skip_space();
        if (position_ == text_.size()) fail("empty expression");
        sum();
        skip_space();
        if (position_ != text_.size()) fail("unexpected '" + text_.substr(position_, 1) + "'");
        return max_depth_;
    }

private:
    [[noreturn]] void fail_at(std::size_t position, const std::string& message) const {
        std::string shown = text_.size() > 60 ? text_.substr(0, 57) + "..." : text_;
        throw ParameterError(parameter_,
                             "expression '" + shown + "', character " + std::to_string(position + 1) + ": " + message);
    }
    [[noreturn]] void fail(const std::string& message) const { fail_at(position_, message); }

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

    void emit(Operation operation, std::size_t operand = 0) {
        program_.push_back({operation, operand});
        if (operation == Operation::constant || operation == Operation::field) {
            max_depth_ = std::max(max_depth_, ++depth_);
        } else if (operation == Operation::add || operation == Operation::subtract ||
                   operation == Operation::multiply || operation == Operation::divide ||
                   operation == Operation::power || operation == Operation::minimum ||
                   operation == Operation::maximum) {
            --depth_;
        }
    }
    void emit_constant(double value) {
        constant_values_.push_back(value);
        emit(Operation::constant, constant_values_.size() - 1);
    }

    void sum() {
        product();
        for (;;) {
            if (accept('+')) {
                product();
                emit(Operation::add);
            } else if (accept('-')) {
                product();
                emit(Operation::subtract);
            } else {
                return;
            }
        }
    }
    void product() {
        unary();
        for (;;) {
            if (accept('*')) {
                unary();
                emit(Operation::multiply);
            } else if (accept('/')) {
                unary();
                emit(Operation::divide);
            } else {
                return;
            }
        }
    }
    void unary() {
        if (++nesting_ > FieldExpression::kMaxNesting)
            fail("nested deeper than " + std::to_string(FieldExpression::kMaxNesting) +
                 " levels (parentheses, signs, '^')");
        if (accept('-')) {
            unary();
            emit(Operation::negate);
        } else if (accept('+')) {
            unary();
        } else {
            power();
        }
        --nesting_;
    }
    void power() {
        primary();
        if (accept('^')) {
            unary();  // right-associative; the exponent may carry a sign: 2^-1
            emit(Operation::power);
        }
    }
    void primary() {
        skip_space();
        if (position_ == text_.size()) fail("unexpected end (a number, name or '(' expected)");
        const std::size_t start = position_;
        if (accept('(')) {
            sum();
            if (!accept(')')) fail("missing ')' for the '(' at character " + std::to_string(start + 1));
            return;
        }
        const char c = text_[position_];
        if (std::isdigit(static_cast<unsigned char>(c)) || c == '.') return number();
        if (!is_name_start(c)) fail("unexpected '" + text_.substr(position_, 1) + "'");
        const std::string name = read_name();
        if (accept('(')) return function(name, start);
        if (name == "pi") return emit_constant(std::numbers::pi);
        for (const Function& known : kFunctions)
            if (name == known.name) fail_at(start, "function '" + name + "' without '(' and arguments");
        if (auto constant = constants_.find(name); constant != constants_.end()) return emit_constant(constant->second);
        auto known = std::find(field_names_.begin(), field_names_.end(), name);
        if (known == field_names_.end()) {
            field_names_.push_back(name);
            known = field_names_.end() - 1;
        }
        emit(Operation::field, static_cast<std::size_t>(known - field_names_.begin()));
    }
    // a name: letters, digits and '_', with single dots inside (temperature.pin)
    std::string read_name() {
        const std::size_t start = position_;
        while (position_ < text_.size()) {
            if (is_name_char(text_[position_])) {
                ++position_;
            } else if (text_[position_] == '.' && position_ + 1 < text_.size() && is_name_start(text_[position_ + 1])) {
                ++position_;
            } else {
                break;
            }
        }
        return text_.substr(start, position_ - start);
    }
    void number() {
        const std::size_t start = position_;
        while (position_ < text_.size() && std::isdigit(static_cast<unsigned char>(text_[position_]))) ++position_;
        if (position_ < text_.size() && text_[position_] == '.') ++position_;
        while (position_ < text_.size() && std::isdigit(static_cast<unsigned char>(text_[position_]))) ++position_;
        if (position_ == start + 1 && text_[start] == '.') fail_at(start, "'.' is not a number");
        if (position_ < text_.size() && (text_[position_] == 'e' || text_[position_] == 'E')) {
            std::size_t exponent = position_ + 1;
            if (exponent < text_.size() && (text_[exponent] == '+' || text_[exponent] == '-')) ++exponent;
            if (exponent < text_.size() && std::isdigit(static_cast<unsigned char>(text_[exponent]))) {
                position_ = exponent;
                while (position_ < text_.size() && std::isdigit(static_cast<unsigned char>(text_[position_])))
                    ++position_;
            } else {
                fail_at(position_, "exponent of the number without digits");
            }
        }
        if (position_ < text_.size() && (is_name_char(text_[position_]) || text_[position_] == '.'))
            fail_at(start, "bad number '" + text_.substr(start, position_ - start + 1) + "'");
        const std::string token = text_.substr(start, position_ - start);
        errno = 0;
        const double value = std::strtod(token.c_str(), nullptr);
        if (errno == ERANGE && std::isinf(value)) fail_at(start, "number " + token + " overflows a double");
        emit_constant(value);
    }
    void function(const std::string& name, std::size_t start) {
        const Function* found = nullptr;
        for (const Function& known : kFunctions)
            if (name == known.name) found = &known;
        if (found == nullptr) fail_at(start, "unknown function '" + name + "' (sqrt exp log sin cos abs min max)");
        int arguments = 0;
        do {
            sum();
            ++arguments;
        } while (accept(','));
        if (!accept(')')) fail("missing ')' after the arguments of " + name);
        if (arguments != found->arguments)
            fail_at(start, name + " takes " + std::to_string(found->arguments) + " argument" +
                               (found->arguments == 1 ? "" : "s") + ", not " + std::to_string(arguments));
        emit(found->operation);
    }

    const std::string& text_;
    const std::map<std::string, double>& constants_;
    const std::string& parameter_;
    std::vector<std::string>& field_names_;
    std::vector<double>& constant_values_;
    std::vector<FieldExpression::Instruction>& program_;
    std::size_t position_ = 0;
    std::size_t depth_ = 0, max_depth_ = 0;
    int nesting_ = 0;
};

double apply(Operation operation, double a, double b) {
    switch (operation) {
        case Operation::add: return a + b;
        case Operation::subtract: return a - b;
        case Operation::multiply: return a * b;
        case Operation::divide: return a / b;
        case Operation::power: return std::pow(a, b);
        case Operation::minimum: return std::min(a, b);
        case Operation::maximum: return std::max(a, b);
        default: throw std::logic_error("field expression: not a binary operation");
    }
}
double apply(Operation operation, double a) {
    switch (operation) {
        case Operation::negate: return -a;
        case Operation::square_root: return std::sqrt(a);
        case Operation::exponential: return std::exp(a);
        case Operation::logarithm: return std::log(a);
        case Operation::sine: return std::sin(a);
        case Operation::cosine: return std::cos(a);
        case Operation::absolute: return std::abs(a);
        default: throw std::logic_error("field expression: not a unary operation");
    }
}
bool is_binary(Operation operation) {
    switch (operation) {
        case Operation::add:
        case Operation::subtract:
        case Operation::multiply:
        case Operation::divide:
        case Operation::power:
        case Operation::minimum:
        case Operation::maximum: return true;
        default: return false;
    }
}

// out = x op y for Eigen array expressions x, y (one of them may be a constant expression).
template <class X, class Y>
void assign_binary(Operation operation, const X& x, const Y& y, Field& out) {
    switch (operation) {
        case Operation::add: out = x + y; break;
        case Operation::subtract: out = x - y; break;
        case Operation::multiply: out = x * y; break;
        case Operation::divide: out = x / y; break;
        case Operation::power: out = x.pow(y); break;
        case Operation::minimum: out = x.min(y); break;
        case Operation::maximum: out = x.max(y); break;
        default: throw std::logic_error("field expression: not a binary operation");
    }
}
void assign_unary(Operation operation, const Field& x, Field& out) {
    switch (operation) {
        case Operation::negate: out = -x; break;
        case Operation::square_root: out = x.sqrt(); break;
        case Operation::exponential: out = x.exp(); break;
        case Operation::logarithm: out = x.log(); break;
        case Operation::sine: out = x.sin(); break;
        case Operation::cosine: out = x.cos(); break;
        case Operation::absolute: out = x.abs(); break;
        default: throw std::logic_error("field expression: not a unary operation");
    }
}

}  // namespace

FieldExpression::FieldExpression(const std::string& text, const std::map<std::string, double>& constants,
                                 const std::string& parameter)
    : text_(text) {
    stack_depth_ = Compiler(text_, constants, parameter, field_names_, constants_, program_).compile();
    slots_.resize(stack_depth_);
    work_.resize(stack_depth_);
}

double FieldExpression::evaluate(std::span<const double> values) const {
    if (program_.empty()) throw std::logic_error("field expression: evaluated before it was compiled");
    if (values.size() != field_names_.size())
        throw std::invalid_argument("field expression '" + text_ + "': " + std::to_string(field_names_.size()) +
                                    " field values expected, got " + std::to_string(values.size()));
    std::vector<double> stack;
    stack.reserve(stack_depth_);
    for (const Instruction& instruction : program_) {
        if (instruction.operation == Operation::constant) {
            stack.push_back(constants_[instruction.operand]);
        } else if (instruction.operation == Operation::field) {
            stack.push_back(values[instruction.operand]);
        } else if (is_binary(instruction.operation)) {
            const double b = stack.back();
            stack.pop_back();
            stack.back() = apply(instruction.operation, stack.back(), b);
        } else {
            stack.back() = apply(instruction.operation, stack.back());
        }
    }
    return stack.back();
}

void FieldExpression::evaluate(std::span<const Field* const> fields, Eigen::Index rows, Eigen::Index cols,
                               Field& result) {
    if (program_.empty()) throw std::logic_error("field expression: evaluated before it was compiled");
    if (fields.size() != field_names_.size())
        throw std::invalid_argument("field expression '" + text_ + "': " + std::to_string(field_names_.size()) +
                                    " fields expected, got " + std::to_string(fields.size()));
    for (std::size_t i = 0; i < fields.size(); ++i)
        if (fields[i] == nullptr || fields[i]->rows() != rows || fields[i]->cols() != cols)
            throw std::invalid_argument("field expression '" + text_ + "': field '" + field_names_[i] + "' is not " +
                                        std::to_string(rows) + " x " + std::to_string(cols));
    // Stack slot i holds a scalar, an input field or work_[i]; an operation on slots i (and
    // i + 1) writes work_[i], coefficient-wise, so reading its own operand in place is safe.
    std::size_t top = 0;
    for (const Instruction& instruction : program_) {
        if (instruction.operation == Operation::constant) {
            slots_[top++] = {.scalar = constants_[instruction.operand], .field = nullptr, .is_scalar = true};
        } else if (instruction.operation == Operation::field) {
            slots_[top++] = {.scalar = 0.0, .field = fields[instruction.operand], .is_scalar = false};
        } else if (is_binary(instruction.operation)) {
            Slot& a = slots_[top - 2];
            const Slot& b = slots_[top - 1];
            Field& out = work_[top - 2];
            if (a.is_scalar && b.is_scalar) {
                a.scalar = apply(instruction.operation, a.scalar, b.scalar);
            } else {
                if (a.is_scalar)
                    assign_binary(instruction.operation, Field::Constant(rows, cols, a.scalar), *b.field, out);
                else if (b.is_scalar)
                    assign_binary(instruction.operation, *a.field, Field::Constant(rows, cols, b.scalar), out);
                else
                    assign_binary(instruction.operation, *a.field, *b.field, out);
                a = {.scalar = 0.0, .field = &out, .is_scalar = false};
            }
            --top;
        } else {
            Slot& a = slots_[top - 1];
            if (a.is_scalar) {
                a.scalar = apply(instruction.operation, a.scalar);
            } else {
                Field& out = work_[top - 1];
                assign_unary(instruction.operation, *a.field, out);
                a.field = &out;
            }
        }
    }
    const Slot& value = slots_[0];
    if (value.is_scalar)
        result.setConstant(rows, cols, value.scalar);
    else
        result = *value.field;
}

std::map<std::string, double> expression_constants(const std::string& names, const std::vector<double>& values,
                                                   const std::string& names_parameter,
                                                   const std::string& values_parameter) {
    std::vector<std::string> list;
    std::string current;
    for (std::size_t i = 0; i <= names.size(); ++i) {
        const char c = i < names.size() ? names[i] : ' ';
        if (c == ',' || std::isspace(static_cast<unsigned char>(c))) {
            if (!current.empty()) list.push_back(current);
            current.clear();
        } else {
            current += c;
        }
    }
    std::map<std::string, double> constants;
    for (std::size_t i = 0; i < list.size(); ++i) {
        const std::string& name = list[i];
        bool valid = is_name_start(name.front()) && name.back() != '.';
        for (std::size_t j = 1; j < name.size(); ++j)
            valid = valid && (is_name_char(name[j]) || (name[j] == '.' && name[j - 1] != '.'));
        if (!valid)
            throw ParameterError(names_parameter, "'" + name +
                                                      "' is not a name (letters, digits, '_' and inner dots, "
                                                      "not starting with a digit)");
        bool reserved = name == "pi";
        for (const Function& function : kFunctions) reserved = reserved || name == function.name;
        if (reserved) throw ParameterError(names_parameter, "'" + name + "' is a function or pi, not a constant");
        if (constants.count(name) != 0) throw ParameterError(names_parameter, "'" + name + "' given twice");
        if (i < values.size()) constants[name] = values[i];
    }
    if (list.size() != values.size())
        throw ParameterError(values_parameter, std::to_string(values.size()) + " values for " +
                                                   std::to_string(list.size()) + " names in " + names_parameter);
    return constants;
}

std::optional<Eigen::Index> first_cell_outside(const Field& field, double minimum) {
    for (Eigen::Index index = 0; index < field.size(); ++index)
        if (!std::isfinite(field(index)) || field(index) < minimum) return index;
    return std::nullopt;
}

std::string describe_cell(const FieldExpression& expression, std::span<const Field* const> fields, const Field& result,
                          Eigen::Index index) {
    const Eigen::Index cols = result.cols();
    std::string text = "cell (" + std::to_string(index / cols) + ", " + std::to_string(index % cols) +
                       ") = " + (std::isnan(result(index)) ? std::string("nan") : format_number(result(index), 6));
    for (std::size_t i = 0; i < fields.size() && i < expression.field_names().size(); ++i)
        text +=
            (i == 0 ? " where " : ", ") + expression.field_names()[i] + " = " + format_number((*fields[i])(index), 6);
    return text;
}

}  // namespace tribosim::numerics
