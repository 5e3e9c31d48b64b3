// Diffusion-controlled growth of the chemical reaction layer (Bosman 2011, eqs 2-2 and 2-3 in
// corrected form): X = sqrt(2 D(T) C0 t / (W_c rho)), D = D0 exp(-E_a / (R T)), T absolute.
// The thesis gives no values (l.224): every material parameter is required.
#include <cmath>
#include <string>

#include "tribosim/sdk.hpp"

namespace {

constexpr double kGasConstant = 8.314462618;  // J/(mol K)

class DiffusionGrowth final : public tribosim::GrowthModel {
public:
    static tribosim::ParameterSchema schema() {
        return tribosim::ParameterSchema()
            .number("diffusivity_prefactor", "m^2/s", "D0 of the Arrhenius diffusivity D = D0 exp(-E_a/(R T))",
                    std::nullopt, {0.0, 1.0, true})
            .number("activation_energy", "J/mol", "E_a of the diffusivity", std::nullopt, {0.0, 1e7})
            .number("surface_concentration", "kg/m^3", "C0, concentration of the diffusing species at the surface",
                    std::nullopt, {0.0, 1e5, true})
            .number("mass_fraction", "1", "W_c, mass fraction of the diffusing species in the formed compound",
                    std::nullopt, {0.0, 1.0, true})
            .number("compound_density", "kg/m^3", "rho, density of the formed compound", std::nullopt,
                    {0.0, 1e5, true});
    }

    void configure(const tribosim::Params& params, const tribosim::Scene&) override {
        d0_ = params.number("diffusivity_prefactor");
        activation_ = params.number("activation_energy");
        factor_ = 2.0 * params.number("surface_concentration") /
                  (params.number("mass_fraction") * params.number("compound_density"));
    }

    double diffusivity(double temperature) const {
        if (!(temperature > 0.0) || !std::isfinite(temperature))
            throw tribosim::InputError("temperature", "must be an absolute temperature > 0 K");
        return d0_ * std::exp(-activation_ / (kGasConstant * temperature));
    }

    double thickness(double time, double temperature) const override {
        if (!(time >= 0.0)) throw tribosim::InputError("time", "growth time must be non-negative");
        return std::sqrt(factor_ * diffusivity(temperature) * time);
    }

    double time_to_grow(double thickness, double temperature) const override {
        if (!(thickness >= 0.0)) throw tribosim::InputError("thickness", "layer thickness must be non-negative");
        const double rate = factor_ * diffusivity(temperature);  // X^2 per second
        if (!(rate > 0.0)) throw tribosim::InputError("temperature", "no growth (D underflows) at this temperature");
        return thickness * thickness / rate;
    }

private:
    double d0_ = 0.0;
    double activation_ = 0.0;
    double factor_ = 0.0;  // 2 C0 / (W_c rho)
};

}  // namespace

TRIBOSIM_PLUGIN(DiffusionGrowth, "diffusion", "1.0.0",
                "diffusion-controlled layer growth X = sqrt(2 D(T) C0 t/(W_c rho)), D Arrhenius in absolute T")
