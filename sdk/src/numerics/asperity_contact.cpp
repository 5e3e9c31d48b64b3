// Elastic - elasto-plastic - plastic contact of a summit (see asperity_contact.hpp).
#include "tribosim/numerics/asperity_contact.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>

namespace tribosim::numerics {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kSeriesLimit = 1e-3;  // below this eccentricity the ratios use their series

// (K - E) / e^2 and (E / (1 - e^2) - K) / e^2, without cancellation for small e:
// K = pi/2 (1 + e^2/4 + 9e^4/64 + ...), E = pi/2 (1 - e^2/4 - 3e^4/64 - ...).
struct EllipticDifferences {
    double k_minus_e;      // (K - E) / e^2
    double e_minus_k;      // (E / (1 - e^2) - K) / e^2
    double first, second;  // K, E
};
EllipticDifferences differences(double e) {
    const double e2 = e * e;
    if (e < kSeriesLimit) {
        const double h = 0.5 * kPi;
        return {h * (0.5 + 3.0 * e2 / 16.0 + 15.0 * e2 * e2 / 128.0),
                h * (0.5 + 9.0 * e2 / 16.0 + 75.0 * e2 * e2 / 128.0), h * (1.0 + e2 / 4.0 + 9.0 * e2 * e2 / 64.0),
                h * (1.0 - e2 / 4.0 - 3.0 * e2 * e2 / 64.0)};
    }
    const double first = std::comp_ellint_1(e), second = std::comp_ellint_2(e);
    return {(first - second) / e2, (second / (1.0 - e2) - first) / e2, first, second};
}

}  // namespace

double hertz_curvature_ratio(double eccentricity) {
    const EllipticDifferences d = differences(eccentricity);
    return d.e_minus_k / d.k_minus_e;
}

EllipticHertz elliptic_hertz(double radius_x, double radius_y) {
    if (!(radius_x > 0.0 && radius_y > 0.0 && std::isfinite(radius_x) && std::isfinite(radius_y)))
        throw std::invalid_argument("elliptic_hertz: the radii must be positive and finite");
    const double large = std::max(radius_x, radius_y), small = std::min(radius_x, radius_y);
    const double ratio = large / small;  // B / A >= 1
    EllipticHertz hertz;
    hertz.major_along_x = radius_x >= radius_y;
    double e = 0.0;
    if (ratio > 1.0) {
        // the root in e of hertz_curvature_ratio(e) = ratio, bracketed by [0, 1)
        double lo = 0.0, hi = 1.0 - 1e-15;
        if (hertz_curvature_ratio(hi) < ratio)
            throw std::invalid_argument("elliptic_hertz: radius ratio beyond the range of the solution");
        // a first guess from Hamrock & Brewe 1983, k = a/b = 1.0339 (B/A)^0.636
        const double k_guess = 1.0339 * std::pow(ratio, 0.636);
        const double e_guess = std::sqrt(std::max(0.0, 1.0 - 1.0 / (k_guess * k_guess)));
        // safeguarded Newton from the guess: dK/de = E / (e (1 - e^2)) - K / e, dE/de = (E - K) / e
        // give the slope of (E / (1 - e^2) - K) / (K - E); a step leaving the bracket bisects it
        e = std::clamp(e_guess, lo, hi);
        if (!(e > lo && e < hi)) e = 0.5 * (lo + hi);
        for (int iteration = 0; iteration < 200 && hi - lo > 1e-15; ++iteration) {
            const EllipticDifferences d = differences(e);
            const double f = d.e_minus_k / d.k_minus_e - ratio;
            if (f == 0.0 || std::abs(f) < 1e-15 * ratio) break;
            if (f < 0.0)
                lo = e;
            else
                hi = e;
            const double e2 = e * e, k = d.first, second = d.second;
            const double dk = second / (e * (1.0 - e2)) - k / e, de = (second - k) / e;
            const double numerator = second / (1.0 - e2) - k, denominator = k - second;
            const double dnumerator = de / (1.0 - e2) + 2.0 * e * second / ((1.0 - e2) * (1.0 - e2)) - dk;
            const double slope = (dnumerator * denominator - numerator * (dk - de)) / (denominator * denominator);
            double next = e - f / slope;
            if (!(next > lo && next < hi)) next = 0.5 * (lo + hi);
            if (std::abs(next - e) <= 1e-16) {
                e = next;
                break;
            }
            e = next;
        }
    }
    const EllipticDifferences d = differences(e);
    hertz.eccentricity = e;
    hertz.first_kind = d.first;
    hertz.second_kind = d.second;
    const double curvature_a = 1.0 / (2.0 * large);  // A
    hertz.major_squared = d.k_minus_e / (d.first * curvature_a);
    hertz.axis_ratio = std::sqrt(1.0 - e * e);
    return hertz;
}

SummitContactLaw summit_contact_law(double radius_x, double radius_y, const AsperityMaterial& material) {
    if (!(material.composite_modulus > 0.0 && material.hardness > 0.0))
        throw std::invalid_argument("summit_contact_law: modulus and hardness must be positive");
    if (!(material.onset_factor > 0.0 && material.onset_factor < 1.0))
        throw std::invalid_argument("summit_contact_law: the onset factor must lie in (0, 1)");
    if (!(material.plastic_limit_ratio > 1.0))
        throw std::invalid_argument("summit_contact_law: omega_p / omega_e must exceed 1");
    SummitContactLaw law;
    law.radius_x = radius_x;
    law.radius_y = radius_y;
    law.hertz = elliptic_hertz(radius_x, radius_y);
    const double major = std::sqrt(law.hertz.major_squared);  // a / sqrt(omega)
    // F_e = (2/3) pi a b p0 = (2 pi / 3) E* a omega / K
    law.elastic_load_coefficient = 2.0 * kPi / 3.0 * material.composite_modulus * major / law.hertz.first_kind;
    law.elastic_area_coefficient = kPi * law.hertz.major_squared * law.hertz.axis_ratio;
    law.plastic_area_coefficient = 2.0 * kPi * std::sqrt(radius_x * radius_y);
    // mean pressure p_e = C_p omega^(1/2), C_p = F_e / A_e per omega^(1/2); omega_e at p_e = k H
    const double pressure_coefficient = law.elastic_load_coefficient / law.elastic_area_coefficient;
    const double onset = material.onset_factor * material.hardness / pressure_coefficient;
    law.elastic_limit = onset * onset;
    law.plastic_limit = material.plastic_limit_ratio * law.elastic_limit;
    return law;
}

namespace {

// A_ep and p_ep of eqs 5-6 for omega_e < omega < omega_p; weight = 3 x^2 - 2 x^3.
struct ElastoPlastic {
    double area, pressure, weight, elastic_area;
};
ElastoPlastic elastoplastic(const SummitContactLaw& law, const AsperityMaterial& material, double omega) {
    const double we = law.elastic_limit, wp = law.plastic_limit;
    const double x = (omega - we) / (wp - we);
    const double weight = x * x * (3.0 - 2.0 * x);
    const double elastic_area = law.elastic_area_coefficient * omega;
    const double area = elastic_area + (law.plastic_area_coefficient * omega - elastic_area) * weight;
    const double h = material.hardness, k = material.onset_factor;
    const double slope = k * h / (2.0 * we);  // dp_e/domega at omega_e
    const double exponent = slope * (wp - we) / (h * (1.0 - k)) * (omega - we) / (wp - omega);
    const double pressure = h - h * (1.0 - k) * std::exp(-exponent);
    return {area, pressure, weight, elastic_area};
}

}  // namespace

double summit_load(const SummitContactLaw& law, const AsperityMaterial& material, double omega) {
    if (!(omega > 0.0)) return 0.0;
    if (omega <= law.elastic_limit) return law.elastic_load_coefficient * omega * std::sqrt(omega);
    if (omega >= law.plastic_limit) return material.hardness * law.plastic_area_coefficient * omega;
    const ElastoPlastic ep = elastoplastic(law, material, omega);
    return ep.pressure * ep.area;
}

SummitResponse summit_response(const SummitContactLaw& law, const AsperityMaterial& material, double omega) {
    SummitResponse r;
    if (!(omega > 0.0)) return r;
    const double major = std::sqrt(law.hertz.major_squared * omega);
    const double minor = major * law.hertz.axis_ratio;
    double scale = 1.0;  // of the semi-axes: the ellipse keeps the elastic aspect
    if (omega <= law.elastic_limit) {
        r.regime = AsperityRegime::elastic;
        r.load = law.elastic_load_coefficient * omega * std::sqrt(omega);
        r.area = law.elastic_area_coefficient * omega;
        r.mean_pressure = r.load / r.area;
        r.peak_pressure = 1.5 * r.mean_pressure;
    } else if (omega >= law.plastic_limit) {
        r.regime = AsperityRegime::plastic;
        r.area = law.plastic_area_coefficient * omega;
        r.load = material.hardness * r.area;
        r.mean_pressure = material.hardness;
        r.peak_pressure = material.hardness;
        r.plastic_fraction = 1.0;
        scale = std::sqrt(r.area / (law.elastic_area_coefficient * omega));
    } else {
        const ElastoPlastic ep = elastoplastic(law, material, omega);
        r.regime = AsperityRegime::elastoplastic;
        r.area = ep.area;
        r.mean_pressure = ep.pressure;
        r.load = ep.pressure * ep.area;
        r.peak_pressure = ep.pressure;
        r.plastic_fraction = ep.weight;
        scale = std::sqrt(ep.area / ep.elastic_area);
    }
    const double along_major = major * scale, along_minor = minor * scale;
    r.semi_axis_x = law.hertz.major_along_x ? along_major : along_minor;
    r.semi_axis_y = law.hertz.major_along_x ? along_minor : along_major;
    return r;
}

SeparationResult balance_separation(const std::vector<SummitContactLaw>& laws, const std::vector<double>& heights,
                                    const std::vector<std::size_t>& members, const AsperityMaterial& material,
                                    double load, double tolerance, int max_iterations) {
    SeparationResult result;
    if (members.empty()) {
        result.converged = !(load > 0.0);
        return result;
    }
    double top = -std::numeric_limits<double>::infinity(), bottom = std::numeric_limits<double>::infinity();
    for (std::size_t m : members) {
        top = std::max(top, heights[m]);
        bottom = std::min(bottom, heights[m]);
    }
    const auto carried = [&](double d) {
        double sum = 0.0;
        for (std::size_t m : members) sum += summit_load(laws[m], material, heights[m] - d);
        return sum;
    };
    result.separation = top;
    if (!(load > 0.0)) {
        result.converged = true;
        return result;
    }
    // F(d) decreases from F(top) = 0; step down until the load is exceeded
    double hi = top, f_hi = -load;  // f = carried - load
    double step = std::max(top - bottom, 1e-3 * std::abs(top) + 1e-12) + 1e-9 * (std::abs(top) + 1e-6);
    double lo = top - step, f_lo = carried(lo) - load;
    int iterations = 1;
    while (f_lo < 0.0 && iterations < max_iterations) {
        hi = lo;
        f_hi = f_lo;
        step *= 2.0;
        lo = top - step;
        f_lo = carried(lo) - load;
        ++iterations;
    }
    int side = 0;
    double d = lo, f = f_lo;
    while (iterations < max_iterations) {
        if (std::abs(f) <= tolerance * load) {
            result.converged = true;
            break;
        }
        d = (lo * f_hi - hi * f_lo) / (f_hi - f_lo);
        if (!(d > lo && d < hi)) d = 0.5 * (lo + hi);
        f = carried(d) - load;
        ++iterations;
        if (f > 0.0) {  // too much load: d is too low
            lo = d;
            f_lo = f;
            if (side == -1) f_hi *= 0.5;
            side = -1;
        } else {
            hi = d;
            f_hi = f;
            if (side == 1) f_lo *= 0.5;
            side = 1;
        }
        if (hi - lo <= 4.0 * std::numeric_limits<double>::epsilon() * std::max(std::abs(hi), std::abs(lo))) {
            result.converged = std::abs(f) <= tolerance * load;
            break;
        }
    }
    result.separation = d;
    result.load = f + load;
    result.iterations = iterations;
    return result;
}

}  // namespace tribosim::numerics
