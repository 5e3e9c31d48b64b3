// friction.constant: a uniform friction coefficient (Paper C, mu = 0.1).
#include "tribosim/sdk.hpp"

namespace tribosim::friction {
namespace {

class ConstantFriction : public FrictionLaw {
public:
    static ParameterSchema schema();
    void configure(const Params& params, const Scene& scene) override;
    NodeIo io() const override;
    void run(NodeContext& context) override;

private:
    double friction_ = 0.1;
};

ParameterSchema ConstantFriction::schema() {
    return ParameterSchema().number("mu", "1", "coefficient of friction", 0.1, {0.0});
}

void ConstantFriction::configure(const Params& params, const Scene&) {
    friction_ = params.number("mu");
}

NodeIo ConstantFriction::io() const {
    return {.writes = {"friction_coefficient"}};
}

void ConstantFriction::run(NodeContext& context) {
    context.output("friction_coefficient").setConstant(friction_);
    context.set_scalar("mean_friction", friction_);
}

}  // namespace
}  // namespace tribosim::friction

TRIBOSIM_PLUGIN(tribosim::friction::ConstantFriction, "constant", "1.0.0", "uniform coefficient of friction")
