// growth.diffusion: X = sqrt(2 D C0 t/(W_c rho)), D = D0 exp(-E_a/(R T)), T absolute (eqs 2-2,
// 2-3 corrected); all parameters required.
#include <catch2/catch.hpp>

#include <cmath>
#include <string>

#include "tribosim/testing.hpp"

using namespace tribosim;

namespace {

const std::map<std::string, ParamValue> base{{"diffusivity_prefactor", 1e-12},
                                             {"activation_energy", 2.0 * 8.314462618 * 1000.0},
                                             {"surface_concentration", 50.0},
                                             {"mass_fraction", 0.25},
                                             {"compound_density", 2500.0}};

std::unique_ptr<GrowthModel> growth(const std::map<std::string, ParamValue>& values) {
    return testing::configured_plugin<GrowthModel>(
        values, testing::make_scene(4, 4, 1e-6, Boundary::non_periodic, testing::steel(), testing::steel()));
}

}  // namespace

TEST_CASE("growth.diffusion: the closed form, parabolic in t and Arrhenius in absolute T") {
    const auto g = growth(base);
    // E_a/R = 2000 K, at 1000 K: D = 1e-12 e^-2; 2 C0/(W_c rho) = 100/625 = 0.16
    const double d = 1e-12 * std::exp(-2.0);
    CHECK(g->thickness(3.0, 1000.0) == Approx(std::sqrt(2.0 * d * 50.0 * 3.0 / (0.25 * 2500.0))).epsilon(1e-13));
    CHECK(g->thickness(4.0, 1000.0) == Approx(2.0 * g->thickness(1.0, 1000.0)).epsilon(1e-14));
    // effective K = sqrt(2 D C0/(W_c rho)) goes as exp(-E_a/(2 R T)): ratio between 500 K and 1000 K is e^-1
    CHECK(g->thickness(1.0, 500.0) / g->thickness(1.0, 1000.0) == Approx(std::exp(-1.0)).epsilon(1e-13));
    CHECK(g->time_to_grow(g->thickness(0.2, 400.0), 400.0) == Approx(0.2).epsilon(1e-12));
    CHECK(std::string(testing::linked_plugin_info().name) == "growth.diffusion");
}

TEST_CASE("growth.diffusion: every material parameter is required, bad input names the key") {
    for (const auto& [key, value] : base) {
        auto missing = base;
        missing.erase(key);
        try {
            growth(missing);
            FAIL("no error for a missing " + key);
        } catch (const InputError& error) {
            CHECK(error.where() == key);
        }
    }
    const auto g = growth(base);
    try {
        g->thickness(1.0, -5.0);
        FAIL("no error");
    } catch (const InputError& error) {
        CHECK(error.where() == "temperature");
    }
    try {
        g->thickness(-1.0, 300.0);
        FAIL("no error");
    } catch (const InputError& error) {
        CHECK(error.where() == "time");
    }
}
