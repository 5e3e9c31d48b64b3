// growth.tabulated: Table 4-2 at its nodes, linear in T between them, the Ch. 4.1 example, and
// errors that name the key.
#include <catch2/catch.hpp>

#include <cmath>
#include <string>

#include "tribosim/testing.hpp"

using namespace tribosim;

namespace {

Scene scene() {
    return testing::make_scene(4, 4, 1e-6, Boundary::non_periodic, testing::steel(), testing::steel());
}

std::unique_ptr<GrowthModel> growth(const std::map<std::string, ParamValue>& values = {}) {
    return testing::configured_plugin<GrowthModel>(values, scene());
}

template <class F>
std::string where_of(F&& f) {
    try {
        f();
    } catch (const InputError& error) {
        return error.where();
    }
    return "no error";
}

}  // namespace

TEST_CASE("growth.tabulated: the entry point names the plugin") {
    CHECK(std::string(testing::linked_plugin_info().name) == "growth.tabulated");
    CHECK(std::string(testing::linked_plugin_info().kind) == "growth");
}

TEST_CASE("growth.tabulated: Table 4-2 at its nodes (exact) and linear between them") {
    const auto g = growth();
    const double t = 4.0;  // sqrt(t) = 2
    CHECK(g->thickness(t, 323.15) == Approx(2.0 * 2.451e-9).epsilon(1e-15));
    CHECK(g->thickness(t, 373.15) == Approx(2.0 * 3.644e-9).epsilon(1e-15));
    CHECK(g->thickness(t, 423.15) == Approx(2.0 * 4.620e-9).epsilon(1e-15));
    CHECK(g->thickness(t, 473.15) == Approx(2.0 * 4.916e-9).epsilon(1e-15));
    // 125 C: halfway between 100 C and 150 C
    CHECK(g->thickness(1.0, 398.15) == Approx(0.5 * (3.644e-9 + 4.620e-9)).epsilon(1e-12));
    // inverse
    CHECK(g->time_to_grow(g->thickness(0.3, 400.0), 400.0) == Approx(0.3).epsilon(1e-12));
}

TEST_CASE("growth.tabulated: Ch. 4.1 example, 2.04 nm per cycle at 100 C; 1.37 / 2.59 / 2.75 nm at 50 / 150 / 200 C") {
    const auto g = growth();
    const double t_gr = (0.31415 - 300e-6) / 1.0;  // eq. 3-11
    CHECK(g->thickness(t_gr, 373.15) == Approx(2.04e-9).epsilon(5e-3));
    CHECK(g->thickness(t_gr, 323.15) == Approx(1.373e-9).epsilon(1e-3));
    CHECK(g->thickness(t_gr, 423.15) == Approx(2.588e-9).epsilon(1e-3));
    CHECK(g->thickness(t_gr, 473.15) == Approx(2.754e-9).epsilon(1e-3));
}

TEST_CASE("growth.tabulated: outside the table an error naming temperature, or clamping when asked") {
    const auto g = growth();
    CHECK(where_of([&] { g->thickness(1.0, 300.0); }) == "temperature");
    CHECK(where_of([&] { g->thickness(1.0, 500.0); }) == "temperature");
    CHECK(where_of([&] { g->thickness(-1.0, 373.15); }) == "time");
    CHECK(where_of([&] { g->time_to_grow(-1e-9, 373.15); }) == "thickness");
    const auto clamped = growth({{"outside_table", std::string("clamp")}});
    CHECK(clamped->thickness(1.0, 300.0) == Approx(2.451e-9));
    CHECK(clamped->thickness(1.0, 600.0) == Approx(4.916e-9));
}

TEST_CASE("growth.tabulated: a bad table names its key") {
    CHECK(where_of([] {
              growth({{"temperatures", std::vector<double>{300.0, 400.0, 350.0}},
                      {"rate_constants", std::vector<double>{1e-9, 2e-9, 3e-9}}});
          }) == "temperatures");
    CHECK(where_of([] { growth({{"temperatures", std::vector<double>{300.0, 400.0}}}); }) == "rate_constants");
    CHECK(where_of([] {
              growth({{"temperatures", std::vector<double>{300.0}}, {"rate_constants", std::vector<double>{1e-9}}});
          }) == "temperatures");
    CHECK(where_of([] {
              growth({{"rate_constants", std::vector<double>{1e-9, -2e-9, 3e-9, 4e-9}}});
          }) == "rate_constants");
}
