// criterion.max_temperature: Blok's criterion, failed when the maximum contact temperature
// exceeds the critical temperature.
#include <string>
#include <vector>

#include "tribosim/numerics/field_statistics.hpp"
#include "tribosim/sdk.hpp"

namespace tribosim::criterion {
namespace {

class MaxTemperature : public Criterion {
public:
    static ParameterSchema schema();
    void configure(const Params& params, const Scene& scene) override;
    NodeIo io() const override;
    void run(NodeContext& context) override;

private:
    double critical_temperature_ = 0.0;  // K
    bool latch_ = true;
    std::vector<std::string> temperature_fields_;
    Field temperature_;
    numerics::FailureLatch failure_latch_;
};

ParameterSchema MaxTemperature::schema() {
    return ParameterSchema()
        .number("critical_temperature", "K", "critical temperature of the boundary layer", std::nullopt,
                {0.0, std::numeric_limits<double>::infinity(), true})
        .string("body", "whose surface temperature counts: \"both\" (the maximum) or a body name", "both")
        .boolean("latch", "keep failed = 1 after the first failed increment of a run", true);
}

void MaxTemperature::configure(const Params& params, const Scene& scene) {
    critical_temperature_ = params.number("critical_temperature");
    latch_ = params.boolean("latch");
    temperature_fields_ = numerics::temperature_field_names(scene, params.string("body"), "body");
    failure_latch_ = {};
}

NodeIo MaxTemperature::io() const {
    std::vector<std::string> reads = temperature_fields_;
    reads.push_back("contact_mask");
    return {.reads = reads};
}

void MaxTemperature::run(NodeContext& context) {
    numerics::elementwise_max(context, temperature_fields_, temperature_);
    const Field& mask = context.field("contact_mask");
    numerics::ThresholdCount count = numerics::count_above(temperature_, &mask, critical_temperature_);
    double max_temperature = count.maximum;
    if (count.cells == 0) {
        context.warn("no cell in contact: maximum taken over the whole surface");
        max_temperature = temperature_.maxCoeff();
    }
    const bool failed_now = max_temperature > critical_temperature_;
    const bool latched = failure_latch_.update(context.increment(), failed_now);
    context.set_scalar("failed", (latch_ ? latched : failed_now) ? 1.0 : 0.0);
    context.set_scalar("margin", critical_temperature_ - max_temperature);
    context.set_scalar("max_temperature", max_temperature);
    context.set_scalar("first_failed_increment", failure_latch_.first_failed_increment());
}

}  // namespace
}  // namespace tribosim::criterion

TRIBOSIM_PLUGIN(tribosim::criterion::MaxTemperature, "max_temperature", "1.0.0",
                "Blok: failed when the maximum contact temperature exceeds the critical temperature")
