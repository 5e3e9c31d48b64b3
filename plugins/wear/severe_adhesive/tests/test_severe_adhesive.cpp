// Requirements (README: wear.severe_adhesive): where the boundary layer failed, the volume above
// yield that reaches the surface is removed down to the bottom of its last layer; a subsurface
// zone is not removed; intact spots are not worn; the removed volume is counted exactly.
#include <catch2/catch.hpp>

#include "tribosim/testing.hpp"

using namespace tribosim;
using namespace tribosim::testing;

namespace {

constexpr double kYield = 2.0e9;      // Pa
constexpr double kCritical = 403.15;  // K
constexpr double kLayer = 1e-6;       // m, layer thickness

Scene pin_on_disk() {
    Scene scene = make_scene(5, 5, 2e-6, Boundary::line_contact, steel(), steel());
    scene.bodies[0].name = "pin";
    scene.bodies[1].name = "disk";
    scene.bodies[0].material.yield_stress = kYield;
    return scene;
}

// Five layers centred at 0.5, 1.5, ... 4.5 um; elastic (1 GPa) except the constructed zones.
VolumeField constructed_von_mises() {
    VolumeField volume;
    for (int k = 0; k < 5; ++k) {
        volume.depths.push_back((k + 0.5) * kLayer);
        volume.layers.push_back(Field::Constant(5, 5, 1.0e9));
    }
    // Connected zone: cells (1,1), (1,2), (2,1) above yield in layers 0-2 (reaches the surface).
    for (int k = 0; k < 3; ++k)
        for (auto [i, j] : {std::pair{1, 1}, {1, 2}, {2, 1}}) volume.layers[k](i, j) = 2.5e9;
    // (1,1) goes one layer deeper.
    volume.layers[3](1, 1) = 2.1e9;
    // Disconnected zone: a subsurface maximum in layers 1-3 under elastic top layers.
    for (int k = 1; k < 4; ++k)
        for (auto [i, j] : {std::pair{3, 3}, {3, 4}, {4, 3}}) volume.layers[k](i, j) = 3.0e9;
    // Interrupted column: above yield in layer 0 and 2, elastic in layer 1.
    volume.layers[0](0, 4) = 2.2e9;
    volume.layers[2](0, 4) = 2.2e9;
    // Exactly at yield is inside the yield surface.
    volume.layers[0](4, 0) = kYield;
    return volume;
}

std::unique_ptr<WearLaw> configured(const Scene& scene, std::map<std::string, ParamValue> values) {
    values.emplace("body", std::string("pin"));
    return configured_plugin<WearLaw>(values, scene);
}

}  // namespace

TEST_CASE("layer bottoms are the midpoints between layer centres", "[wear.severe_adhesive]") {
    // layers centred at 0.5, 1.5, 3.0 um: bottoms 1.0, 2.25 and 3.75 um (the last one half a
    // spacing below its centre); a column above yield down to layer k is removed to its bottom
    Scene scene = pin_on_disk();
    auto law = configured(scene, {{"failure", std::string("friction")}});
    TestContext context(scene);
    VolumeField volume;
    volume.depths = {0.5e-6, 1.5e-6, 3.0e-6};
    for (int k = 0; k < 3; ++k) volume.layers.push_back(Field::Constant(5, 5, 1.0e9));
    for (int k = 0; k < 1; ++k) volume.layers[k](0, 0) = 2.5e9;
    for (int k = 0; k < 2; ++k) volume.layers[k](1, 0) = 2.5e9;
    for (int k = 0; k < 3; ++k) volume.layers[k](2, 0) = 2.5e9;
    context.volumes["von_mises"] = volume;
    context.fields["friction_coefficient"] = Field::Constant(5, 5, 0.4);
    law->run(context);
    const Field& depth = context.field("adhesive_wear_depth.pin");
    CHECK(depth(0, 0) == Approx(1.0e-6));
    CHECK(depth(1, 0) == Approx(2.25e-6));
    CHECK(depth(2, 0) == Approx(3.75e-6));
    context.volumes["von_mises"].depths = {1e-6, 1e-6, 2e-6};  // not increasing
    CHECK_THROWS(law->run(context));
}

TEST_CASE("severe removal takes the surface-connected zone above yield only", "[wear.severe_adhesive]") {
    Scene scene = pin_on_disk();
    auto law = configured(scene, {{"critical_temperature", kCritical}});
    NodeIo io = law->io();
    CHECK(io.reads == std::vector<std::string>{"von_mises", "temperature.pin", "temperature.disk"});
    CHECK(io.accumulates == std::vector<std::string>{"adhesive_wear_depth.pin"});
    CHECK(io.writes.empty());

    TestContext context(scene);
    context.volumes["von_mises"] = constructed_von_mises();
    context.fields["temperature.pin"] = Field::Constant(5, 5, 500.0);  // failed everywhere ...
    context.fields["temperature.disk"] = Field::Constant(5, 5, 300.0);
    context.fields["temperature.pin"](2, 1) = 400.0;  // ... except here
    law->run(context);

    const Field& depth = context.field("adhesive_wear_depth.pin");
    CHECK(depth(1, 1) == Approx(4.0 * kLayer));  // layers 0-3
    CHECK(depth(1, 2) == Approx(3.0 * kLayer));  // layers 0-2
    CHECK(depth(2, 1) == 0.0);                   // above yield, but the layer is intact
    CHECK(depth(0, 4) == Approx(1.0 * kLayer));  // stops at the elastic layer 1
    CHECK(depth(3, 3) == 0.0);                   // subsurface zone: not connected
    CHECK(depth(3, 4) == 0.0);
    CHECK(depth(4, 3) == 0.0);
    CHECK(depth(4, 0) == 0.0);  // at yield, not beyond
    CHECK(depth.sum() == Approx(8.0 * kLayer).epsilon(1e-14));
    CHECK(context.scalar("removed_volume") == Approx(8.0 * kLayer * scene.grid.cell_area()).epsilon(1e-14));
    CHECK(context.scalar("max_removed_depth") == Approx(4.0 * kLayer));
    CHECK(context.scalar("removed_area_fraction") == Approx(3.0 / 25.0));
}

TEST_CASE("severe removal by the friction signal, accumulated per increment", "[wear.severe_adhesive]") {
    Scene scene = pin_on_disk();
    auto law = configured(scene, {{"failure", std::string("friction")}, {"yield_stress", 2.4e9}});
    CHECK(law->io().reads == std::vector<std::string>{"von_mises", "friction_coefficient"});
    TestContext context(scene);
    context.volumes["von_mises"] = constructed_von_mises();
    Field friction = Field::Constant(5, 5, 0.1);
    friction(1, 1) = 0.4;
    friction(1, 2) = 0.4;
    friction(0, 4) = 0.4;  // 2.2 GPa: below the 2.4 GPa yield given here
    context.fields["friction_coefficient"] = friction;
    CHECK(law->io().accumulates == std::vector<std::string>{"adhesive_wear_depth.pin"});
    context.begin_increment(0);
    law->run(context);
    // yield 2.4 GPa: (1,1) layers 0-2 at 2.5 GPa (layer 3 at 2.1 GPa is elastic), (1,2) layers 0-2.
    CHECK(context.field("adhesive_wear_depth.pin")(1, 1) == Approx(3.0 * kLayer));
    CHECK(context.field("adhesive_wear_depth.pin")(0, 4) == 0.0);
    context.begin_coupling_iteration(1, law->io());  // a coupled group runs it again: counted once
    law->run(context);
    CHECK(context.field("adhesive_wear_depth.pin").sum() == Approx(6.0 * kLayer));
    context.begin_increment(1);
    law->run(context);  // next increment: a further removal on top
    CHECK(context.field("adhesive_wear_depth.pin")(1, 1) == Approx(6.0 * kLayer));
    CHECK(context.scalar("removed_volume") == Approx(12.0 * kLayer * scene.grid.cell_area()).epsilon(1e-14));
}

TEST_CASE("severe removal needs a yield stress and a critical temperature", "[wear.severe_adhesive]") {
    Scene scene = pin_on_disk();
    scene.bodies[0].material.yield_stress = 0.0;
    CHECK_THROWS_AS(configured(scene, {{"critical_temperature", kCritical}}), ParameterError);
    CHECK_THROWS_AS(configured(scene, {{"yield_stress", kYield}}), ParameterError);
}
