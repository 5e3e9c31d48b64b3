// criterion.friction_above: failed when the overall friction sum(mu p)/sum(p) exceeds a limit
// (Paper D, 0.15).
#include "tribosim/numerics/field_statistics.hpp"
#include "tribosim/sdk.hpp"

namespace tribosim::criterion {
namespace {

class FrictionAbove : public Criterion {
public:
    static ParameterSchema schema();
    void configure(const Params& params, const Scene& scene) override;
    NodeIo io() const override;
    void run(NodeContext& context) override;

private:
    double friction_limit_ = 0.15;
    bool latch_ = true;
    numerics::FailureLatch failure_latch_;
};

ParameterSchema FrictionAbove::schema() {
    return ParameterSchema()
        .number("friction", "1", "overall friction coefficient above which the contact fails", 0.15,
                {0.0, std::numeric_limits<double>::infinity(), true})
        .boolean("latch", "keep failed = 1 after the first failed increment of a run", true);
}

void FrictionAbove::configure(const Params& params, const Scene&) {
    friction_limit_ = params.number("friction");
    latch_ = params.boolean("latch");
    failure_latch_ = {};
}

NodeIo FrictionAbove::io() const {
    return {.reads = {"friction_coefficient", "pressure"}};
}

void FrictionAbove::run(NodeContext& context) {
    const Field& friction = context.field("friction_coefficient");
    std::optional<double> overall = numerics::weighted_mean(friction, context.field("pressure"));
    if (!overall) {
        context.warn("no load: overall friction taken as the mean of the friction field");
        overall = friction.mean();
    }
    const bool failed_now = *overall > friction_limit_;
    const bool latched = failure_latch_.update(context.increment(), failed_now);
    context.set_scalar("failed", (latch_ ? latched : failed_now) ? 1.0 : 0.0);
    context.set_scalar("margin", friction_limit_ - *overall);
    context.set_scalar("overall_friction", *overall);
    context.set_scalar("first_failed_increment", failure_latch_.first_failed_increment());
}

}  // namespace
}  // namespace tribosim::criterion

TRIBOSIM_PLUGIN(tribosim::criterion::FrictionAbove, "friction_above", "1.0.0",
                "failed when the overall friction coefficient exceeds a limit (Paper D, 0.15)")
