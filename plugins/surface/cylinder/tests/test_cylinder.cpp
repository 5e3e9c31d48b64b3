// Requirement: surface.cylinder has its axis along y: h = -(x - xc)^2/(2R), independent of y
// (README). Thesis Paper C line contact R = 8 mm gives 2b = 0.28 mm; here only the geometry.
#include <catch2/catch.hpp>
#include <cmath>

#include "tribosim/testing.hpp"

using namespace tribosim;
using namespace tribosim::testing;

TEST_CASE("surface.cylinder: axis along y, parabolic and exact") {
    const Scene scene = make_scene(40, 8, 5e-6, Boundary::line_contact, steel(), steel());
    const double radius = 8e-3, xc = -12e-6;
    for (const std::string profile : {"parabolic", "exact"}) {
        auto node = configured_plugin<SurfaceModel>({{"body", std::string("upper")},
                                                     {"radius", radius},
                                                     {"profile", profile},
                                                     {"centre", std::vector<double>{xc, 3e-6}}},
                                                    scene);
        TestContext context(scene);
        node->run(context);
        const Field& h = context.field("height.upper");
        for (int i = 0; i < 40; ++i) {
            const double x2 = std::pow(scene.grid.x(i) - xc, 2);
            const double expected =
                profile == "exact" ? -(radius - std::sqrt(radius * radius - x2)) : -x2 / (2 * radius);
            // naive exact formula loses ~eps R to cancellation: absolute margin 1e-17 m
            for (int j = 0; j < 8; ++j) REQUIRE(h(i, j) == Approx(expected).epsilon(1e-12).margin(1e-17));
        }
    }
}
