// Requirement (README: criterion.max_temperature): failed exactly when the hottest contact cell
// is above T_crit; the margin T_crit - T_max has the matching sign; cells outside contact and
// the cold body (with `body` set) do not count.
#include <catch2/catch.hpp>

#include "tribosim/testing.hpp"

using namespace tribosim;
using namespace tribosim::testing;

namespace {

constexpr double kCritical = 418.15;  // K

Scene pin_on_disk() {
    Scene scene = make_scene(4, 4, 2e-6, Boundary::line_contact, steel(), steel());
    scene.bodies[0].name = "pin";
    scene.bodies[1].name = "disk";
    return scene;
}

std::unique_ptr<Criterion> configured(const Scene& scene, std::map<std::string, ParamValue> values) {
    values.emplace("critical_temperature", kCritical);
    auto criterion = testing::linked_plugin<Criterion>();
    criterion->configure(make_params(testing::linked_schema(), values), scene);
    return criterion;
}

void fill(TestContext& context, double hottest_contact) {
    Field mask = Field::Zero(4, 4);
    mask.block(1, 1, 2, 2).setOnes();
    Field pin = Field::Constant(4, 4, 380.0);
    Field disk = Field::Constant(4, 4, 370.0);
    disk(2, 2) = hottest_contact;
    pin(0, 0) = 700.0;  // outside the contact
    context.fields["contact_mask"] = mask;
    context.fields["temperature.pin"] = pin;
    context.fields["temperature.disk"] = disk;
}

}  // namespace

TEST_CASE("Blok criterion fails above, not at, the critical temperature", "[criterion.max_temperature]") {
    Scene scene = pin_on_disk();
    auto criterion = configured(scene, {{"latch", false}});
    CHECK(criterion->io().reads == std::vector<std::string>{"temperature.pin", "temperature.disk", "contact_mask"});
    TestContext context(scene);
    fill(context, kCritical + 1.0);
    criterion->run(context);
    CHECK(context.scalar("failed") == 1.0);
    CHECK(context.scalar("max_temperature") == kCritical + 1.0);
    CHECK(context.scalar("margin") == Approx(-1.0).epsilon(1e-12));

    fill(context, kCritical);
    context.increment_value = 1;
    criterion->run(context);
    CHECK(context.scalar("failed") == 0.0);
    CHECK(context.scalar("margin") == 0.0);
}

TEST_CASE("Blok criterion on one body ignores the other", "[criterion.max_temperature]") {
    Scene scene = pin_on_disk();
    auto criterion = configured(scene, {{"body", std::string("pin")}});
    TestContext context(scene);
    fill(context, 500.0);  // the hot cell is on the disk
    criterion->run(context);
    CHECK(context.scalar("failed") == 0.0);
    CHECK(context.scalar("max_temperature") == 380.0);
    CHECK(context.scalar("margin") == Approx(kCritical - 380.0).epsilon(1e-14));
}
