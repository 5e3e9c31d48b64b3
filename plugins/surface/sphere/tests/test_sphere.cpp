// Requirement: surface.sphere gives h = -r^2/(2R) (parabolic) or -(R - sqrt(R^2 - r^2))
// (exact) about its centre, and refuses an exact sphere smaller than the grid (README).
#include <catch2/catch.hpp>
#include <cmath>

#include "tribosim/testing.hpp"

using namespace tribosim;
using namespace tribosim::testing;

namespace {
Field run_sphere(const Scene& scene, const std::map<std::string, ParamValue>& values) {
    auto node = configured_plugin<SurfaceModel>(values, scene);
    TestContext context(scene);
    node->run(context);
    return context.field("height.upper");
}
}  // namespace

TEST_CASE("surface.sphere: parabolic and exact profiles against the formulas") {
    const Scene scene = make_scene(32, 32, 10e-6, Boundary::non_periodic, steel(), steel());
    const double radius = 1e-3, xc = 20e-6, yc = -15e-6;
    const Field parabolic = run_sphere(
        scene, {{"body", std::string("upper")}, {"radius", radius}, {"centre", std::vector<double>{xc, yc}}});
    const Field exact = run_sphere(scene, {{"body", std::string("upper")},
                                           {"radius", radius},
                                           {"profile", std::string("exact")},
                                           {"centre", std::vector<double>{xc, yc}}});
    double max_difference = 0.0;
    for (int i = 0; i < 32; ++i)
        for (int j = 0; j < 32; ++j) {
            const double r2 = std::pow(scene.grid.x(i) - xc, 2) + std::pow(scene.grid.y(j) - yc, 2);
            REQUIRE(parabolic(i, j) == Approx(-r2 / (2 * radius)).epsilon(1e-14));
            // naive R - sqrt(R^2 - r^2) loses ~eps R to cancellation: absolute margin 1e-18 m
            REQUIRE(exact(i, j) == Approx(-(radius - std::sqrt(radius * radius - r2))).epsilon(1e-12).margin(1e-18));
            // exact lies below the parabola by r^4/(8 R^3) + r^6/(16 R^5) + O(r^8/R^7) (series of the root)
            const double difference = parabolic(i, j) - exact(i, j);
            REQUIRE(difference ==
                    Approx(r2 * r2 / (8 * std::pow(radius, 3)) + r2 * r2 * r2 / (16 * std::pow(radius, 5)))
                        .epsilon(0.005)
                        .margin(1e-18));
            max_difference = std::max(max_difference, difference);
        }
    REQUIRE(max_difference > 0.0);
}

TEST_CASE("surface.sphere: exact sphere smaller than the grid is refused") {
    const Scene scene = make_scene(32, 32, 10e-6, Boundary::non_periodic, steel(), steel());
    REQUIRE_THROWS_AS(
        configured_plugin<SurfaceModel>(
            {{"body", std::string("upper")}, {"radius", 100e-6}, {"profile", std::string("exact")}}, scene),
        ParameterError);
    // the parabolic profile has no such limit
    REQUIRE_NOTHROW(configured_plugin<SurfaceModel>({{"body", std::string("upper")}, {"radius", 100e-6}}, scene));
}
