#include "constant.hpp"

namespace tribosim::friction {

ParameterSchema ConstantFriction::schema() {
    return ParameterSchema().number("mu", "1", "coefficient of friction", 0.1, {0.0});
}

void ConstantFriction::configure(const Params& params, const Scene&) { friction_ = params.number("mu"); }

NodeIo ConstantFriction::io() const {
    NodeIo io;
    io.writes = {"friction_coefficient"};
    return io;
}

void ConstantFriction::run(NodeContext& context) {
    context.output("friction_coefficient").setConstant(friction_);
    context.set_scalar("mean_friction", friction_);
}

}  // namespace tribosim::friction

TRIBOSIM_PLUGIN(tribosim::friction::ConstantFriction, "constant", "1.0.0",
                "uniform coefficient of friction")
