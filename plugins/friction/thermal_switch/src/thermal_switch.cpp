// friction.thermal_switch: mu_low below, mu_high above the critical contact temperature
// (Paper D).
#include <string>
#include <vector>

#include "tribosim/numerics/field_statistics.hpp"
#include "tribosim/sdk.hpp"

namespace tribosim::friction {
namespace {

class ThermalSwitchFriction : public FrictionLaw {
public:
    static ParameterSchema schema();
    void configure(const Params& params, const Scene& scene) override;
    NodeIo io() const override;
    void run(NodeContext& context) override;

private:
    double critical_temperature_ = 0.0;  // K
    double low_friction_ = 0.1;
    double high_friction_ = 0.4;
    std::vector<std::string> temperature_fields_;
    Field temperature_;  // contact temperature of this pass, kept to avoid reallocation
};

ParameterSchema ThermalSwitchFriction::schema() {
    return ParameterSchema()
        .number("critical_temperature", "K", "temperature above which the boundary layer fails", std::nullopt,
                {0.0, std::numeric_limits<double>::infinity(), true})
        .number("mu_low", "1", "friction coefficient where the boundary layer protects", 0.1, {0.0})
        .number("mu_high", "1", "friction coefficient where the boundary layer failed", 0.4, {0.0})
        .string("body", "whose surface temperature decides: \"both\" (the maximum) or a body name", "both");
}

void ThermalSwitchFriction::configure(const Params& params, const Scene& scene) {
    critical_temperature_ = params.number("critical_temperature");
    low_friction_ = params.number("mu_low");
    high_friction_ = params.number("mu_high");
    if (high_friction_ < low_friction_)
        throw ParameterError("mu_high", "must not be below mu_low (failure of the layer raises friction)");
    temperature_fields_ = numerics::temperature_field_names(scene, params.string("body"), "body");
}

NodeIo ThermalSwitchFriction::io() const {
    std::vector<std::string> optional_reads = temperature_fields_;
    optional_reads.push_back("contact_mask");
    optional_reads.push_back("pressure");
    return {.optional_reads = optional_reads, .writes = {"friction_coefficient"}};
}

void ThermalSwitchFriction::run(NodeContext& context) {
    Field& friction = context.output("friction_coefficient");
    const bool have_temperature = numerics::elementwise_max(context, temperature_fields_, temperature_) > 0;
    if (have_temperature) {
        for (Eigen::Index index = 0; index < friction.size(); ++index)
            friction(index) = temperature_(index) > critical_temperature_ ? high_friction_ : low_friction_;
    } else {
        friction.setConstant(low_friction_);  // first pass of a coupled group: layer intact
    }

    const Field* mask = context.has_field("contact_mask") ? &context.field("contact_mask") : nullptr;
    std::size_t contact_cells = 0, switched_cells = 0;
    double friction_sum = 0.0;
    for (Eigen::Index index = 0; index < friction.size(); ++index) {
        if (mask != nullptr && !numerics::in_contact((*mask)(index))) continue;
        ++contact_cells;
        friction_sum += friction(index);
        if (have_temperature && temperature_(index) > critical_temperature_) ++switched_cells;
    }

    std::optional<double> mean_friction;
    if (context.has_field("pressure")) mean_friction = numerics::weighted_mean(friction, context.field("pressure"));
    if (!mean_friction) mean_friction = contact_cells > 0 ? friction_sum / contact_cells : low_friction_;
    context.set_scalar("mean_friction", *mean_friction);
    context.set_scalar("switched_fraction",
                       contact_cells > 0 ? static_cast<double>(switched_cells) / contact_cells : 0.0);
}

}  // namespace
}  // namespace tribosim::friction

TRIBOSIM_PLUGIN(tribosim::friction::ThermalSwitchFriction, "thermal_switch", "1.0.0",
                "local friction switch mu_low/mu_high at the critical contact temperature (Paper D)")
