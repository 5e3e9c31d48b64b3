#include "tribosim/numerics/layer_growth.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "tribosim/errors.hpp"

namespace tribosim::numerics {

double parabolic_thickness(double rate_constant, double time) {
    if (!(time >= 0.0)) throw InputError("time", "growth time must be non-negative");
    return rate_constant * std::sqrt(time);
}

double parabolic_time_to_grow(double rate_constant, double thickness) {
    if (!(thickness >= 0.0)) throw InputError("thickness", "layer thickness must be non-negative");
    if (!(rate_constant > 0.0)) throw InputError("temperature", "no growth (K = 0) at this temperature");
    return (thickness / rate_constant) * (thickness / rate_constant);
}

double growth_time(double track_length, double contact_length, double sliding_speed) {
    if (!(contact_length >= 0.0)) throw std::invalid_argument("growth_time: negative contact length");
    if (!(track_length > contact_length))
        throw std::invalid_argument("growth_time: the track must be longer than the contact");
    if (!(std::abs(sliding_speed) > 0.0)) throw std::invalid_argument("growth_time: no sliding");
    return (track_length - contact_length) / std::abs(sliding_speed);
}

double regrowth_from_zero(double rate_constant, double growth_time) {
    if (!(rate_constant >= 0.0) || !(growth_time >= 0.0))
        throw std::invalid_argument("regrowth_from_zero: negative rate constant or time");
    return rate_constant * std::sqrt(growth_time);
}

double regrowth_on_layer(double rate_constant, double growth_time, double layer_thickness) {
    if (!(rate_constant >= 0.0) || !(growth_time >= 0.0) || !(layer_thickness > 0.0))
        throw std::invalid_argument("regrowth_on_layer: negative rate constant, time or thickness");
    const double grown_squared = rate_constant * rate_constant * growth_time;
    const double h2 = layer_thickness * layer_thickness;
    if (grown_squared >= h2) return layer_thickness;
    // h - sqrt(h^2 - g) = g / (h + sqrt(h^2 - g)): no cancellation for g << h^2
    return grown_squared / (layer_thickness + std::sqrt(h2 - grown_squared));
}

double growth_allowance(const GrowthModel& model, GrowthAllowance allowance, double growth_time, double temperature,
                        double layer_thickness) {
    if (!(growth_time >= 0.0)) throw std::invalid_argument("growth_allowance: negative growth time");
    if (allowance == GrowthAllowance::from_zero) return model.thickness(growth_time, temperature);
    if (!(layer_thickness > 0.0)) throw std::invalid_argument("growth_allowance: layer thickness must be positive");
    const double time_to_balance = model.time_to_grow(layer_thickness, temperature);
    if (growth_time >= time_to_balance) return layer_thickness;
    return layer_thickness - model.thickness(time_to_balance - growth_time, temperature);
}

}  // namespace tribosim::numerics
