// Parabolic growth of the chemical reaction layer, X = K(T) sqrt(t), with an Arrhenius rate
// constant K = K_inf exp(-Q / (R T)), T absolute (Bosman 2011, eqs 2-3, 2-4; the default is a
// least-squares fit of ln K against 1/T to Table 4-2, see README).
#include <cmath>
#include <string>

#include "tribosim/numerics/layer_growth.hpp"
#include "tribosim/sdk.hpp"

namespace {

constexpr double kGasConstant = 8.314462618;  // J/(mol K)

class ArrheniusGrowth final : public tribosim::GrowthModel {
public:
    static tribosim::ParameterSchema schema() {
        return tribosim::ParameterSchema()
            .number("rate_constant_limit", "m/s^0.5",
                    "K_inf, the growth coefficient as T -> infinity (fit of Table 4-2)", 2.4496e-8, {0.0, 1.0, true})
            .number("activation_energy", "J/mol", "Q in K = K_inf exp(-Q/(R T)) (fit of Table 4-2)", 6068.2,
                    {0.0, 1e7});
    }

    void configure(const tribosim::Params& params, const tribosim::Scene&) override {
        k_inf_ = params.number("rate_constant_limit");
        q_ = params.number("activation_energy");
    }

    double rate_constant(double temperature) const {
        if (!(temperature > 0.0) || !std::isfinite(temperature))
            throw tribosim::InputError("temperature", "must be an absolute temperature > 0 K");
        return k_inf_ * std::exp(-q_ / (kGasConstant * temperature));
    }

    double thickness(double time, double temperature) const override {
        return tribosim::numerics::parabolic_thickness(rate_constant(temperature), time);
    }

    double time_to_grow(double thickness, double temperature) const override {
        return tribosim::numerics::parabolic_time_to_grow(rate_constant(temperature), thickness);
    }

private:
    double k_inf_ = 0.0;
    double q_ = 0.0;
};

}  // namespace

TRIBOSIM_PLUGIN(ArrheniusGrowth, "arrhenius", "1.0.0",
                "parabolic layer growth X = K sqrt(t) with K = K_inf exp(-Q/(R T)), T absolute")
