// Requirement: surface.flat adds the plane offset + slope_x (x - xc) + slope_y (y - yc) to
// height.<body> and adds to (does not replace) what other nodes put there (README, Equations).
#include <catch2/catch.hpp>

#include "tribosim/testing.hpp"

using namespace tribosim;
using namespace tribosim::testing;

TEST_CASE("surface.flat: tilted plane against its formula, additive") {
    const Scene scene = make_scene(16, 12, 1e-6, Boundary::non_periodic, steel(), steel());
    auto node = configured_plugin<SurfaceModel>({{"body", std::string("lower")},
                                                 {"offset", 2e-6},
                                                 {"slope_x", 1e-3},
                                                 {"slope_y", -2e-3},
                                                 {"centre", std::vector<double>{1e-6, -3e-6}}},
                                                scene);
    REQUIRE(linked_plugin_info().name == std::string("surface.flat"));
    REQUIRE(node->phase() == Phase::setup);
    REQUIRE(node->io().adds == std::vector<std::string>{"height.lower"});
    REQUIRE(node->io().writes.empty());
    TestContext context(scene);
    context.output("height.lower").setConstant(5e-7);  // another node's contribution
    node->run(context);
    const Field& h = context.field("height.lower");
    for (int i = 0; i < 16; ++i)
        for (int j = 0; j < 12; ++j) {
            const double expected = 5e-7 + 2e-6 + 1e-3 * (scene.grid.x(i) - 1e-6) - 2e-3 * (scene.grid.y(j) + 3e-6);
            REQUIRE(h(i, j) == Approx(expected).epsilon(0).margin(1e-20));
        }
}

TEST_CASE("surface.flat: unknown body is a parameter error naming the body") {
    const Scene scene = make_scene(4, 4, 1e-6, Boundary::non_periodic, steel(), steel());
    try {
        configured_plugin<SurfaceModel>({{"body", std::string("disk")}}, scene);
        FAIL("no error");
    } catch (const ParameterError& error) {
        REQUIRE(error.where() == "body");
        REQUIRE(std::string(error.what()).find("disk") != std::string::npos);
    }
}
