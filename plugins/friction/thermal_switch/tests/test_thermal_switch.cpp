// Requirements (README: friction.thermal_switch): mu_low where the contact temperature is at or
// below T_crit or not yet known, mu_high above; load-weighted mean friction and switched
// fraction over contact cells, counted exactly on constructed fields.
#include <catch2/catch.hpp>

#include "tribosim/testing.hpp"

using namespace tribosim;
using namespace tribosim::testing;

namespace {

constexpr double kCritical = 403.15;  // K, Paper D oil A (130 degC)

Scene pin_disk_scene(int nx, int ny) {
    Scene scene = make_scene(nx, ny, 2e-6, Boundary::line_contact, steel(), steel());
    scene.bodies[0].name = "pin";
    scene.bodies[1].name = "disk";
    return scene;
}

std::unique_ptr<FrictionLaw> configured(const Scene& scene, std::map<std::string, ParamValue> values) {
    values.emplace("critical_temperature", kCritical);
    auto law = testing::linked_plugin<FrictionLaw>();
    law->configure(make_params(testing::linked_schema(), values), scene);
    return law;
}

}  // namespace

TEST_CASE("thermal switch gives mu_low before any temperature exists", "[friction.thermal_switch]") {
    Scene scene = pin_disk_scene(4, 3);
    auto law = configured(scene, {});
    NodeIo io = law->io();
    CHECK(io.reads.empty());  // optional: the first pass of a coupled group has no temperature
    CHECK(std::count(io.optional_reads.begin(), io.optional_reads.end(), "temperature.pin") == 1);
    CHECK(std::count(io.optional_reads.begin(), io.optional_reads.end(), "temperature.disk") == 1);
    CHECK(io.writes == std::vector<std::string>{"friction_coefficient"});
    TestContext context(scene);
    law->run(context);
    CHECK(context.field("friction_coefficient").minCoeff() == 0.1);
    CHECK(context.field("friction_coefficient").maxCoeff() == 0.1);
    CHECK(context.scalar("switched_fraction") == 0.0);
    CHECK(context.scalar("mean_friction") == Approx(0.1).epsilon(1e-15));
}

TEST_CASE("thermal switch thresholds: below and at T_crit low, above high", "[friction.thermal_switch]") {
    Scene scene = pin_disk_scene(3, 1);
    auto law = configured(scene, {{"body", std::string("disk")}});
    TestContext context(scene);
    Field temperature(3, 1);
    temperature << kCritical - 1e-9, kCritical, kCritical + 1e-9;
    context.fields["temperature.disk"] = temperature;
    context.fields["temperature.pin"] = Field::Constant(3, 1, 1000.0);  // ignored: body = disk
    law->run(context);
    const Field& mu = context.field("friction_coefficient");
    CHECK(mu(0, 0) == 0.1);
    CHECK(mu(1, 0) == 0.1);
    CHECK(mu(2, 0) == 0.4);
    CHECK(context.scalar("switched_fraction") == Approx(1.0 / 3.0).epsilon(1e-15));
}

TEST_CASE("thermal switch with both bodies takes the hotter surface", "[friction.thermal_switch]") {
    Scene scene = pin_disk_scene(2, 1);
    auto law = configured(scene, {{"mu_low", 0.12}, {"mu_high", 0.35}});
    TestContext context(scene);
    Field pin(2, 1), disk(2, 1);
    pin << 450.0, 300.0;
    disk << 300.0, 450.0;
    context.fields["temperature.pin"] = pin;
    context.fields["temperature.disk"] = disk;
    law->run(context);
    CHECK(context.field("friction_coefficient")(0, 0) == 0.35);
    CHECK(context.field("friction_coefficient")(1, 0) == 0.35);

    // Only one of the two fields present: that one decides.
    TestContext partial(scene);
    partial.fields["temperature.pin"] = pin;
    law->run(partial);
    CHECK(partial.field("friction_coefficient")(0, 0) == 0.35);
    CHECK(partial.field("friction_coefficient")(1, 0) == 0.12);
}

TEST_CASE("thermal switch mean friction is load weighted, fractions count contact cells only",
          "[friction.thermal_switch]") {
    // 4 x 5 grid; contact on the 10 cells of rows 1-2; 3 of those hot; one hot cell outside contact.
    Scene scene = pin_disk_scene(4, 5);
    auto law = configured(scene, {});
    TestContext context(scene);
    Field temperature = Field::Constant(4, 5, 350.0);
    Field mask = Field::Zero(4, 5);
    Field pressure = Field::Zero(4, 5);
    mask.row(1).setOnes();
    mask.row(2).setOnes();
    pressure.row(1).setConstant(1e9);
    pressure.row(2).setConstant(2e9);
    temperature(1, 0) = 500.0;  // p = 1 GPa
    temperature(2, 0) = 500.0;  // p = 2 GPa
    temperature(2, 4) = 500.0;  // p = 2 GPa
    temperature(3, 3) = 500.0;  // outside contact: switched, but not counted
    context.fields["temperature.pin"] = temperature;
    context.fields["temperature.disk"] = temperature;
    context.fields["contact_mask"] = mask;
    context.fields["pressure"] = pressure;
    law->run(context);
    CHECK(context.field("friction_coefficient")(3, 3) == 0.4);
    CHECK(context.scalar("switched_fraction") == Approx(3.0 / 10.0).epsilon(1e-15));
    // sum(p) = 5 x 1 + 5 x 2 = 15 GPa, of which 1 + 2 + 2 = 5 GPa hot:
    // sum(mu p) / sum(p) = (0.4 x 5 + 0.1 x 10) / 15 = 0.2 (the area mean would be 0.19)
    CHECK(context.scalar("mean_friction") == Approx(0.2).epsilon(1e-14));
}

TEST_CASE("thermal switch rejects inconsistent parameters", "[friction.thermal_switch]") {
    Scene scene = pin_disk_scene(2, 2);
    auto law = testing::linked_plugin<FrictionLaw>();
    CHECK_THROWS_AS(
        law->configure(make_params(testing::linked_schema(), {{"critical_temperature", kCritical}, {"mu_high", 0.05}}),
                       scene),
        ParameterError);
    CHECK_THROWS_AS(law->configure(make_params(testing::linked_schema(),
                                               {{"critical_temperature", kCritical}, {"body", std::string("ball")}}),
                                   scene),
                    ParameterError);
}
