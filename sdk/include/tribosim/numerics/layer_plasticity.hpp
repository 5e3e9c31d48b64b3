#pragma once
// Stress state and plastic strain of the chemical reaction layer (Bosman 2011, eqs 3-12 ... 3-15;
// Paper E eqs 17-19, Paper F eqs 12-14, Paper G eqs 2-4, Paper H eqs 2-4).
//
// The layer is thin and sticks to the bulk. It is stretched by the ELASTIC strain of the bulk
// surface, eps^b = [(1 + nu_b) sigma^b - nu_b tr(sigma^b) I] / E_b, and loaded on top by the
// pressure p and the traction (tau_x, tau_y). Stresses are tensile positive (as love_stress.hpp),
// p is compressive positive. Two forms:
//   thesis (superposition, default): eps^b_zz := 0 (thesis l.455), the pre-stress
//       sigma^pre = 2 G_l eps^b + lambda_l tr(eps^b) I (eq. 3-13; Paper F eq. 12 prints G_l for
//       2 G_l), then sigma_zz = sigma^pre_zz - p, sigma_xz = tau_x, sigma_yz = tau_y (3-14, 3-15);
//       the bulk's own surface shear (which equals the traction by its boundary condition) is
//       replaced by the traction, not added to it;
//   thin_film (equilibrium of a thin film): the in-plane strains eps^b_xx, eps^b_yy, eps^b_xy are
//       imposed, sigma_zz = -p, sigma_xz = tau_x, sigma_yz = tau_y, and eps_zz follows:
//       eps_zz = -(p + lambda_l (eps_xx + eps_yy)) / (lambda_l + 2 G_l).
// Then one radial return (J2, perfectly plastic) from that trial stress: s = dev sigma,
// q = sqrt(3/2 s:s), sigma_y = max(0, yield_stress + hydrostatic_yield_slope p_h) with
// p_h = -tr(sigma)/3 (exact: the J2 return keeps p_h); if q > sigma_y,
// d_lambda = (q - sigma_y) / (3 G_l), d_eps^p = 3/2 d_lambda s / q. The removal of the layer is
// eps^layer_pl,zz = d_eps^p_zz (< 0: thinning); the indentation is max(0, -eps_pl_zz) h_balance.
// The state has no memory: each contact instance starts from a chemically balanced layer.
// In the thin_film form the return is the same strain-driven radial return, so after yielding
// sigma_zz departs from -p by the plastic correction (a return at fixed surface tractions is not
// implemented); the onset of yield is exact in both forms.
#include <array>
#include <string>

#include "tribosim/grid.hpp"
#include "tribosim/kinds.hpp"
#include "tribosim/numerics/love_stress.hpp"

namespace tribosim::numerics {

enum class LayerStressForm { thesis, thin_film };
LayerStressForm layer_stress_form_from_string(const std::string& text);  // "thesis" / "thin_film"

struct IsotropicElasticity {
    double youngs_modulus = 0.0;  // Pa
    double poisson_ratio = 0.0;   // -
};

// Hooke's law: the elastic strain (tensor components, eps_xy = gamma_xy / 2) of a stress.
StressTensor elastic_strain(const StressTensor& stress, const IsotropicElasticity& material);

struct LayerState {
    StressTensor trial;                 // elastic trial stress of the layer, Pa
    StressTensor stress;                // after the return, Pa
    StressTensor plastic_strain;        // plastic strain increment (tensor components), -
    double von_mises = 0.0;             // of the trial stress, Pa
    double hydrostatic_pressure = 0.0;  // p_h = -tr(trial)/3, Pa
    double yield_stress = 0.0;          // at p_h, Pa
    double plastic_multiplier = 0.0;    // d_lambda = equivalent plastic strain increment, -
    double plastic_strain_zz = 0.0;     // eps^layer_pl,zz, -
    bool yielded = false;
};

// The layer's trial stress (no return). Throws std::invalid_argument for E_l <= 0 or nu_l
// outside (-1, 0.5).
StressTensor layer_trial_stress(const StressTensor& bulk_surface_stress, double pressure, double traction_x,
                                double traction_y, const IsotropicElasticity& bulk, const LayerProperties& layer,
                                LayerStressForm form);

// Trial stress and radial return at one point.
LayerState layer_return(const StressTensor& bulk_surface_stress, double pressure, double traction_x, double traction_y,
                        const IsotropicElasticity& bulk, const LayerProperties& layer, LayerStressForm form);

inline double layer_indentation(double plastic_strain_zz, double balance_thickness) {
    return plastic_strain_zz < 0.0 ? -plastic_strain_zz * balance_thickness : 0.0;
}

// The same over a surface grid (cell by cell, no allocation). bulk_stress: the six components
// xx, yy, zz, xy, xz, yz at z = 0 (e.g. stress.love at depth 0). traction_x / traction_y may be
// null (zero). Cells with pressure <= 0 are out of contact: eps_pl_zz = 0 and von Mises 0 there.
// `properties(p)` gives the layer properties at the cell's contact pressure (call it with a
// LayerMaterial at a temperature, or return a constant). von_mises may be null.
template <class PropertiesAt>
void layer_return_field(const std::array<const Field*, 6>& bulk_stress, const Field& pressure, const Field* traction_x,
                        const Field* traction_y, const IsotropicElasticity& bulk, PropertiesAt&& properties,
                        LayerStressForm form, Field& plastic_strain_zz, Field* von_mises = nullptr);

// Throws std::invalid_argument unless every field has the shape of `pressure`.
void check_layer_field_shapes(const std::array<const Field*, 6>& bulk_stress, const Field& pressure,
                              const Field* traction_x, const Field* traction_y, const Field& plastic_strain_zz,
                              const Field* von_mises);

template <class PropertiesAt>
void layer_return_field(const std::array<const Field*, 6>& bulk_stress, const Field& pressure, const Field* traction_x,
                        const Field* traction_y, const IsotropicElasticity& bulk, PropertiesAt&& properties,
                        LayerStressForm form, Field& plastic_strain_zz, Field* von_mises) {
    check_layer_field_shapes(bulk_stress, pressure, traction_x, traction_y, plastic_strain_zz, von_mises);
    const Eigen::Index n = pressure.size();
    for (Eigen::Index c = 0; c < n; ++c) {
        const double p = pressure.data()[c];
        if (!(p > 0.0)) {
            plastic_strain_zz.data()[c] = 0.0;
            if (von_mises != nullptr) von_mises->data()[c] = 0.0;
            continue;
        }
        StressTensor s;
        s.xx = bulk_stress[0]->data()[c];
        s.yy = bulk_stress[1]->data()[c];
        s.zz = bulk_stress[2]->data()[c];
        s.xy = bulk_stress[3]->data()[c];
        s.xz = bulk_stress[4]->data()[c];
        s.yz = bulk_stress[5]->data()[c];
        const double tx = traction_x != nullptr ? traction_x->data()[c] : 0.0;
        const double ty = traction_y != nullptr ? traction_y->data()[c] : 0.0;
        const LayerProperties layer = properties(p);
        const LayerState state = layer_return(s, p, tx, ty, bulk, layer, form);
        plastic_strain_zz.data()[c] = state.plastic_strain_zz;
        if (von_mises != nullptr) von_mises->data()[c] = state.von_mises;
    }
}

}  // namespace tribosim::numerics
