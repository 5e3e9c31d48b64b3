#pragma once
// Pieces of the tribo-chemical mild wear law (Bosman 2011, Ch. 4.4 eqs 4-3, 4-4; Paper G eqs
// 5-8; Paper H eqs 6-9): the base-material (iron) fraction of the reaction layer against depth,
// the height of base material lost when the layer is indented by delta, and the mean
// micro-contact length along the sliding direction that turns one contact instance into a rate.
#include <string>
#include <vector>

#include "tribosim/grid.hpp"

namespace tribosim::numerics {

// Volume fraction f(z) of base material in the reaction layer at depth z below its top (m),
// and its integral F(d) = int_0^d f(z) dz (m): the height of base material in the top d of
// the layer. Either a polynomial f(z) = sum_n c_n z^n (z in m) or a table (depth, fraction),
// linear between the points (F exact for both).
class BaseMaterialProfile {
public:
    // f(z) = sum_n coefficients[n] z^n, defined for 0 <= z <= covered_depth.
    static BaseMaterialProfile polynomial(std::vector<double> coefficients, double covered_depth);
    // Linear between the points; depths strictly increasing, the first 0. Throws
    // std::invalid_argument for fewer than two points, unequal lengths, a first depth other
    // than 0 or depths that do not increase.
    static BaseMaterialProfile table(std::vector<double> depths, std::vector<double> fractions);

    double fraction(double depth) const;    // f(z), 1
    double cumulative(double depth) const;  // F(d), m; d clamped to [0, covered_depth]
    double covered_depth() const { return covered_depth_; }

    // Throws std::invalid_argument unless the profile covers [0, thickness] and f is within
    // [0, 1] on it (a table: at its points up to the first point at or beyond `thickness`;
    // a polynomial: at its values at 0, at `thickness` and at every stationary point between,
    // the roots of f' found by bisection on 4096 sub-intervals).
    void check(double thickness) const;

private:
    std::vector<double> coefficients_;                   // polynomial
    std::vector<double> depths_, fractions_, integral_;  // table; integral_[k] = F(depths_[k])
    double covered_depth_ = 0.0;
};

// The profiles printed in the thesis (S6 of the model notes; README of wear.tribochemical):
//   "paper_h_corrected": f(z) = 8.49e13 z^2 - 1.8e20 z^3 (z in m), F(d) = 2.83e13 d^3 - 4.5e19 d^4,
//       Paper H eq. 6 with its two signs swapped (as printed, F < 0 on (0, 629 nm)), a 70 nm film;
//   "paper_g": Paper G eq. 5 read with d and h_balance in nm, F(d) = h W_perc(d) =
//       1.75e-7 d^2 + 0.001 d (nm), i.e. f(z) = 0.001 + 350 z (z in m).
// Both are defined for all depths (covered_depth infinite); check() limits them by the fraction.
// Throws std::invalid_argument for another name.
BaseMaterialProfile base_material_profile_preset(const std::string& name);

// Height of base material lost in one contact instance (eq. 4-3) for an indentation `delta`
// of a layer of thickness `balance_thickness`: integral form h = F(delta); literal form
// h = W_perc(delta) delta with W_perc = F(delta) / balance_thickness.
enum class InstanceHeightForm { integral, literal };
InstanceHeightForm instance_height_form_from_string(const std::string& text);  // "integral" / "literal"
double instance_height(const BaseMaterialProfile& profile, double delta, double balance_thickness,
                       InstanceHeightForm form);

// Mean length (m) of the runs of consecutive contact cells (mask > 0.5) along x, over all grid
// lines y_j: sum of run lengths / number of runs, times dx. With `periodic_x` a run that leaves
// the grid at x_max and enters at x_0 counts once. 0 when no cell is in contact.
struct ChordStatistics {
    double mean_length = 0.0;  // m
    int runs = 0;
    int cells = 0;  // cells in contact
};
ChordStatistics contact_chords_along_x(const Field& mask, double dx, bool periodic_x);

}  // namespace tribosim::numerics
