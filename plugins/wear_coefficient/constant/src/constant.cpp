// wear_coefficient.constant: a uniform wear coefficient k for wear laws of the Archard shape.
#include "tribosim/sdk.hpp"

namespace {

class ConstantCoefficient final : public tribosim::WearCoefficient {
public:
    static tribosim::ParameterSchema schema() {
        return tribosim::ParameterSchema().number("coefficient", "m^2/N", "specific wear rate k", std::nullopt, {0.0});
    }
    void configure(const tribosim::Params& params, const tribosim::Scene&) override {
        coefficient_ = params.number("coefficient");
    }
    void evaluate(const tribosim::NodeContext& context, tribosim::Field& coefficient) const override {
        const tribosim::Grid& grid = context.scene().grid;
        coefficient.setConstant(grid.nx, grid.ny, coefficient_);
    }

private:
    double coefficient_ = 0.0;
};

}  // namespace

TRIBOSIM_PLUGIN(ConstantCoefficient, "constant", "1.0.0", "uniform wear coefficient k (m^2/N)")
