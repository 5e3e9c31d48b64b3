#pragma once
// Growth of the chemical reaction layer per contact cycle (Bosman 2011, Ch. 2.2.1 and 3.2.2).
//
// Parabolic kinetics X = K sqrt(t) (eq. 2-4 with the exponent sign of Paper E eq. 16 and
// Paper F eq. 11; the thesis chapter prints t^-1/2). The growth time of a track point is the
// time it spends outside the apparent contact (eq. 3-11):
//   t_gr = (s_track - a) / |V1 - V2|.
// Two allowances for the thickness the layer can restore in one cycle:
//   from zero (the thesis, eq. 3-16):   delta_max = K sqrt(t_gr),
//   on an existing layer of thickness h (parabolic kinetics, h^2 = K^2 t):
//                                       delta_max = h - sqrt(h^2 - K^2 t_gr)  (h if K^2 t_gr >= h^2).
// The general forms take a GrowthModel; they reduce to the closed forms for X = K sqrt(t).
// All SI: m, s, m/s^0.5, K.
#include "tribosim/kinds.hpp"

namespace tribosim::numerics {

enum class GrowthAllowance {
    from_zero,          // thesis: the whole layer regrows from zero in every cycle
    on_existing_layer,  // only the removed thickness regrows, on a layer of balance thickness h
};

// eq. 3-11. track_length > contact_length >= 0 and sliding_speed != 0, else std::invalid_argument.
double growth_time(double track_length, double contact_length, double sliding_speed);

// Parabolic growth X = K sqrt(t) and its inverse t = (X / K)^2, for a growth law that knows K(T):
// InputError on a negative time or thickness, and on K = 0 (nothing grows, no time to invert).
double parabolic_thickness(double rate_constant, double time);
double parabolic_time_to_grow(double rate_constant, double thickness);

// Closed forms for X = K sqrt(t) (rate_constant K in m/s^0.5).
double regrowth_from_zero(double rate_constant, double growth_time);
double regrowth_on_layer(double rate_constant, double growth_time, double layer_thickness);

// The same for any growth law: from zero, model.thickness(t_gr, T); on a layer,
// h - model.thickness(model.time_to_grow(h, T) - t_gr, T) (h once t_gr reaches the time to grow h).
double growth_allowance(const GrowthModel& model, GrowthAllowance allowance, double growth_time, double temperature,
                        double layer_thickness);

// eq. 3-16: the plastic strain normal to the surface the layer can restore per cycle.
inline double strain_allowance(double allowance, double layer_thickness) {
    return allowance / layer_thickness;
}

}  // namespace tribosim::numerics
