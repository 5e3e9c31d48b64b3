// Requirement: surface.ellipsoid is h = -(x^2/(2 Rx) + y^2/(2 Ry)) about its centre; with
// Rx = Ry it equals the parabolic sphere (README).
#include <catch2/catch.hpp>
#include <cmath>

#include "tribosim/numerics/surface_geometry.hpp"
#include "tribosim/testing.hpp"

using namespace tribosim;
using namespace tribosim::testing;

TEST_CASE("surface.ellipsoid: barrel profile against the formula, additive on a body") {
    const Scene scene = make_scene(24, 20, 4e-6, Boundary::non_periodic, steel(), steel());
    const double rx = 2e-3, ry = 50e-3, xc = 8e-6, yc = 4e-6;
    auto node = configured_plugin<SurfaceModel>(
        {{"body", std::string("lower")}, {"radius_x", rx}, {"radius_y", ry}, {"centre", std::vector<double>{xc, yc}}},
        scene);
    TestContext context(scene);
    node->run(context);
    node->run(context);  // a second adder on the same body doubles the profile
    const Field& h = context.field("height.lower");
    for (int i = 0; i < 24; ++i)
        for (int j = 0; j < 20; ++j) {
            const double dx = scene.grid.x(i) - xc, dy = scene.grid.y(j) - yc;
            REQUIRE(h(i, j) == Approx(-2.0 * (dx * dx / (2 * rx) + dy * dy / (2 * ry))).epsilon(1e-14));
        }
    REQUIRE(h.maxCoeff() <= 0.0);
}

TEST_CASE("surface.ellipsoid: initial separation of two bodies is zero at the apex, >= 0") {
    const Scene scene = make_scene(21, 21, 4e-6, Boundary::non_periodic, steel(), steel());
    auto upper = configured_plugin<SurfaceModel>(
        {{"body", std::string("upper")}, {"radius_x", 1e-3}, {"radius_y", 2e-3}}, scene);
    auto lower = configured_plugin<SurfaceModel>(
        {{"body", std::string("lower")}, {"radius_x", 3e-3}, {"radius_y", 2e-3}}, scene);
    TestContext context(scene);
    upper->run(context);
    lower->run(context);
    const Field gap = numerics::initial_separation(context.field("height.upper"), context.field("height.lower"));
    REQUIRE(gap.minCoeff() == 0.0);
    REQUIRE(gap(10, 10) == 0.0);
    // composite curvature 1/R = 1/R1 + 1/R2 in each direction (Johnson 1985, eq. 4.12 ff.)
    const double x = scene.grid.x(20);
    REQUIRE(gap(20, 10) == Approx(x * x / 2 * (1 / 1e-3 + 1 / 3e-3)).epsilon(1e-12));
}
