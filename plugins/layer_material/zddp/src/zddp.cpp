// Properties of a ZDDP chemical reaction layer against pressure and temperature (Bosman 2011,
// Ch. 4.3 eq. 4-2 and Fig. 4-7; Paper E eq. 22; Paper G eq. 9, Fig. 3, Fig. 5; Paper H eq. 5):
//   anvil effect  E(p) = min(E0 + s (p - p_th)+, E_max),
//   yield stress  constant sigma_y0; or sigma_y0 + alpha p_h (hydrostatic, Ch. 4.3 / Paper E);
//                 or sigma_y0 + alpha (p - p_th)+ (threshold, continuous form of Papers G/H);
//                 or sigma_y0 + alpha p for p > p_th (threshold_jump, as printed in Papers G/H),
//   softening     E and sigma_y times C_E(T), C_y(T): off, a table, or the arctan form.
// p is the local contact pressure (compression positive), T the local temperature (K).
#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "tribosim/sdk.hpp"

namespace {

enum class YieldForm { constant, hydrostatic, threshold, threshold_jump };
enum class Softening { none, table, arctan };

YieldForm yield_form_of(const std::string& name) {
    if (name == "hydrostatic") return YieldForm::hydrostatic;
    if (name == "threshold") return YieldForm::threshold;
    if (name == "threshold_jump") return YieldForm::threshold_jump;
    return YieldForm::constant;
}

// C(T) = C_inf + (1 - C_inf) [pi/2 - atan((T - T_t)/w)] / [pi/2 - atan((T_ref - T_t)/w)]
struct ArctanSoftening {
    double transition = 0.0;  // K
    double width = 0.0;       // K
    double residual = 0.0;    // C_inf
    double reference = 0.0;   // K, C(reference) = 1
    double operator()(double t) const {
        const double half_pi = 0.5 * std::numbers::pi;
        return residual + (1.0 - residual) * (half_pi - std::atan((t - transition) / width)) /
                              (half_pi - std::atan((reference - transition) / width));
    }
};

class ZddpLayer final : public tribosim::LayerMaterial {
public:
    static tribosim::ParameterSchema schema() {
        return tribosim::ParameterSchema()
            .number("youngs_modulus", "Pa",
                    "E0, modulus below the anvil threshold (Ch. 4.1: 80 GPa; mild test 35-45 GPa)", 80e9,
                    {0.0, 1e12, true})
            .number("poisson_ratio", "1", "Poisson ratio of the layer (Table 3-2, Paper H)", 0.3, {-1.0, 0.5, true})
            .number("anvil_slope", "1", "s in E = E0 + s (p - p_th) above the threshold (Fig. 4-7: 35; 0: off)", 35.0,
                    {0.0, 1e3})
            .number("anvil_threshold", "Pa", "p_th of the anvil effect (Paper G: H0 = 2 GPa)", 2e9, {0.0, 1e12})
            .number("max_youngs_modulus", "Pa", "E_max, cap of the anvil effect (Paper H: 120 GPa)", 120e9,
                    {0.0, 1e12, true})
            .number("yield_stress", "Pa", "sigma_y0 (Ch. 4.1: 0.7 GPa; Ch. 4.3: 0.5 GPa)", 0.7e9, {0.0, 1e12, true})
            .string("yield_form", "pressure dependence of the yield stress", "constant",
                    {"constant", "hydrostatic", "threshold", "threshold_jump"})
            .number("yield_pressure_coefficient", "1",
                    "alpha: slope of the yield stress against p_h (hydrostatic) or p (threshold forms)", 0.1,
                    {0.0, 10.0})
            .number("yield_threshold", "Pa", "p_th of the threshold yield forms (Papers G/H: 2 GPa)", 2e9, {0.0, 1e12})
            .string("softening",
                    "temperature softening of E and sigma_y: none, table or arctan (values not in the "
                    "thesis text: give their source)",
                    "none", {"none", "table", "arctan"})
            .number_list("softening_temperatures", "K", "table: temperatures, strictly increasing",
                         std::vector<double>{}, {0.0, 1e4, true})
            .number_list("softening_youngs_factors", "1", "table: C_E at each temperature", std::vector<double>{},
                         {0.0, 10.0})
            .number_list("softening_yield_factors", "1", "table: C_y at each temperature", std::vector<double>{},
                         {0.0, 10.0})
            .string("softening_outside_table", "table: a temperature outside it is an error, or clamped", "error",
                    {"error", "clamp"})
            .number("softening_reference_temperature", "K", "arctan: temperature where C = 1 (24 C)", 297.15,
                    {0.0, 1e4, true})
            .number("youngs_softening_transition", "K", "arctan: transition temperature T_t of C_E (required)", 0.0,
                    {0.0, 1e4})
            .number("youngs_softening_width", "K", "arctan: width w of C_E (required)", 0.0, {0.0, 1e4})
            .number("youngs_softening_residual", "1", "arctan: C_E at high temperature", 0.0, {0.0, 1.0})
            .number("yield_softening_transition", "K", "arctan: transition temperature T_t of C_y (required)", 0.0,
                    {0.0, 1e4})
            .number("yield_softening_width", "K", "arctan: width w of C_y (required)", 0.0, {0.0, 1e4})
            .number("yield_softening_residual", "1", "arctan: C_y at high temperature", 0.0, {0.0, 1.0});
    }

    void configure(const tribosim::Params& params, const tribosim::Scene&) override {
        e0_ = params.number("youngs_modulus");
        nu_ = params.number("poisson_ratio");
        if (!(nu_ < 0.5))
            throw tribosim::ParameterError("poisson_ratio",
                                           "must be below 0.5 (an incompressible layer has no Lame lambda)");
        slope_ = params.number("anvil_slope");
        threshold_ = params.number("anvil_threshold");
        e_max_ = params.number("max_youngs_modulus");
        if (e_max_ < e0_) throw tribosim::ParameterError("max_youngs_modulus", "must not be below youngs_modulus");
        yield0_ = params.number("yield_stress");
        form_ = yield_form_of(params.string("yield_form"));
        alpha_ = params.number("yield_pressure_coefficient");
        yield_threshold_ = params.number("yield_threshold");
        const std::string& softening = params.string("softening");
        softening_ = softening == "table"    ? Softening::table
                     : softening == "arctan" ? Softening::arctan
                                             : Softening::none;
        if (softening_ == Softening::table) configure_table(params);
        if (softening_ == Softening::arctan) configure_arctan(params);
    }

    tribosim::LayerProperties properties(double pressure, double temperature) const override {
        if (!(pressure >= 0.0) || !std::isfinite(pressure))
            throw tribosim::InputError("pressure", "layer_material.zddp needs a finite contact pressure >= 0");
        double c_e = 1.0, c_y = 1.0;
        softening_factors(temperature, c_e, c_y);
        tribosim::LayerProperties out;
        const double over = pressure > threshold_ ? pressure - threshold_ : 0.0;
        out.youngs_modulus = c_e * std::min(e0_ + slope_ * over, e_max_);
        out.poisson_ratio = nu_;
        switch (form_) {
            case YieldForm::constant: out.yield_stress = yield0_; break;
            case YieldForm::hydrostatic:
                out.yield_stress = yield0_;
                out.hydrostatic_yield_slope = alpha_;
                break;
            case YieldForm::threshold:
                out.yield_stress = yield0_ + alpha_ * (pressure > yield_threshold_ ? pressure - yield_threshold_ : 0.0);
                break;
            case YieldForm::threshold_jump:
                out.yield_stress = yield0_ + (pressure > yield_threshold_ ? alpha_ * pressure : 0.0);
                break;
        }
        out.yield_stress *= c_y;
        out.hydrostatic_yield_slope *= c_y;
        return out;
    }

private:
    void configure_table(const tribosim::Params& params) {
        temperatures_ = params.number_list("softening_temperatures");
        youngs_factors_ = params.number_list("softening_youngs_factors");
        yield_factors_ = params.number_list("softening_yield_factors");
        clamp_ = params.string("softening_outside_table") == "clamp";
        if (temperatures_.size() < 2)
            throw tribosim::ParameterError("softening_temperatures",
                                           "softening: table needs at least two temperatures");
        for (std::size_t i = 1; i < temperatures_.size(); ++i)
            if (!(temperatures_[i] > temperatures_[i - 1]))
                throw tribosim::ParameterError("softening_temperatures",
                                               "must be strictly increasing (entry " + std::to_string(i) + ")");
        const auto check = [&](const std::vector<double>& factors, const char* key) {
            if (factors.size() != temperatures_.size())
                throw tribosim::ParameterError(
                    key, "needs one entry per softening temperature (" + std::to_string(temperatures_.size()) + ")");
            for (double f : factors)
                if (!(f >= 0.0)) throw tribosim::ParameterError(key, "factors must be non-negative");
        };
        check(youngs_factors_, "softening_youngs_factors");
        check(yield_factors_, "softening_yield_factors");
    }

    void configure_arctan(const tribosim::Params& params) {
        const double reference = params.number("softening_reference_temperature");
        const auto read = [&](const std::string& prefix) {
            ArctanSoftening c{params.number(prefix + "_softening_transition"),
                              params.number(prefix + "_softening_width"), params.number(prefix + "_softening_residual"),
                              reference};
            if (!(c.transition > 0.0))
                throw tribosim::ParameterError(prefix + "_softening_transition", "required with softening: arctan");
            if (!(c.width > 0.0))
                throw tribosim::ParameterError(prefix + "_softening_width", "required (> 0) with softening: arctan");
            return c;
        };
        youngs_arctan_ = read("youngs");
        yield_arctan_ = read("yield");
    }

    void softening_factors(double temperature, double& c_e, double& c_y) const {
        if (softening_ == Softening::none) return;
        if (!(temperature > 0.0) || !std::isfinite(temperature))
            throw tribosim::InputError("temperature", "layer softening needs an absolute temperature > 0 K");
        if (softening_ == Softening::arctan) {
            c_e = youngs_arctan_(temperature);
            c_y = yield_arctan_(temperature);
            return;
        }
        double t = temperature;
        if (t < temperatures_.front() || t > temperatures_.back()) {
            if (!clamp_)
                throw tribosim::InputError("temperature", std::to_string(t) + " K is outside softening_temperatures " +
                                                              std::to_string(temperatures_.front()) + " ... " +
                                                              std::to_string(temperatures_.back()) + " K");
            t = std::clamp(t, temperatures_.front(), temperatures_.back());
        }
        std::size_t i = 1;
        while (i + 1 < temperatures_.size() && t > temperatures_[i]) ++i;
        const double w = (t - temperatures_[i - 1]) / (temperatures_[i] - temperatures_[i - 1]);
        c_e = (1.0 - w) * youngs_factors_[i - 1] + w * youngs_factors_[i];
        c_y = (1.0 - w) * yield_factors_[i - 1] + w * yield_factors_[i];
    }

    double e0_ = 0.0, nu_ = 0.0, slope_ = 0.0, threshold_ = 0.0, e_max_ = 0.0;
    double yield0_ = 0.0, alpha_ = 0.0, yield_threshold_ = 0.0;
    YieldForm form_ = YieldForm::constant;
    Softening softening_ = Softening::none;
    std::vector<double> temperatures_, youngs_factors_, yield_factors_;
    bool clamp_ = false;
    ArctanSoftening youngs_arctan_, yield_arctan_;
};

}  // namespace

TRIBOSIM_PLUGIN(
    ZddpLayer, "zddp", "1.0.0",
    "ZDDP reaction layer: anvil effect E(p), pressure-dependent yield stress, optional temperature softening")
