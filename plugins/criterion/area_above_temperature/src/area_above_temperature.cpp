// criterion.area_above_temperature: failed when more than `fraction` of the contact area is
// above the critical temperature (Paper C).
#include <string>
#include <vector>

#include "tribosim/numerics/field_statistics.hpp"
#include "tribosim/sdk.hpp"

namespace tribosim::criterion {
namespace {

class AreaAboveTemperature : public Criterion {
public:
    static ParameterSchema schema();
    void configure(const Params& params, const Scene& scene) override;
    NodeIo io() const override;
    void run(NodeContext& context) override;

private:
    double critical_temperature_ = 0.0;  // K
    double fraction_ = 0.1;
    bool latch_ = true;
    double cell_area_ = 0.0;  // m^2
    std::vector<std::string> temperature_fields_;
    Field temperature_;
    numerics::FailureLatch failure_latch_;
};

ParameterSchema AreaAboveTemperature::schema() {
    return ParameterSchema()
        .number("critical_temperature", "K", "critical temperature of the boundary layer", std::nullopt,
                {0.0, std::numeric_limits<double>::infinity(), true})
        .number("fraction", "1", "contact-area fraction above the critical temperature at which the contact fails", 0.1,
                {0.0, 1.0, true})
        .string("body", "whose surface temperature counts: \"both\" (the maximum) or a body name", "both")
        .boolean("latch", "keep failed = 1 after the first failed increment of a run", true);
}

void AreaAboveTemperature::configure(const Params& params, const Scene& scene) {
    critical_temperature_ = params.number("critical_temperature");
    fraction_ = params.number("fraction");
    latch_ = params.boolean("latch");
    cell_area_ = scene.grid.cell_area();
    temperature_fields_ = numerics::temperature_field_names(scene, params.string("body"), "body");
    failure_latch_ = {};
}

NodeIo AreaAboveTemperature::io() const {
    std::vector<std::string> reads = temperature_fields_;
    reads.push_back("contact_mask");
    return {.reads = reads};
}

void AreaAboveTemperature::run(NodeContext& context) {
    numerics::elementwise_max(context, temperature_fields_, temperature_);
    const Field& mask = context.field("contact_mask");
    numerics::ThresholdCount count = numerics::count_above(temperature_, &mask, critical_temperature_);
    double max_temperature = count.maximum;
    if (count.cells == 0) {
        context.warn("no cell in contact: area fraction above the critical temperature is 0");
        max_temperature = temperature_.maxCoeff();
    }
    const double area_fraction = count.fraction_above();
    const bool failed_now = area_fraction > fraction_;
    const bool latched = failure_latch_.update(context.increment(), failed_now);
    context.set_scalar("failed", (latch_ ? latched : failed_now) ? 1.0 : 0.0);
    context.set_scalar("margin", fraction_ - area_fraction);
    context.set_scalar("area_fraction_above", area_fraction);
    context.set_scalar("contact_area_above", static_cast<double>(count.above) * cell_area_);
    context.set_scalar("max_temperature", max_temperature);
    context.set_scalar("first_failed_increment", failure_latch_.first_failed_increment());
}

}  // namespace
}  // namespace tribosim::criterion

TRIBOSIM_PLUGIN(tribosim::criterion::AreaAboveTemperature, "area_above_temperature", "1.0.0",
                "failed when more than a fraction of the contact area exceeds the critical temperature (Paper C)")
