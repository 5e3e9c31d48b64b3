// friction.expression: a local coefficient of friction mu(x, y) written as an expression of
// fields and constants in the workflow (e.g. mu = a + b T on the surface temperature), compiled
// once and evaluated over the whole grid (tribosim/numerics/field_expression.hpp).
#include <algorithm>
#include <string>
#include <vector>

#include "tribosim/numerics/field_expression.hpp"
#include "tribosim/numerics/field_statistics.hpp"
#include "tribosim/sdk.hpp"

namespace tribosim::friction {
namespace {

class ExpressionFriction : public FrictionLaw {
public:
    static ParameterSchema schema();
    void configure(const Params& params, const Scene& scene) override;
    NodeIo io() const override;
    void run(NodeContext& context) override;

private:
    numerics::FieldExpression expression_;
    std::vector<const Field*> fields_;  // the expression's fields in this pass
};

ParameterSchema ExpressionFriction::schema() {
    return ParameterSchema()
        .string("expression",
                "coefficient of friction mu (dimensionless) as an expression of fields and constants, e.g. "
                "\"mu0 + b * (temperature.pin - 293.15)\"")
        .string("constant_names", "names of the constants in the expression, separated by commas", "")
        .number_list("constant_values", "SI",
                     "values of the constants in the order of constant_names, each in its SI unit "
                     "(\"$name\" takes a workflow parameter)",
                     std::vector<double>{});
}

void ExpressionFriction::configure(const Params& params, const Scene&) {
    const auto constants =
        numerics::expression_constants(params.string("constant_names"), params.number_list("constant_values"));
    expression_ = numerics::FieldExpression(params.string("expression"), constants, "expression");
    if (std::find(expression_.field_names().begin(), expression_.field_names().end(), "friction_coefficient") !=
        expression_.field_names().end())
        throw ParameterError("expression", "friction_coefficient is what this law writes; it cannot read it");
    fields_.assign(expression_.field_names().size(), nullptr);
}

NodeIo ExpressionFriction::io() const {
    std::vector<std::string> optional_reads;
    for (const char* name : {"pressure", "contact_mask"})  // for the mean over the contact
        if (std::find(expression_.field_names().begin(), expression_.field_names().end(), name) ==
            expression_.field_names().end())
            optional_reads.push_back(name);
    return {.reads = expression_.field_names(), .optional_reads = optional_reads, .writes = {"friction_coefficient"}};
}

void ExpressionFriction::run(NodeContext& context) {
    const Grid& grid = context.scene().grid;
    for (std::size_t i = 0; i < fields_.size(); ++i) fields_[i] = &context.field(expression_.field_names()[i]);
    Field& friction = context.output("friction_coefficient");
    expression_.evaluate(fields_, grid.nx, grid.ny, friction);
    if (const auto bad = numerics::first_cell_outside(friction, 0.0))
        throw ParameterError("expression", "the coefficient of friction '" + expression_.text() +
                                               "' is negative or not finite at " +
                                               numerics::describe_cell(expression_, fields_, friction, *bad));

    // overall coefficient: load-weighted sum(mu p) / sum(p) as friction.thermal_switch; without a
    // pressure the mean over the contact cells, or over the grid without a contact mask
    std::optional<double> mean_friction;
    if (context.has_field("pressure")) mean_friction = numerics::weighted_mean(friction, context.field("pressure"));
    if (!mean_friction) {
        const Field* mask = context.has_field("contact_mask") ? &context.field("contact_mask") : nullptr;
        std::size_t cells = 0;
        double sum = 0.0;
        for (Eigen::Index index = 0; index < friction.size(); ++index) {
            if (mask != nullptr && !numerics::in_contact((*mask)(index))) continue;
            ++cells;
            sum += friction(index);
        }
        mean_friction = cells > 0 ? sum / cells : friction.mean();
    }
    context.set_scalar("mean_friction", *mean_friction);
}

}  // namespace
}  // namespace tribosim::friction

TRIBOSIM_PLUGIN(tribosim::friction::ExpressionFriction, "expression", "1.0.0",
                "coefficient of friction mu(x, y) as an expression of fields and constants")
