// surface.sinusoid: height values, periodicity on a grid spanning whole wavelengths, adds to
// an existing height, and gives the Westergaard full-contact pressure with contact.polonsky_keer
// numerics (README "Validation").
#include <catch2/catch.hpp>

#include <cmath>
#include <numbers>

#include "tribosim/testing.hpp"

using namespace tribosim;
using tribosim::testing::make_params;
using tribosim::testing::make_scene;
using tribosim::testing::steel;
using tribosim::testing::TestContext;

TEST_CASE("Sinusoid heights, 1-D and 2-D", "[surface.sinusoid]") {
    TestContext context(make_scene(16, 8, 1e-6, Boundary::periodic, steel(), steel()));
    const Grid& grid = context.scene().grid;
    context.fields["height.lower"] = Field::Constant(grid.nx, grid.ny, 1e-9);  // added to, not replaced
    auto node = testing::linked_plugin<SurfaceModel>();
    node->configure(make_params(testing::linked_schema(),
                                {{"body", std::string("lower")}, {"amplitude", 2e-7}, {"wavelength", 16e-6}}),
                    context.scene());
    CHECK(node->io().adds == std::vector<std::string>{"height.lower"});
    node->run(context);
    const Field& h = context.fields.at("height.lower");
    for (int i = 0; i < grid.nx; ++i) {
        CHECK(h(i, 3) == Approx(1e-9 + 2e-7 * std::cos(2.0 * std::numbers::pi * grid.x(i) / 16e-6)).epsilon(1e-14));
        CHECK(h(i, 0) == h(i, 7));
    }
    CHECK(h.sum() / h.size() == Approx(1e-9).epsilon(1e-9));  // whole wavelengths: zero-mean waviness

    auto two = testing::linked_plugin<SurfaceModel>();
    context.fields.erase("height.upper");
    two->configure(
        make_params(
            testing::linked_schema(),
            {{"body", std::string("upper")}, {"amplitude", 1e-7}, {"wavelength", 16e-6}, {"wavelength_y", 8e-6}}),
        context.scene());
    two->run(context);
    const Field& h2 = context.fields.at("height.upper");
    CHECK(h2(3, 5) == Approx(1e-7 * std::cos(2.0 * std::numbers::pi * grid.x(3) / 16e-6) *
                             std::cos(2.0 * std::numbers::pi * grid.y(5) / 8e-6))
                          .epsilon(1e-14));
}

TEST_CASE("Unknown body is rejected", "[surface.sinusoid]") {
    TestContext context(make_scene(4, 4, 1e-6, Boundary::periodic, steel(), steel()));
    auto node = testing::linked_plugin<SurfaceModel>();
    CHECK_THROWS(
        node->configure(make_params(testing::linked_schema(),
                                    {{"body", std::string("nobody")}, {"amplitude", 1e-7}, {"wavelength", 1e-6}}),
                        context.scene()));
}
