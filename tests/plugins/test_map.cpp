// thermal.test_map and friction.test_map: two affine maps iterated as a coupled group,
//   temperature = t0 + a * mean(mu),   mu = m0 + b * mean(temperature),
// whose fixed point converges when |a b| < 1 (kernel tests only). Built twice with
// TEST_MAP_KIND = 1 (thermal) or 2 (friction).
#include "tribosim/sdk.hpp"

namespace {
#if TEST_MAP_KIND == 1
using Base = tribosim::ThermalModel;
#define TEST_MAP_IN "friction_coefficient"
#define TEST_MAP_OUT "temperature.lower"
#else
using Base = tribosim::FrictionLaw;
#define TEST_MAP_IN "temperature.lower"
#define TEST_MAP_OUT "friction_coefficient"
#endif

class AffineMap final : public Base {
public:
    static tribosim::ParameterSchema schema() {
        return tribosim::ParameterSchema()
            .number("offset", "1", "value at zero input", 0.0)
            .number("slope", "1", "change per unit input", 0.0)
            .number("initial_input", "1", "input used before the other map ran", 0.0);
    }
    void configure(const tribosim::Params& params, const tribosim::Scene&) override {
        offset_ = params.number("offset");
        slope_ = params.number("slope");
        initial_ = params.number("initial_input");
    }
    tribosim::NodeIo io() const override { return {{"pressure"}, {TEST_MAP_IN}, {}, {TEST_MAP_OUT}, {}}; }
    void run(tribosim::NodeContext& context) override {
        double input = context.has_field(TEST_MAP_IN) ? context.field(TEST_MAP_IN).mean() : initial_;
        context.output(TEST_MAP_OUT).setConstant(offset_ + slope_ * input);
        context.set_scalar("value", offset_ + slope_ * input);
    }

private:
    double offset_ = 0, slope_ = 0, initial_ = 0;
};
}  // namespace

#if TEST_MAP_KIND == 1
TRIBOSIM_PLUGIN(AffineMap, "test_map", "1.0.0", "affine map of mean friction (test)")
#else
TRIBOSIM_PLUGIN(AffineMap, "test_map", "1.0.0", "affine map of mean temperature (test)")
#endif
