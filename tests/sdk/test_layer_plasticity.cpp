// Stress state and J2 return of the chemical layer (numerics/layer_plasticity.hpp) against
// closed forms: pure pressure, pure shear, the Hertz centre, isochoric flow.
#include <catch2/catch.hpp>

#include <cmath>

#include "tribosim/numerics/layer_plasticity.hpp"

using namespace tribosim;
using namespace tribosim::numerics;

namespace {

const IsotropicElasticity steel{210e9, 0.3};

LayerProperties layer(double e, double yield, double slope = 0.0) {
    LayerProperties l;
    l.youngs_modulus = e;
    l.yield_stress = yield;
    l.poisson_ratio = 0.3;
    l.hydrostatic_yield_slope = slope;
    return l;
}

double trace(const StressTensor& s) {
    return s.xx + s.yy + s.zz;
}

}  // namespace

TEST_CASE("layer return: pure pressure yields at p = sigma_y (thesis) and sigma_y (1 - nu)/(1 - 2 nu) (thin film)") {
    const StressTensor none{};
    const LayerProperties l = layer(80e9, 0.7e9);
    // thesis form: sigma = diag(0, 0, -p), von Mises = p
    const auto below = layer_return(none, 0.7e9 * (1.0 - 1e-9), 0.0, 0.0, steel, l, LayerStressForm::thesis);
    CHECK_FALSE(below.yielded);
    CHECK(below.von_mises == Approx(0.7e9 * (1.0 - 1e-9)).epsilon(1e-14));
    const auto above = layer_return(none, 0.7e9 * (1.0 + 1e-6), 0.0, 0.0, steel, l, LayerStressForm::thesis);
    CHECK(above.yielded);
    CHECK(above.plastic_strain_zz < 0.0);
    // thin film: sigma_xx = sigma_yy = -nu/(1 - nu) p, von Mises = p (1 - 2 nu)/(1 - nu)
    const double onset = 0.7e9 * 0.7 / 0.4;  // 1.225 GPa
    const auto film = layer_return(none, 1e9, 0.0, 0.0, steel, l, LayerStressForm::thin_film);
    CHECK(film.trial.xx == Approx(-1e9 * 0.3 / 0.7).epsilon(1e-13));
    CHECK(film.trial.zz == -1e9);
    CHECK(film.von_mises == Approx(1e9 * 0.4 / 0.7).epsilon(1e-13));
    CHECK_FALSE(layer_return(none, onset * (1.0 - 1e-9), 0.0, 0.0, steel, l, LayerStressForm::thin_film).yielded);
    CHECK(layer_return(none, onset * (1.0 + 1e-9), 0.0, 0.0, steel, l, LayerStressForm::thin_film).yielded);
}

TEST_CASE("layer return: pure shear yields at sigma_y / sqrt 3") {
    const LayerProperties l = layer(80e9, 0.7e9);
    const double tau = 0.7e9 / std::sqrt(3.0);
    for (auto form : {LayerStressForm::thesis, LayerStressForm::thin_film}) {
        const auto at = layer_return(StressTensor{}, 0.0, tau * (1.0 - 1e-9), 0.0, steel, l, form);
        CHECK_FALSE(at.yielded);
        CHECK(at.von_mises == Approx(0.7e9).epsilon(1e-8));
        const auto past = layer_return(StressTensor{}, 0.0, 0.0, tau * (1.0 + 1e-9), steel, l, form);
        CHECK(past.yielded);
        CHECK(past.plastic_strain_zz == Approx(0.0).margin(1e-18));  // pure shear: no thinning
    }
}

TEST_CASE("layer return: below yield the plastic strain is exactly zero") {
    StressTensor bulk;
    bulk.xx = -0.4e9;
    bulk.yy = -0.3e9;
    bulk.zz = -0.5e9;
    bulk.xy = 0.05e9;
    const auto state = layer_return(bulk, 0.5e9, 0.05e9, 0.02e9, steel, layer(40e9, 0.7e9), LayerStressForm::thesis);
    REQUIRE_FALSE(state.yielded);
    CHECK(state.plastic_multiplier == 0.0);
    CHECK(state.plastic_strain_zz == 0.0);
    for (int c = 0; c < 6; ++c) CHECK(state.plastic_strain[c] == 0.0);
    CHECK(layer_indentation(state.plastic_strain_zz, 100e-9) == 0.0);
}

TEST_CASE("layer return: flow is isochoric, the return lands on the yield surface and keeps p_h") {
    StressTensor bulk;
    bulk.xx = -1.1e9;
    bulk.yy = -0.7e9;
    bulk.zz = -1.5e9;
    bulk.xy = 0.2e9;
    bulk.xz = -0.1e9;
    for (auto form : {LayerStressForm::thesis, LayerStressForm::thin_film}) {
        const auto state = layer_return(bulk, 1.5e9, 0.3e9, -0.1e9, steel, layer(40e9, 0.3e9, 0.2), form);
        REQUIRE(state.yielded);
        CHECK(std::abs(trace(state.plastic_strain)) <= 1e-15);
        CHECK(von_mises_stress(state.stress) == Approx(state.yield_stress).epsilon(1e-12));
        CHECK(-trace(state.stress) / 3.0 == Approx(state.hydrostatic_pressure).epsilon(1e-13));
        CHECK(state.yield_stress == Approx(0.3e9 + 0.2 * state.hydrostatic_pressure).epsilon(1e-14));
        // equivalent plastic strain of the increment equals d_lambda
        const auto& e = state.plastic_strain;
        const double eq = std::sqrt(
            2.0 / 3.0 * (e.xx * e.xx + e.yy * e.yy + e.zz * e.zz + 2.0 * (e.xy * e.xy + e.xz * e.xz + e.yz * e.yz)));
        CHECK(eq == Approx(state.plastic_multiplier).epsilon(1e-12));
        // d_lambda = (q - sigma_y) / (3 G_l)
        CHECK(state.plastic_multiplier ==
              Approx((state.von_mises - state.yield_stress) / (3.0 * 40e9 / 2.6)).epsilon(1e-12));
        CHECK(layer_indentation(state.plastic_strain_zz, 100e-9) == Approx(-state.plastic_strain_zz * 100e-9));
    }
}

TEST_CASE("layer return: pressure-dependent yield in p_h (Ch. 4.3 eq. 4-2), thesis form under pure pressure") {
    // sigma = diag(0, 0, -p): q = p, p_h = p/3, yield when p = sigma_y0 / (1 - alpha/3)
    const double onset = 0.5e9 / (1.0 - 0.2 / 3.0);
    const LayerProperties l = layer(40e9, 0.5e9, 0.2);
    CHECK_FALSE(layer_return(StressTensor{}, onset * (1.0 - 1e-9), 0, 0, steel, l, LayerStressForm::thesis).yielded);
    CHECK(layer_return(StressTensor{}, onset * (1.0 + 1e-9), 0, 0, steel, l, LayerStressForm::thesis).yielded);
}

TEST_CASE("layer return: the pre-stress is 2 G_l eps + lambda_l tr(eps) with eps_zz of the bulk set to zero") {
    StressTensor bulk;
    bulk.xx = -0.5e9;  // uniaxial in-plane bulk stress: eps_xx = s/E_b, eps_yy = eps_zz = -nu s/E_b
    bulk.xy = 0.1e9;
    const LayerProperties l = layer(80e9, 10e9);
    const auto t = layer_trial_stress(bulk, 0.0, 0.0, 0.0, steel, l, LayerStressForm::thesis);
    const double ex = -0.5e9 / 210e9, ey = 0.3 * 0.5e9 / 210e9;
    const double two_g = 80e9 / 1.3, lambda = 0.3 * 80e9 / (1.3 * 0.4);
    CHECK(t.xx == Approx(two_g * ex + lambda * (ex + ey)).epsilon(1e-13));
    CHECK(t.yy == Approx(two_g * ey + lambda * (ex + ey)).epsilon(1e-13));
    CHECK(t.zz == Approx(lambda * (ex + ey)).epsilon(1e-13));
    CHECK(t.xy == Approx(two_g * 1.3 * 0.1e9 / 210e9).epsilon(1e-13));
    // the layer of the bulk's own modulus reproduces the bulk's in-plane stress in the thin-film form
    const auto same = layer_trial_stress(bulk, 0.0, 0.0, 0.0, steel, layer(210e9, 10e9), LayerStressForm::thin_film);
    CHECK(same.xx == Approx(-0.5e9).epsilon(1e-12));
    CHECK(same.yy == Approx(0.0).margin(1e-3));
    CHECK(same.zz == 0.0);
}

TEST_CASE("layer return: Hertz centre, p = 1 GPa, E_l = 40 GPa, mu = 0.14: 0.99 GPa (thesis) vs 0.56 GPa (thin film)") {
    // frictionless bulk stress at the centre of a circular Hertz contact (Johnson eq. 3.45):
    // sigma_xx = sigma_yy = -(1 + 2 nu)/2 p0, sigma_zz = -p0 (steel, nu = 0.3); the traction
    // mu p acts on the layer only. Bulk strain eps_xx = eps_yy = -0.26 p0 / E_b.
    const double p0 = 1e9;
    StressTensor bulk;
    bulk.xx = bulk.yy = -0.8 * p0;
    bulk.zz = -p0;
    const LayerProperties l = layer(40e9, 10e9);
    const double ex = -0.26 * p0 / 210e9;
    const double two_g = 40e9 / 1.3, lambda = 0.3 * 40e9 / (1.3 * 0.4);
    // thesis: sigma_xx = 2G ex + 2 lambda ex = -95.24 MPa, sigma_zz = 2 lambda ex - p = -1057.1 MPa
    const double thesis_xx = two_g * ex + 2.0 * lambda * ex;
    const double thesis_zz = 2.0 * lambda * ex - p0;
    const double thesis_vm = std::sqrt((thesis_xx - thesis_zz) * (thesis_xx - thesis_zz) + 3.0 * 0.14 * 0.14 * p0 * p0);
    const auto thesis = layer_return(bulk, p0, 0.14 * p0, 0.0, steel, l, LayerStressForm::thesis);
    CHECK(thesis.trial.xx == Approx(-95.238e6).epsilon(1e-4));
    CHECK(thesis.trial.zz == Approx(-1057.14e6).epsilon(1e-5));
    CHECK(thesis.von_mises == Approx(thesis_vm).epsilon(1e-12));
    CHECK(thesis.von_mises == Approx(0.99e9).epsilon(5e-3));  // 0.9920 GPa
    // thin film: sigma_xx = 2G ex + 2 G lambda/(lambda + 2G) 2 ex - nu/(1 - nu) p = -499.3 MPa
    const double film_xx = two_g * ex + two_g * lambda / (lambda + two_g) * 2.0 * ex - 0.3 / 0.7 * p0;
    const double film_vm = std::sqrt((film_xx + p0) * (film_xx + p0) + 3.0 * 0.14 * 0.14 * p0 * p0);
    const auto film = layer_return(bulk, p0, 0.14 * p0, 0.0, steel, l, LayerStressForm::thin_film);
    CHECK(film.trial.xx == Approx(film_xx).epsilon(1e-12));
    CHECK(film.trial.xx == Approx(-499.32e6).epsilon(1e-4));
    CHECK(film.von_mises == Approx(film_vm).epsilon(1e-12));
    CHECK(film.von_mises == Approx(0.5563e9).epsilon(1e-3));
    CHECK(thesis.von_mises / film.von_mises == Approx(1.783).epsilon(1e-3));
}

TEST_CASE("layer return over a grid equals the point function and leaves out-of-contact cells at zero") {
    const int nx = 3, ny = 4;
    std::array<Field, 6> bulk;
    for (int c = 0; c < 6; ++c) bulk[c] = Field::Zero(nx, ny);
    Field pressure = Field::Zero(nx, ny), tx = Field::Zero(nx, ny);
    for (int i = 0; i < nx; ++i)
        for (int j = 0; j < ny; ++j) {
            const double p = (i == 0 && j == 0) ? 0.0 : 0.3e9 * (i + 1) + 0.1e9 * j;
            pressure(i, j) = p;
            tx(i, j) = 0.14 * p;
            bulk[0](i, j) = bulk[1](i, j) = -0.8 * p;
            bulk[2](i, j) = -p;
        }
    const std::array<const Field*, 6> refs{&bulk[0], &bulk[1], &bulk[2], &bulk[3], &bulk[4], &bulk[5]};
    Field strain = Field::Constant(nx, ny, 7.0), vm = Field::Constant(nx, ny, 7.0);
    // anvil-like properties: E grows with the cell's pressure
    const auto properties = [](double p) { return layer(40e9 + 35.0 * p, 0.7e9); };
    layer_return_field(refs, pressure, &tx, nullptr, steel, properties, LayerStressForm::thesis, strain, &vm);
    CHECK(strain(0, 0) == 0.0);
    CHECK(vm(0, 0) == 0.0);
    int yielded = 0;
    for (int i = 0; i < nx; ++i)
        for (int j = 0; j < ny; ++j) {
            if (i == 0 && j == 0) continue;
            StressTensor s;
            s.xx = s.yy = bulk[0](i, j);
            s.zz = bulk[2](i, j);
            const auto point = layer_return(s, pressure(i, j), tx(i, j), 0.0, steel, properties(pressure(i, j)),
                                            LayerStressForm::thesis);
            CHECK(strain(i, j) == point.plastic_strain_zz);
            CHECK(vm(i, j) == point.von_mises);
            yielded += point.yielded ? 1 : 0;
        }
    CHECK(yielded > 0);
    CHECK(yielded < nx * ny - 1);
    Field wrong = Field::Zero(2, 2);
    CHECK_THROWS_AS(layer_return_field(refs, pressure, &wrong, nullptr, steel, properties, LayerStressForm::thesis,
                                       strain, nullptr),
                    std::invalid_argument);
}

TEST_CASE("layer return: bad layer constants and form names are rejected") {
    CHECK_THROWS_AS(layer_return(StressTensor{}, 1e9, 0, 0, steel, layer(0.0, 1e9), LayerStressForm::thesis),
                    std::invalid_argument);
    LayerProperties l = layer(40e9, 1e9);
    l.poisson_ratio = 0.5;
    CHECK_THROWS_AS(layer_return(StressTensor{}, 1e9, 0, 0, steel, l, LayerStressForm::thesis), std::invalid_argument);
    CHECK(layer_stress_form_from_string("thin_film") == LayerStressForm::thin_film);
    CHECK_THROWS_AS(layer_stress_form_from_string("consistent"), std::invalid_argument);
}
