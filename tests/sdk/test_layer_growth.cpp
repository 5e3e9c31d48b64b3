// Per-cycle growth allowance of the chemical layer (numerics/layer_growth.hpp) against the
// thesis's Ch. 4.1 / Paper F example and the Paper E smooth case.
#include <catch2/catch.hpp>

#include <cmath>
#include <numbers>
#include <stdexcept>

#include "tribosim/numerics/layer_growth.hpp"

using namespace tribosim;
using namespace tribosim::numerics;

namespace {

constexpr double k_100C = 3.644e-9;  // m/s^0.5, thesis Table 4-2 at 100 C

// X = K sqrt(t) with a fixed K, reached only through the GrowthModel interface.
class FixedParabolic final : public GrowthModel {
public:
    explicit FixedParabolic(double k) : k_(k) {}
    void configure(const Params&, const Scene&) override {}
    double thickness(double time, double) const override { return k_ * std::sqrt(time); }
    double time_to_grow(double thickness, double) const override { return (thickness / k_) * (thickness / k_); }

private:
    double k_;
};

}  // namespace

TEST_CASE("layer growth: Ch. 4.1 / Paper F example, t_gr = 0.3139 s, X = 2.04 nm, 2 % with h = 100 nm") {
    // a = 300 um, track 314.15 mm, 1 m/s (thesis l.503-515, Paper F l.2669)
    const double t_gr = growth_time(0.31415, 300e-6, 1.0);
    CHECK(t_gr == Approx(0.31385).epsilon(1e-12));
    const double x = regrowth_from_zero(k_100C, t_gr);
    CHECK(x == Approx(2.04e-9).epsilon(5e-3));  // thesis prints 2.04 nm (3 digits)
    CHECK(x == Approx(3.644e-9 * std::sqrt(0.31385)).epsilon(1e-12));
    CHECK(strain_allowance(x, 100e-9) == Approx(0.0204).epsilon(5e-3));
    // regrowth on the existing 100 nm layer: K^2 t_gr / (h + sqrt(h^2 - K^2 t_gr)) ~ 0.0208 nm
    const double on_layer = regrowth_on_layer(k_100C, t_gr, 100e-9);
    const double g = k_100C * k_100C * t_gr;
    CHECK(on_layer == Approx(100e-9 - std::sqrt(1e-14 - g)).epsilon(1e-6));
    CHECK(on_layer == Approx(g / 200e-9).epsilon(1e-3));
    CHECK(on_layer * 1e9 == Approx(0.02084).epsilon(1e-3));
    CHECK(x / on_layer > 95.0);
}

TEST_CASE("layer growth: Paper E smooth case, 0.79 nm per cycle") {
    // pin 6.2 mm diameter, 11 mm long, 225 N on steel (E = 210 GPa, nu = 0.3): Hertz line-contact
    // half-width b = sqrt(4 F R / (pi L E*)), track 14 mm, 0.3 m/s, 100 C (Paper E l.2212-2214)
    const double e_star = 210e9 / (2.0 * (1.0 - 0.09));
    const double b = std::sqrt(4.0 * 225.0 * 3.1e-3 / (std::numbers::pi * 0.011 * e_star));
    CHECK(2.0 * b == Approx(52.9e-6).epsilon(2e-3));
    const double t_gr = growth_time(0.014, 2.0 * b, 0.3);
    CHECK(t_gr == Approx(0.04649).epsilon(1e-3));
    const double x = regrowth_from_zero(k_100C, t_gr);
    CHECK(x == Approx(0.79e-9).epsilon(1e-2));                           // thesis: "1 nm approximately"
    CHECK(strain_allowance(x, 100e-9) == Approx(0.0079).epsilon(1e-2));  // "1 percent"
}

TEST_CASE("layer growth: the GrowthModel forms equal the closed forms, and the on-layer allowance saturates at h") {
    const FixedParabolic model(k_100C);
    const double t_gr = 0.31385;
    CHECK(growth_allowance(model, GrowthAllowance::from_zero, t_gr, 373.15, 100e-9) ==
          Approx(regrowth_from_zero(k_100C, t_gr)).epsilon(1e-14));
    CHECK(growth_allowance(model, GrowthAllowance::on_existing_layer, t_gr, 373.15, 100e-9) ==
          Approx(regrowth_on_layer(k_100C, t_gr, 100e-9)).epsilon(1e-6));
    // a thin layer regrows completely: K^2 t_gr > h^2 for h = 1 nm
    CHECK(regrowth_on_layer(k_100C, t_gr, 1e-9) == 1e-9);
    CHECK(growth_allowance(model, GrowthAllowance::on_existing_layer, t_gr, 373.15, 1e-9) == 1e-9);
    // small t: the on-layer allowance tends to K^2 t / (2 h)
    CHECK(regrowth_on_layer(k_100C, 1e-6, 100e-9) == Approx(k_100C * k_100C * 1e-6 / 200e-9).epsilon(1e-9));
}

TEST_CASE("layer growth: bad input is rejected") {
    CHECK_THROWS_AS(growth_time(0.1, 0.2, 1.0), std::invalid_argument);
    CHECK_THROWS_AS(growth_time(0.1, -1e-3, 1.0), std::invalid_argument);
    CHECK_THROWS_AS(growth_time(0.1, 1e-3, 0.0), std::invalid_argument);
    CHECK(growth_time(0.1, 0.0, -2.0) == Approx(0.05));
    CHECK_THROWS_AS(regrowth_from_zero(k_100C, -1.0), std::invalid_argument);
    CHECK_THROWS_AS(regrowth_on_layer(k_100C, 1.0, -1e-9), std::invalid_argument);
}
