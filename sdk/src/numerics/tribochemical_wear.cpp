#include "tribosim/numerics/tribochemical_wear.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "tribosim/errors.hpp"
#include "tribosim/numerics/field_statistics.hpp"

namespace tribosim::numerics {

namespace {

std::string text(double value) {
    return format_number(value);
}

double polynomial_value(const std::vector<double>& c, double z) {
    double value = 0.0;
    for (auto it = c.rbegin(); it != c.rend(); ++it) value = value * z + *it;  // Horner
    return value;
}

double polynomial_integral(const std::vector<double>& c, double d) {
    double value = 0.0;
    for (std::size_t n = c.size(); n-- > 0;) value = value * d + c[n] / static_cast<double>(n + 1);
    return value * d;
}

double polynomial_slope(const std::vector<double>& c, double z) {
    double value = 0.0;
    for (std::size_t n = c.size(); n-- > 1;) value = value * z + static_cast<double>(n) * c[n];
    return value;
}

void check_fraction(double f, double z) {
    // a rounding margin: the presets reach 0 exactly at z = 0
    constexpr double kMargin = 1e-12;
    if (!(f >= -kMargin && f <= 1.0 + kMargin))
        throw std::invalid_argument("the base-material fraction is " + text(f) + " at depth " + text(z) +
                                    " m, outside [0, 1]");
}

}  // namespace

BaseMaterialProfile BaseMaterialProfile::polynomial(std::vector<double> coefficients, double covered_depth) {
    if (coefficients.empty()) throw std::invalid_argument("a polynomial profile needs at least one coefficient");
    BaseMaterialProfile profile;
    profile.coefficients_ = std::move(coefficients);
    profile.covered_depth_ = covered_depth;
    return profile;
}

BaseMaterialProfile BaseMaterialProfile::table(std::vector<double> depths, std::vector<double> fractions) {
    if (depths.size() != fractions.size())
        throw std::invalid_argument("the profile has " + std::to_string(depths.size()) + " depths but " +
                                    std::to_string(fractions.size()) + " fractions");
    if (depths.size() < 2) throw std::invalid_argument("the profile needs at least two points");
    if (depths.front() != 0.0) throw std::invalid_argument("the profile must start at depth 0 (the top of the layer)");
    BaseMaterialProfile profile;
    profile.integral_.assign(depths.size(), 0.0);
    for (std::size_t k = 1; k < depths.size(); ++k) {
        if (!(depths[k] > depths[k - 1]))
            throw std::invalid_argument("the profile depths must increase strictly (" + text(depths[k]) + " m after " +
                                        text(depths[k - 1]) + " m)");
        profile.integral_[k] =
            profile.integral_[k - 1] + 0.5 * (fractions[k] + fractions[k - 1]) * (depths[k] - depths[k - 1]);
    }
    profile.covered_depth_ = depths.back();
    profile.depths_ = std::move(depths);
    profile.fractions_ = std::move(fractions);
    return profile;
}

double BaseMaterialProfile::fraction(double depth) const {
    const double z = std::clamp(depth, 0.0, covered_depth_);
    if (!coefficients_.empty()) return polynomial_value(coefficients_, z);
    const auto upper = std::upper_bound(depths_.begin(), depths_.end(), z);
    if (upper == depths_.end()) return fractions_.back();
    const std::size_t k = static_cast<std::size_t>(upper - depths_.begin());  // depths_[k-1] <= z < depths_[k]
    const double t = (z - depths_[k - 1]) / (depths_[k] - depths_[k - 1]);
    return fractions_[k - 1] + t * (fractions_[k] - fractions_[k - 1]);
}

double BaseMaterialProfile::cumulative(double depth) const {
    const double d = std::clamp(depth, 0.0, covered_depth_);
    if (!coefficients_.empty()) return polynomial_integral(coefficients_, d);
    const auto upper = std::upper_bound(depths_.begin(), depths_.end(), d);
    if (upper == depths_.end()) return integral_.back();
    const std::size_t k = static_cast<std::size_t>(upper - depths_.begin());
    const double z0 = depths_[k - 1];
    return integral_[k - 1] + 0.5 * (fractions_[k - 1] + fraction(d)) * (d - z0);  // trapezoid, exact for linear f
}

void BaseMaterialProfile::check(double thickness) const {
    if (!(thickness > 0.0)) throw std::invalid_argument("the layer thickness must be positive");
    if (covered_depth_ < thickness)
        throw std::invalid_argument("the profile ends at " + text(covered_depth_) +
                                    " m, short of the layer thickness " + text(thickness) + " m");
    if (coefficients_.empty()) {
        for (std::size_t k = 0; k < depths_.size(); ++k) {
            check_fraction(fractions_[k], depths_[k]);
            if (depths_[k] >= thickness) break;
        }
        return;
    }
    check_fraction(fraction(0.0), 0.0);
    check_fraction(fraction(thickness), thickness);
    // extrema of f inside (0, thickness): sign changes of f' on a fine partition, then bisection
    constexpr int kIntervals = 4096;
    const double h = thickness / kIntervals;
    double a = 0.0, slope_a = polynomial_slope(coefficients_, 0.0);
    for (int n = 1; n <= kIntervals; ++n) {
        const double b = n * h, slope_b = polynomial_slope(coefficients_, b);
        if ((slope_a < 0.0) != (slope_b < 0.0)) {
            double lo = a, hi = b;
            for (int k = 0; k < 60; ++k) {
                const double mid = 0.5 * (lo + hi);
                if ((polynomial_slope(coefficients_, mid) < 0.0) == (slope_a < 0.0))
                    lo = mid;
                else
                    hi = mid;
            }
            check_fraction(fraction(0.5 * (lo + hi)), 0.5 * (lo + hi));
        }
        a = b;
        slope_a = slope_b;
    }
}

BaseMaterialProfile base_material_profile_preset(const std::string& name) {
    constexpr double kUnbounded = std::numeric_limits<double>::infinity();
    // Paper H eq. 6 (thesis l.3088) with both signs swapped: F(d) = 2.83e13 d^3 - 4.5e19 d^4, so
    // f = F' = 3 * 2.83e13 z^2 - 4 * 4.5e19 z^3.
    if (name == "paper_h_corrected") return BaseMaterialProfile::polynomial({0.0, 0.0, 8.49e13, -1.8e20}, kUnbounded);
    // Paper G eq. 5 (thesis l.2892) in nm: h W_perc = 1.75e-7 d^2 + 0.001 d, f = 0.001 + 3.5e-7 z[nm].
    if (name == "paper_g") return BaseMaterialProfile::polynomial({1e-3, 3.5e-7 * 1e9}, kUnbounded);
    throw std::invalid_argument("unknown base-material profile '" + name + "' (paper_h_corrected, paper_g)");
}

InstanceHeightForm instance_height_form_from_string(const std::string& text) {
    if (text == "integral") return InstanceHeightForm::integral;
    if (text == "literal") return InstanceHeightForm::literal;
    throw std::invalid_argument("unknown instance-height form '" + text + "' (integral, literal)");
}

double instance_height(const BaseMaterialProfile& profile, double delta, double balance_thickness,
                       InstanceHeightForm form) {
    if (!(delta > 0.0)) return 0.0;
    const double base = profile.cumulative(delta);  // F(delta), m
    return form == InstanceHeightForm::integral ? base : base / balance_thickness * delta;
}

ChordStatistics contact_chords_along_x(const Field& mask, double dx, bool periodic_x) {
    ChordStatistics stats;
    const Eigen::Index nx = mask.rows(), ny = mask.cols();
    for (Eigen::Index j = 0; j < ny; ++j) {
        int line_cells = 0, line_runs = 0;
        bool previous = false;
        for (Eigen::Index i = 0; i < nx; ++i) {
            const bool inside = in_contact(mask(i, j));
            if (inside) {
                ++line_cells;
                if (!previous) ++line_runs;
            }
            previous = inside;
        }
        // a run through the periodic seam is one run, unless the whole line is in contact
        if (periodic_x && line_runs > 1 && in_contact(mask(0, j)) && in_contact(mask(nx - 1, j))) --line_runs;
        stats.cells += line_cells;
        stats.runs += line_runs;
    }
    stats.mean_length = stats.runs > 0 ? static_cast<double>(stats.cells) / stats.runs * dx : 0.0;
    return stats;
}

}  // namespace tribosim::numerics
