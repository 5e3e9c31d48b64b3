// Checks of the summit contact law (sdk numerics/asperity_contact): circular Hertz limits in closed
// form, the elliptic Hertz equations (both of Johnson's eqs 4.39) and the Hamrock-Brewe fits,
// continuity of area and load at omega_e and omega_p, p -> H, and the load balance over summits.
#include <catch2/catch.hpp>

#include <cmath>
#include <numbers>
#include <random>

#include "tribosim/numerics/asperity_contact.hpp"

using namespace tribosim;
using numerics::AsperityMaterial;
using numerics::AsperityRegime;

namespace {

constexpr double kPi = std::numbers::pi;

AsperityMaterial steel_pair() {
    AsperityMaterial m;
    m.composite_modulus = 115.38e9;  // steel on steel, E = 210 GPa, nu = 0.3
    m.hardness = 6e9;
    return m;
}

}  // namespace

TEST_CASE("a circular summit follows Hertz in closed form") {
    const AsperityMaterial m = steel_pair();
    const double beta = 4e-6;  // Paper B Table 1
    const auto law = numerics::summit_contact_law(beta, beta, m);
    CHECK(law.hertz.eccentricity == 0.0);
    // omega_e = beta (3 pi k H / (4 E*))^2
    const double onset = 3 * kPi * m.onset_factor * m.hardness / (4 * m.composite_modulus);
    CHECK(law.elastic_limit == Approx(beta * onset * onset).epsilon(1e-12));
    CHECK(law.plastic_limit == Approx(54 * law.elastic_limit).epsilon(1e-12));
    for (double fraction : {0.01, 0.5, 1.0}) {
        const double omega = fraction * law.elastic_limit;
        const auto r = numerics::summit_response(law, m, omega);
        CHECK(r.regime == AsperityRegime::elastic);
        const double load = 4.0 / 3.0 * m.composite_modulus * std::sqrt(beta) * std::pow(omega, 1.5);
        CHECK(r.load == Approx(load).epsilon(1e-10));
        CHECK(r.area == Approx(kPi * beta * omega).epsilon(1e-10));
        CHECK(r.semi_axis_x == Approx(std::sqrt(beta * omega)).epsilon(1e-10));
        CHECK(r.semi_axis_y == Approx(r.semi_axis_x).epsilon(1e-14));
        CHECK(r.peak_pressure == Approx(2 * m.composite_modulus / kPi * std::sqrt(omega / beta)).epsilon(1e-10));
    }
    CHECK(numerics::summit_response(law, m, law.elastic_limit).mean_pressure ==
          Approx(m.onset_factor * m.hardness).epsilon(1e-12));
    // fully plastic: A_p = 2 pi beta omega (twice the elastic area), F = H A_p
    const auto plastic = numerics::summit_response(law, m, 100 * law.elastic_limit);
    CHECK(plastic.regime == AsperityRegime::plastic);
    CHECK(plastic.area == Approx(2 * kPi * beta * 100 * law.elastic_limit).epsilon(1e-12));
    CHECK(plastic.load == Approx(m.hardness * plastic.area).epsilon(1e-12));
    CHECK(plastic.plastic_fraction == 1.0);
    // a nearly circular summit approaches the circle continuously (the series branch for small e)
    const auto near = numerics::summit_contact_law(beta * (1 + 1e-9), beta, m);
    CHECK(near.elastic_load_coefficient == Approx(law.elastic_load_coefficient).epsilon(1e-8));
    CHECK(near.elastic_area_coefficient == Approx(law.elastic_area_coefficient).epsilon(1e-8));
}

TEST_CASE("an elliptic summit satisfies both Hertz equations and agrees with Hamrock-Brewe") {
    const AsperityMaterial m = steel_pair();
    for (double ratio : {1.5, 3.0, 10.0, 50.0}) {
        const double small = 2e-6, large = ratio * small;
        const auto law = numerics::summit_contact_law(large, small, m);  // major axis along x
        const auto& h = law.hertz;
        CHECK(numerics::hertz_curvature_ratio(h.eccentricity) == Approx(ratio).epsilon(1e-10));
        const double omega = 0.5 * law.elastic_limit;
        const auto r = numerics::summit_response(law, m, omega);
        const double a = r.semi_axis_x, b = r.semi_axis_y;
        REQUIRE(a > b);
        // Johnson eqs 4.39-4.41 with p0 = 3F / (2 pi a b): A = 1/(2 R_large), B = 1/(2 R_small), delta
        const double p0 = 3 * r.load / (2 * kPi * a * b);
        const double e2 = 1 - (b / a) * (b / a);
        const double kk = std::comp_ellint_1(h.eccentricity), ee = std::comp_ellint_2(h.eccentricity);
        CHECK(p0 * b / (m.composite_modulus * e2 * a * a) * (kk - ee) == Approx(1 / (2 * large)).epsilon(1e-10));
        CHECK(p0 * b / (m.composite_modulus * e2 * a * a) * ((a * a / (b * b)) * ee - kk) ==
              Approx(1 / (2 * small)).epsilon(1e-10));
        CHECK(p0 * b * kk / m.composite_modulus == Approx(omega).epsilon(1e-10));
        CHECK(r.peak_pressure == Approx(p0).epsilon(1e-12));
        // Hamrock & Brewe 1983 fits (fits to a few per cent: k within 3.1 %, E and K within 2 % up to 50)
        CHECK(a / b == Approx(1.0339 * std::pow(ratio, 0.636)).epsilon(0.035));  // 3.1 % at 50
        CHECK(ee == Approx(1.0003 + 0.5968 / ratio).epsilon(0.02));
        CHECK(kk == Approx(1.5277 + 0.6023 * std::log(ratio)).epsilon(0.02));
        // the same summit turned by 90 degrees swaps the axes
        const auto turned = numerics::summit_response(numerics::summit_contact_law(small, large, m), m, omega);
        CHECK(turned.semi_axis_y == Approx(a).epsilon(1e-12));
        CHECK(turned.load == Approx(r.load).epsilon(1e-12));
    }
    // the root of the curvature ratio near a circle and for a long ridge (the ratio itself is
    // evaluated to about 1e-10 there: (K - E) / e^2 cancels just above the series limit e = 1e-3)
    for (double ratio : {1.0 + 1e-9, 1.000001, 1.0001, 1.01, 300.0, 3000.0}) {
        const auto h = numerics::elliptic_hertz(ratio * 2e-6, 2e-6);
        CHECK(numerics::hertz_curvature_ratio(h.eccentricity) == Approx(ratio).epsilon(1e-9));
    }
}

TEST_CASE("area and load are continuous at omega_e and omega_p and the mean pressure tends to H") {
    const AsperityMaterial m = steel_pair();
    for (double ratio : {1.0, 4.0}) {
        const auto law = numerics::summit_contact_law(4e-6 * ratio, 4e-6, m);
        const double eps = 1e-9;
        for (double limit : {law.elastic_limit, law.plastic_limit}) {
            const auto below = numerics::summit_response(law, m, limit * (1 - eps));
            const auto above = numerics::summit_response(law, m, limit * (1 + eps));
            CHECK(above.area == Approx(below.area).epsilon(1e-7));
            CHECK(above.load == Approx(below.load).epsilon(1e-7));
        }
        CHECK(numerics::summit_response(law, m, law.elastic_limit * (1 + eps)).regime == AsperityRegime::elastoplastic);
        // the mean pressure starts at k H with the elastic slope k H / (2 omega_e) ...
        const double we = law.elastic_limit, step = 1e-6 * we;
        const double p1 = numerics::summit_response(law, m, we + step).mean_pressure;
        CHECK((p1 - m.onset_factor * m.hardness) / step ==
              Approx(m.onset_factor * m.hardness / (2 * we)).epsilon(1e-3));
        // ... and rises monotonically to H, as does the load
        double previous_p = 0.0, previous_f = 0.0;
        for (int n = 1; n <= 2000; ++n) {
            const double omega = law.plastic_limit * 1.2 * n / 2000.0;
            const auto r = numerics::summit_response(law, m, omega);
            CHECK(r.mean_pressure >= previous_p * (1 - 1e-12));
            CHECK(r.load > previous_f);
            CHECK(r.mean_pressure <= m.hardness * (1 + 1e-12));
            previous_p = r.mean_pressure;
            previous_f = r.load;
        }
        CHECK(numerics::summit_response(law, m, law.plastic_limit * (1 - 1e-4)).mean_pressure ==
              Approx(m.hardness).epsilon(1e-6));
        CHECK(numerics::summit_response(law, m, we + 0.5 * (law.plastic_limit - we)).plastic_fraction ==
              Approx(0.5).epsilon(1e-12));
    }
}

TEST_CASE("the separation balances the load over the summits") {
    const AsperityMaterial m = steel_pair();
    // identical elastic summits at one height: F = N (4/3) E* beta^(1/2) (z - d)^(3/2)
    const double beta = 4e-6, z = 0.3e-6;
    const std::size_t count = 25;
    std::vector<numerics::SummitContactLaw> laws(count, numerics::summit_contact_law(beta, beta, m));
    std::vector<double> heights(count, z);
    std::vector<std::size_t> members(count);
    for (std::size_t n = 0; n < count; ++n) members[n] = n;
    const double omega = 0.7 * laws[0].elastic_limit;
    const double load = count * 4.0 / 3.0 * m.composite_modulus * std::sqrt(beta) * std::pow(omega, 1.5);
    auto result = numerics::balance_separation(laws, heights, members, m, load);
    REQUIRE(result.converged);
    CHECK(result.separation == Approx(z - omega).epsilon(1e-10));
    CHECK(result.load == Approx(load).epsilon(1e-12));

    // random summits across all three regimes: the load carried is the load asked for
    std::mt19937_64 random(3);
    std::uniform_real_distribution<double> radius(1e-6, 2e-5), height(0.0, 0.5e-6);
    laws.clear();
    heights.clear();
    members.clear();
    for (std::size_t n = 0; n < 200; ++n) {
        laws.push_back(numerics::summit_contact_law(radius(random), radius(random), m));
        heights.push_back(height(random));
        if (n % 2 == 0) members.push_back(n);
    }
    for (double target : {1e-4, 0.1, 10.0}) {
        result = numerics::balance_separation(laws, heights, members, m, target);
        REQUIRE(result.converged);
        double carried = 0.0;
        for (std::size_t n : members) carried += numerics::summit_load(laws[n], m, heights[n] - result.separation);
        CHECK(carried == Approx(target).epsilon(1e-11));
        CHECK(result.iterations < 100);
    }
    // nothing to carry: the flat just touches the highest summit
    result = numerics::balance_separation(laws, heights, members, m, 0.0);
    CHECK(result.converged);
    CHECK(numerics::summit_load(laws[members[0]], m, heights[members[0]] - result.separation) == 0.0);
}
