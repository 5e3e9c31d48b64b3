// Parabolic growth of the chemical reaction layer, X = K(T) sqrt(t), with K against the oil bath
// temperature from a table, piecewise linear in T (Bosman 2011, eq. 2-4 with the exponent of
// Paper E eq. 16; Table 4-2).
#include <atomic>
#include <cmath>
#include <iostream>
#include <string>
#include <vector>

#include "tribosim/numerics/layer_growth.hpp"
#include "tribosim/sdk.hpp"

namespace {

class TabulatedGrowth final : public tribosim::GrowthModel {
public:
    static tribosim::ParameterSchema schema() {
        return tribosim::ParameterSchema()
            .number_list("temperatures", "K",
                         "bath temperatures of the table, strictly increasing (Table 4-2: 50-200 C)",
                         std::vector<double>{323.15, 373.15, 423.15, 473.15}, {0.0, 1e4, true})
            .number_list("rate_constants", "m/s^0.5", "effective growth coefficient K at each temperature (Table 4-2)",
                         std::vector<double>{2.451e-9, 3.644e-9, 4.620e-9, 4.916e-9}, {0.0, 1.0})
            .string("outside_table", "a temperature outside the table: error, or clamp to the end value with a warning",
                    "error", {"error", "clamp"});
    }

    void configure(const tribosim::Params& params, const tribosim::Scene&) override {
        temperatures_ = params.number_list("temperatures");
        rate_constants_ = params.number_list("rate_constants");
        clamp_ = params.string("outside_table") == "clamp";
        if (temperatures_.size() < 2) throw tribosim::ParameterError("temperatures", "needs at least two entries");
        if (rate_constants_.size() != temperatures_.size())
            throw tribosim::ParameterError(
                "rate_constants", "needs one entry per temperature (" + std::to_string(temperatures_.size()) + ")");
        for (std::size_t i = 0; i < rate_constants_.size(); ++i)
            if (!(rate_constants_[i] >= 0.0) || !std::isfinite(rate_constants_[i]))
                throw tribosim::ParameterError("rate_constants",
                                               "must be non-negative (entry " + std::to_string(i) + ")");
        for (std::size_t i = 1; i < temperatures_.size(); ++i)
            if (!(temperatures_[i] > temperatures_[i - 1]))
                throw tribosim::ParameterError("temperatures",
                                               "must be strictly increasing (entry " + std::to_string(i) + ")");
    }

    // K(T), m/s^0.5
    double rate_constant(double temperature) const {
        if (!std::isfinite(temperature)) throw tribosim::InputError("temperature", "not a finite number");
        const double low = temperatures_.front(), high = temperatures_.back();
        if (temperature < low || temperature > high) {
            if (!clamp_)
                throw tribosim::InputError("temperature", std::to_string(temperature) + " K is outside the table " +
                                                              std::to_string(low) + " ... " + std::to_string(high) +
                                                              " K of growth.tabulated (outside_table: clamp to clamp)");
            if (!warned_.exchange(true))
                std::clog << "warning: growth.tabulated: temperature " << temperature
                          << " K outside the table, K clamped to the end value\n";
            return temperature < low ? rate_constants_.front() : rate_constants_.back();
        }
        std::size_t i = 1;
        while (i + 1 < temperatures_.size() && temperature > temperatures_[i]) ++i;
        const double w = (temperature - temperatures_[i - 1]) / (temperatures_[i] - temperatures_[i - 1]);
        return (1.0 - w) * rate_constants_[i - 1] + w * rate_constants_[i];
    }

    double thickness(double time, double temperature) const override {
        return tribosim::numerics::parabolic_thickness(rate_constant(temperature), time);
    }

    double time_to_grow(double thickness, double temperature) const override {
        return tribosim::numerics::parabolic_time_to_grow(rate_constant(temperature), thickness);
    }

private:
    std::vector<double> temperatures_;
    std::vector<double> rate_constants_;
    bool clamp_ = false;
    mutable std::atomic<bool> warned_{false};
};

}  // namespace

TRIBOSIM_PLUGIN(TabulatedGrowth, "tabulated", "1.0.0",
                "parabolic layer growth X = K(T) sqrt(t), K piecewise linear in the bath temperature (Table 4-2)")
