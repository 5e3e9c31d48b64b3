#pragma once
// Arithmetic expressions of surface fields, compiled once and evaluated over the whole grid:
// the simplest local laws (a wear coefficient k = k0 exp(-Ea / (R T)), a friction coefficient
// mu = a + b T) written in a workflow without a build step.
//
// Grammar (no comparisons, no assignments):
//   sum     = product { ("+" | "-") product }
//   product = unary { ("*" | "/") unary }
//   unary   = ("-" | "+") unary | power
//   power   = primary [ "^" unary ]           right-associative: 2^3^2 = 2^9; -2^2 = -4
//   primary = number | "pi" | name | function "(" sum { "," sum } ")" | "(" sum ")"
// Functions: sqrt exp log sin cos abs (one argument), min max (two). A name (letters, digits,
// '_', '.' inside: "temperature.pin") is one of the given constants or else a field.
#include <map>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "tribosim/grid.hpp"

namespace tribosim::numerics {

class FieldExpression {
public:
    static constexpr std::size_t kMaxLength = 1000;  // characters
    static constexpr int kMaxNesting = 200;          // parentheses, unary signs and '^' levels

    // Compiles `text` to a postfix program. Throws ParameterError(parameter, ...) naming the
    // expression and the position (1-based character) of the fault.
    FieldExpression(const std::string& text, const std::map<std::string, double>& constants,
                    const std::string& parameter = "expression");
    FieldExpression() = default;

    const std::string& text() const { return text_; }
    // The fields the expression reads, in order of first use; `evaluate` takes them in this order.
    const std::vector<std::string>& field_names() const { return field_names_; }

    // One cell: `values` holds one number per field name.
    double evaluate(std::span<const double> values) const;

    // All cells at once: `fields` (one per field name, each rows x cols) -> `result` (rows x
    // cols). The work arrays are kept: once shaped, a call allocates nothing. Non-finite
    // results (log of a negative field, 1/0) are left for the caller to detect.
    void evaluate(std::span<const Field* const> fields, Eigen::Index rows, Eigen::Index cols, Field& result);

    enum class Operation {
        constant,  // push constants_[operand]
        field,     // push fields[operand]
        negate,
        add,
        subtract,
        multiply,
        divide,
        power,
        minimum,
        maximum,
        square_root,
        exponential,
        logarithm,
        sine,
        cosine,
        absolute,
    };
    struct Instruction {
        Operation operation;
        std::size_t operand = 0;  // index into the constants or the fields
    };
    const std::vector<Instruction>& program() const { return program_; }

private:
    std::string text_;
    std::vector<std::string> field_names_;
    std::vector<double> constants_;
    std::vector<Instruction> program_;
    std::size_t stack_depth_ = 0;  // the most values on the stack at once

    // per stack slot: a scalar, an input field (not copied) or the slot's work array
    struct Slot {
        double scalar = 0.0;
        const Field* field = nullptr;
        bool is_scalar = true;
    };
    std::vector<Slot> slots_;
    std::vector<Field> work_;
};

// The named constants of an expression from a workflow: `names` separated by commas or spaces
// ("k0, Ea, R"), `values` in the same order. Throws ParameterError naming `names_parameter` for
// a bad or repeated name (or one that is a function or pi), `values_parameter` for a count that
// differs.
std::map<std::string, double> expression_constants(const std::string& names, const std::vector<double>& values,
                                                   const std::string& names_parameter = "constant_names",
                                                   const std::string& values_parameter = "constant_values");

// The first cell (row-major index) that is not finite or below `minimum`; nullopt if none.
std::optional<Eigen::Index> first_cell_outside(const Field& field, double minimum);

// "cell (i, j) = value" with the values of the expression's fields there, for error messages.
std::string describe_cell(const FieldExpression& expression, std::span<const Field* const> fields, const Field& result,
                          Eigen::Index index);

}  // namespace tribosim::numerics
