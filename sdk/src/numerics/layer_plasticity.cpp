#include "tribosim/numerics/layer_plasticity.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace tribosim::numerics {

namespace {

struct Lame {
    double two_g;
    double lambda;
};

Lame lame_of(const LayerProperties& layer) {
    const double e = layer.youngs_modulus;
    const double nu = layer.poisson_ratio;
    if (!(e > 0.0)) throw std::invalid_argument("layer plasticity: the layer's Young's modulus must be positive");
    if (!(nu > -1.0 && nu < 0.5))
        throw std::invalid_argument("layer plasticity: the layer's Poisson ratio must lie in (-1, 0.5)");
    return {e / (1.0 + nu), nu * e / ((1.0 + nu) * (1.0 - 2.0 * nu))};
}

}  // namespace

LayerStressForm layer_stress_form_from_string(const std::string& text) {
    if (text == "thesis") return LayerStressForm::thesis;
    if (text == "thin_film") return LayerStressForm::thin_film;
    throw std::invalid_argument("unknown layer stress form '" + text + "' (thesis or thin_film)");
}

StressTensor elastic_strain(const StressTensor& s, const IsotropicElasticity& material) {
    const double e = material.youngs_modulus;
    const double nu = material.poisson_ratio;
    if (!(e > 0.0)) throw std::invalid_argument("elastic_strain: Young's modulus must be positive");
    const double trace = s.xx + s.yy + s.zz;
    StressTensor eps;
    eps.xx = ((1.0 + nu) * s.xx - nu * trace) / e;
    eps.yy = ((1.0 + nu) * s.yy - nu * trace) / e;
    eps.zz = ((1.0 + nu) * s.zz - nu * trace) / e;
    eps.xy = (1.0 + nu) * s.xy / e;
    eps.xz = (1.0 + nu) * s.xz / e;
    eps.yz = (1.0 + nu) * s.yz / e;
    return eps;
}

StressTensor layer_trial_stress(const StressTensor& bulk_surface_stress, double pressure, double traction_x,
                                double traction_y, const IsotropicElasticity& bulk, const LayerProperties& layer,
                                LayerStressForm form) {
    const Lame l = lame_of(layer);
    const StressTensor eps = elastic_strain(bulk_surface_stress, bulk);
    const double in_plane = eps.xx + eps.yy;
    StressTensor t;
    if (form == LayerStressForm::thesis) {
        // eps_zz of the bulk set to zero (l.455); eq. 3-13, then 3-14 and 3-15
        t.xx = l.two_g * eps.xx + l.lambda * in_plane;
        t.yy = l.two_g * eps.yy + l.lambda * in_plane;
        t.zz = l.lambda * in_plane - pressure;
    } else {
        const double eps_zz = -(pressure + l.lambda * in_plane) / (l.lambda + l.two_g);
        t.xx = l.two_g * eps.xx + l.lambda * (in_plane + eps_zz);
        t.yy = l.two_g * eps.yy + l.lambda * (in_plane + eps_zz);
        t.zz = -pressure;
    }
    t.xy = l.two_g * eps.xy;
    t.xz = traction_x;
    t.yz = traction_y;
    return t;
}

LayerState layer_return(const StressTensor& bulk_surface_stress, double pressure, double traction_x, double traction_y,
                        const IsotropicElasticity& bulk, const LayerProperties& layer, LayerStressForm form) {
    LayerState state;
    state.trial = layer_trial_stress(bulk_surface_stress, pressure, traction_x, traction_y, bulk, layer, form);
    const StressTensor& t = state.trial;
    const double mean = (t.xx + t.yy + t.zz) / 3.0;
    StressTensor s = t;  // deviator
    s.xx -= mean;
    s.yy -= mean;
    s.zz -= mean;
    const double ss = s.xx * s.xx + s.yy * s.yy + s.zz * s.zz + 2.0 * (s.xy * s.xy + s.xz * s.xz + s.yz * s.yz);
    const double q = std::sqrt(1.5 * ss);
    state.von_mises = q;
    state.hydrostatic_pressure = -mean;
    state.yield_stress = std::max(0.0, layer.yield_stress + layer.hydrostatic_yield_slope * state.hydrostatic_pressure);
    state.stress = t;
    if (!(q > state.yield_stress)) return state;  // elastic: exactly zero plastic strain

    const double shear_modulus = 0.5 * lame_of(layer).two_g;
    state.yielded = true;
    state.plastic_multiplier = (q - state.yield_stress) / (3.0 * shear_modulus);
    const double factor = 1.5 * state.plastic_multiplier / q;
    StressTensor& ep = state.plastic_strain;
    ep.xx = factor * s.xx;
    ep.yy = factor * s.yy;
    ep.zz = factor * s.zz;
    ep.xy = factor * s.xy;
    ep.xz = factor * s.xz;
    ep.yz = factor * s.yz;
    state.plastic_strain_zz = ep.zz;
    const double scale = state.yield_stress / q;  // the deviator is scaled back onto the yield surface
    state.stress.xx = mean + scale * s.xx;
    state.stress.yy = mean + scale * s.yy;
    state.stress.zz = mean + scale * s.zz;
    state.stress.xy = scale * s.xy;
    state.stress.xz = scale * s.xz;
    state.stress.yz = scale * s.yz;
    return state;
}

void check_layer_field_shapes(const std::array<const Field*, 6>& bulk_stress, const Field& pressure,
                              const Field* traction_x, const Field* traction_y, const Field& plastic_strain_zz,
                              const Field* von_mises) {
    const auto same = [&](const Field* f) {
        return f != nullptr && f->rows() == pressure.rows() && f->cols() == pressure.cols();
    };
    for (const Field* f : bulk_stress)
        if (!same(f)) throw std::invalid_argument("layer_return_field: a bulk stress field is missing or misshaped");
    if (traction_x != nullptr && !same(traction_x))
        throw std::invalid_argument("layer_return_field: traction_x has the wrong shape");
    if (traction_y != nullptr && !same(traction_y))
        throw std::invalid_argument("layer_return_field: traction_y has the wrong shape");
    if (!same(&plastic_strain_zz))
        throw std::invalid_argument("layer_return_field: plastic_strain_zz has the wrong shape");
    if (von_mises != nullptr && !same(von_mises))
        throw std::invalid_argument("layer_return_field: von_mises has the wrong shape");
}

}  // namespace tribosim::numerics
