// criterion.max_pressure: fails when the maximum contact pressure exceeds a limit (for example
// the hardness), margin = (limit - max p) / limit. Built out of tree against the installed SDK.
#include "tribosim/sdk.hpp"

namespace {

class MaxPressure final : public tribosim::Criterion {
public:
    static tribosim::ParameterSchema schema() {
        return tribosim::ParameterSchema().number("limit", "Pa", "pressure above which the contact fails", std::nullopt,
                                                  {0.0, 1e12, true});
    }
    void configure(const tribosim::Params& params, const tribosim::Scene&) override { limit_ = params.number("limit"); }
    tribosim::NodeIo io() const override { return {.reads = {"pressure"}}; }
    void run(tribosim::NodeContext& context) override {
        const double max_pressure = context.field("pressure").maxCoeff();
        context.set_scalar("failed", max_pressure > limit_ ? 1.0 : 0.0);
        context.set_scalar("margin", (limit_ - max_pressure) / limit_);
        context.set_scalar("max_pressure", max_pressure);
    }

private:
    double limit_ = 0.0;
};

}  // namespace

TRIBOSIM_PLUGIN(MaxPressure, "max_pressure", "1.0.0", "fails when the maximum contact pressure exceeds a limit")
