// Hardness of a nano-crystalline surface layer over a bulk: the curve fits of the thesis
// (Bosman 2011, Fig. 4-4; H in GPa, z in nm as printed), bulk value below the layer, Tabor
// conversion to yield stress.
#include <cmath>
#include <stdexcept>
#include <string>

#include "tribosim/sdk.hpp"

namespace tribosim::hardness_profiles {
namespace {

enum class NcCurve { monotone, a, b, c };

// H (GPa) of a curve at z (nm), exactly as printed in the thesis.
inline double nc_curve_gpa(NcCurve curve, double z_nm) {
    switch (curve) {
        case NcCurve::monotone: return 6.0 + std::pow(1.0 - std::erf(z_nm / 400.0), 4);
        case NcCurve::a:
            return 13.0 + z_nm / 400.0 - 16.0 * std::atan(z_nm / 700.0 - 1.0) - 12.0 * std::erf(z_nm / 700.0 + 0.2);
        case NcCurve::b: return 2.5 + std::log(0.75 * z_nm) - z_nm / 400.0;
        case NcCurve::c: return 1.2 + std::log(z_nm) - z_nm / 500.0;
    }
    return 0.0;
}

class NcLayerHardness final : public tribosim::HardnessProfile {
public:
    static tribosim::ParameterSchema schema() {
        return tribosim::ParameterSchema()
            .string("curve", "thesis Fig. 4-4 fit: monotone, A, B or C", "B", {"monotone", "A", "B", "C"})
            .number("layer_thickness", "m", "thickness of the NC layer; bulk hardness below", 1e-6, {0.0, 1.0, true})
            .number("bulk_hardness", "Pa", "hardness below the layer (AISI 52100: 6.6 GPa)", 6.6e9, {0.0, 1e12, true})
            .number("tabor_factor", "1", "c in H = c * yield_stress (Tabor)", 3.0, {0.0, 1e3, true})
            .number("minimum_depth", "m", "depth below which the curve is held constant (ln z diverges at 0)", 1e-9,
                    {0.0, 1e-6, true})
            .number("minimum_hardness", "Pa", "the curve must stay above this inside the layer", 0.5e9,
                    {0.0, 1e12, true});
    }

    void configure(const tribosim::Params& params, const tribosim::Scene&) override {
        const std::string& name = params.string("curve");
        curve_ = name == "monotone" ? NcCurve::monotone
                 : name == "A"      ? NcCurve::a
                 : name == "B"      ? NcCurve::b
                                    : NcCurve::c;
        layer_thickness_ = params.number("layer_thickness");
        bulk_hardness_ = params.number("bulk_hardness");
        tabor_factor_ = params.number("tabor_factor");
        minimum_depth_ = params.number("minimum_depth");
        if (minimum_depth_ >= layer_thickness_)
            throw tribosim::ParameterError("minimum_depth", "must be smaller than layer_thickness");
        // The printed fits are meant for their measured range only: reject a layer over which
        // the fit falls below a physical hardness (curve A turns negative at 863 nm).
        const double minimum = params.number("minimum_hardness");
        const int samples = 2000;
        for (int s = 0; s <= samples; ++s) {
            const double depth = minimum_depth_ + (layer_thickness_ - minimum_depth_) * s / samples;
            const double value = hardness(depth);
            if (!(value >= minimum))
                throw tribosim::ParameterError(
                    "layer_thickness", "curve " + name + " falls to " + std::to_string(value / 1e9) + " GPa at depth " +
                                           std::to_string(depth * 1e9) +
                                           " nm, below minimum_hardness; use a thinner layer");
        }
    }

    double hardness(double depth) const override {
        if (!(depth >= 0.0)) throw std::invalid_argument("hardness profile queried at negative depth");
        if (depth > layer_thickness_) return bulk_hardness_;
        // ln z of curves B and C diverges at the surface: hold their value above minimum_depth
        const bool logarithmic = curve_ == NcCurve::b || curve_ == NcCurve::c;
        const double clamped = logarithmic && depth < minimum_depth_ ? minimum_depth_ : depth;
        return 1e9 * nc_curve_gpa(curve_, clamped / 1e-9);
    }
    double yield_stress(double depth) const override { return hardness(depth) / tabor_factor_; }

private:
    NcCurve curve_ = NcCurve::b;
    double layer_thickness_ = 1e-6;
    double bulk_hardness_ = 6.6e9;
    double tabor_factor_ = 3.0;
    double minimum_depth_ = 1e-9;
};

}  // namespace
}  // namespace tribosim::hardness_profiles

TRIBOSIM_PLUGIN(tribosim::hardness_profiles::NcLayerHardness, "nc_layer", "1.0.0",
                "nano-crystalline layer hardness vs depth (thesis Fig. 4-4 curves) over a bulk")
