// wear_coefficient.expression: a local wear coefficient k(x, y) written as an expression of
// fields and constants in the workflow (e.g. an Arrhenius law on the flash temperature),
// compiled once and evaluated over the whole grid (tribosim/numerics/field_expression.hpp).
#include <string>
#include <vector>

#include "tribosim/numerics/field_expression.hpp"
#include "tribosim/sdk.hpp"

namespace {

class ExpressionCoefficient final : public tribosim::WearCoefficient {
public:
    static tribosim::ParameterSchema schema() {
        return tribosim::ParameterSchema()
            .string("expression",
                    "specific wear rate k in m^2/N as an expression of fields and constants, e.g. "
                    "\"k0 * exp(-Ea / (R * temperature.pin))\"")
            .string("constant_names", "names of the constants in the expression, separated by commas", "")
            .number_list("constant_values", "SI",
                         "values of the constants in the order of constant_names, each in its SI unit "
                         "(\"$name\" takes a workflow parameter)",
                         std::vector<double>{});
    }
    void configure(const tribosim::Params& params, const tribosim::Scene&) override {
        const auto constants = tribosim::numerics::expression_constants(params.string("constant_names"),
                                                                        params.number_list("constant_values"));
        expression_ = tribosim::numerics::FieldExpression(params.string("expression"), constants, "expression");
        fields_.assign(expression_.field_names().size(), nullptr);
    }
    std::vector<std::string> reads() const override { return expression_.field_names(); }
    void evaluate(const tribosim::NodeContext& context, tribosim::Field& coefficient) const override {
        const tribosim::Grid& grid = context.scene().grid;
        for (std::size_t i = 0; i < fields_.size(); ++i) fields_[i] = &context.field(expression_.field_names()[i]);
        expression_.evaluate(fields_, grid.nx, grid.ny, coefficient);
        // a wear rate is >= 0 (Archard 1953); a NaN or a negative k would wear material back on
        if (const auto bad = tribosim::numerics::first_cell_outside(coefficient, 0.0))
            throw tribosim::ParameterError(
                "expression", "the wear coefficient '" + expression_.text() + "' is negative or not finite at " +
                                  tribosim::numerics::describe_cell(expression_, fields_, coefficient, *bad));
    }

private:
    // evaluate() is const for the wear law; the compiled program's work arrays and the field
    // pointers are scratch state, reused on every call
    mutable tribosim::numerics::FieldExpression expression_;
    mutable std::vector<const tribosim::Field*> fields_;
};

}  // namespace

TRIBOSIM_PLUGIN(ExpressionCoefficient, "expression", "1.0.0",
                "wear coefficient k (m^2/N) as an expression of fields and constants, e.g. an Arrhenius law")
