// Depth-independent hardness / yield stress (Tabor: H = c sigma_y).
#include <stdexcept>
#include <string>

#include "tribosim/sdk.hpp"

namespace tribosim::hardness_profiles {
namespace {

class ConstantHardness final : public tribosim::HardnessProfile {
public:
    static tribosim::ParameterSchema schema() {
        return tribosim::ParameterSchema()
            .number("hardness", "Pa", "indentation hardness H (give this or yield_stress)", 0.0, {0.0})
            .number("yield_stress", "Pa", "uniaxial yield stress (give this or hardness)", 0.0, {0.0})
            .number("tabor_factor", "1", "c in H = c * yield_stress (Tabor)", 3.0, {0.0, 1e3, true});
    }

    void configure(const tribosim::Params& params, const tribosim::Scene&) override {
        const double hardness = params.number("hardness");
        const double yield = params.number("yield_stress");
        const double factor = params.number("tabor_factor");
        if ((hardness > 0.0) == (yield > 0.0))
            throw tribosim::ParameterError("hardness", "give exactly one of hardness and yield_stress (> 0)");
        hardness_ = hardness > 0.0 ? hardness : factor * yield;
        yield_ = yield > 0.0 ? yield : hardness / factor;
    }

    double hardness(double depth) const override {
        check(depth);
        return hardness_;
    }
    double yield_stress(double depth) const override {
        check(depth);
        return yield_;
    }

private:
    static void check(double depth) {
        if (!(depth >= 0.0)) throw std::invalid_argument("hardness profile queried at negative depth");
    }
    double hardness_ = 0.0;
    double yield_ = 0.0;
};

}  // namespace
}  // namespace tribosim::hardness_profiles

TRIBOSIM_PLUGIN(tribosim::hardness_profiles::ConstantHardness, "constant", "1.0.0",
                "depth-independent hardness and yield stress (H = c sigma_y)")
