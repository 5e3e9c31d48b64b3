// growth.arrhenius: K = K_inf exp(-Q/(R T)) in absolute T; the default fit of Table 4-2 and its
// residuals (README).
#include <catch2/catch.hpp>

#include <cmath>
#include <functional>
#include <string>

#include "tribosim/testing.hpp"

using namespace tribosim;

namespace {

std::unique_ptr<GrowthModel> growth(const std::map<std::string, ParamValue>& values = {}) {
    return testing::configured_plugin<GrowthModel>(
        values, testing::make_scene(4, 4, 1e-6, Boundary::non_periodic, testing::steel(), testing::steel()));
}

std::string where_of(const std::function<void()>& f) {
    try {
        f();
    } catch (const InputError& error) {
        return error.where();
    }
    return "no error";
}

}  // namespace

TEST_CASE("growth.arrhenius: the closed form with T absolute") {
    const auto g = growth({{"rate_constant_limit", 1e-8}, {"activation_energy", 8314.462618}});
    // Q/R = 1000 K: at 500 K, K = 1e-8 e^-2
    CHECK(g->thickness(9.0, 500.0) == Approx(3.0 * 1e-8 * std::exp(-2.0)).epsilon(1e-13));
    CHECK(g->time_to_grow(g->thickness(0.7, 350.0), 350.0) == Approx(0.7).epsilon(1e-12));
    CHECK(std::string(testing::linked_plugin_info().name) == "growth.arrhenius");
}

TEST_CASE("growth.arrhenius: the default fit reproduces Table 4-2 within its stated residuals") {
    const auto g = growth();
    const double table[4][3] = {// T (K), K (nm/s^0.5), residual (fit/table - 1) of the README
                                {323.15, 2.451, 0.0445},
                                {373.15, 3.644, -0.0492},
                                {423.15, 4.620, -0.0551},
                                {473.15, 4.916, 0.0656}};
    for (const auto& row : table) {
        const double fit = g->thickness(1.0, row[0]) * 1e9;
        CHECK(fit / row[1] - 1.0 == Approx(row[2]).margin(2e-4));
    }
}

TEST_CASE("growth.arrhenius: bad input names the key") {
    const auto g = growth();
    CHECK(where_of([&] { g->thickness(1.0, 0.0); }) == "temperature");
    CHECK(where_of([&] { g->thickness(1.0, -20.0); }) == "temperature");
    CHECK(where_of([&] { g->thickness(-1.0, 373.15); }) == "time");
    CHECK(where_of([&] { g->time_to_grow(-1.0, 373.15); }) == "thickness");
}
