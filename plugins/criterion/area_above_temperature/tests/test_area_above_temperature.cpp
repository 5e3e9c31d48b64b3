// Requirements (README: criterion.area_above_temperature): the fraction of contact cells above
// T_crit is counted exactly on a constructed field; failed and the sign of the margin follow
// `fraction`; the latch keeps a failure for the rest of the run; temperature_at_fraction is the
// k-th highest contact temperature, k = floor(f n) + 1, on a constructed field, it agrees with the
// failure rule for every T_crit, and its maximum holds over increments and coupled-group passes.
#include <catch2/catch.hpp>

#include <random>

#include "tribosim/testing.hpp"

using namespace tribosim;
using namespace tribosim::testing;

namespace {

constexpr double kCritical = 418.15;  // K, Paper C white oil (145 degC)

Scene pin_on_disk() {
    Scene scene = make_scene(6, 5, 2e-6, Boundary::line_contact, steel(), steel());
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

// 20 contact cells (rows 1-4), 3 of them above T_crit in the pin or the disk, one exactly at
// T_crit, one hot cell outside the contact.
void fill(TestContext& context) {
    Field mask = Field::Zero(6, 5);
    mask.block(1, 0, 4, 5).setOnes();
    Field pin = Field::Constant(6, 5, 350.0);
    Field disk = Field::Constant(6, 5, 340.0);
    pin(1, 1) = 430.0;
    disk(2, 3) = 440.0;
    pin(4, 4) = 425.0;
    disk(4, 4) = 419.0;
    pin(3, 0) = kCritical;  // at, not above
    pin(0, 2) = 600.0;      // outside the contact
    context.fields["contact_mask"] = mask;
    context.fields["temperature.pin"] = pin;
    context.fields["temperature.disk"] = disk;
}

}  // namespace

TEST_CASE("area criterion counts contact cells above T_crit exactly", "[criterion.area_above_temperature]") {
    Scene scene = pin_on_disk();
    auto criterion = configured(scene, {});
    NodeIo io = criterion->io();
    CHECK(io.reads == std::vector<std::string>{"temperature.pin", "temperature.disk", "contact_mask"});
    CHECK(io.writes.empty());
    TestContext context(scene);
    fill(context);
    criterion->run(context);
    CHECK(context.scalar("area_fraction_above") == Approx(3.0 / 20.0).epsilon(1e-15));
    CHECK(context.scalar("failed") == 1.0);
    CHECK(context.scalar("margin") == Approx(0.1 - 0.15).epsilon(1e-14));
    CHECK(context.scalar("margin") < 0.0);
    CHECK(context.scalar("max_temperature") == 440.0);
    CHECK(context.scalar("contact_area_above") == Approx(3.0 * scene.grid.cell_area()).epsilon(1e-15));
    CHECK(context.scalar("first_failed_increment") == 0.0);

    auto lenient = configured(scene, {{"fraction", 0.2}});
    TestContext second(scene);
    fill(second);
    lenient->run(second);
    CHECK(second.scalar("failed") == 0.0);
    CHECK(second.scalar("margin") == Approx(0.05).epsilon(1e-14));
    CHECK(second.scalar("margin") > 0.0);
    CHECK(second.scalar("first_failed_increment") == -1.0);

    auto exact = configured(scene, {{"fraction", 0.15}});  // "more than": equal does not fail
    TestContext third(scene);
    fill(third);
    exact->run(third);
    CHECK(third.scalar("failed") == 0.0);
}

TEST_CASE("area criterion on one body only", "[criterion.area_above_temperature]") {
    Scene scene = pin_on_disk();
    auto criterion = configured(scene, {{"body", std::string("pin")}});
    CHECK(criterion->io().reads == std::vector<std::string>{"temperature.pin", "contact_mask"});
    TestContext context(scene);
    fill(context);
    criterion->run(context);
    CHECK(context.scalar("area_fraction_above") == Approx(2.0 / 20.0).epsilon(1e-15));  // pin: 430, 425
    CHECK(context.scalar("max_temperature") == 430.0);
}

TEST_CASE("area criterion latch holds a failure until a new run", "[criterion.area_above_temperature]") {
    Scene scene = pin_on_disk();
    auto criterion = configured(scene, {});
    TestContext context(scene);
    fill(context);
    context.increment_value = 3;
    criterion->run(context);
    CHECK(context.scalar("failed") == 1.0);
    context.fields["temperature.pin"].setConstant(300.0);
    context.fields["temperature.disk"].setConstant(300.0);
    context.increment_value = 4;
    criterion->run(context);
    CHECK(context.scalar("failed") == 1.0);
    CHECK(context.scalar("margin") == Approx(0.1));
    CHECK(context.scalar("first_failed_increment") == 3.0);
    context.increment_value = 0;  // a new run
    criterion->run(context);
    CHECK(context.scalar("failed") == 0.0);

    auto unlatched = configured(scene, {{"latch", false}});
    TestContext other(scene);
    fill(other);
    other.increment_value = 1;
    unlatched->run(other);
    CHECK(other.scalar("failed") == 1.0);
    other.fields["temperature.pin"].setConstant(300.0);
    other.fields["temperature.disk"].setConstant(300.0);
    other.increment_value = 2;
    unlatched->run(other);
    CHECK(other.scalar("failed") == 0.0);
}

TEST_CASE("area criterion without contact reports zero and warns", "[criterion.area_above_temperature]") {
    Scene scene = pin_on_disk();
    auto criterion = configured(scene, {});
    TestContext context(scene);
    fill(context);
    context.fields["contact_mask"].setZero();
    criterion->run(context);
    CHECK(context.scalar("area_fraction_above") == 0.0);
    CHECK(context.scalar("failed") == 0.0);
    CHECK(context.scalar("max_temperature") == 600.0);
    CHECK(context.warnings.size() == 1);
}

TEST_CASE("temperature at a contact fraction: the (1 - f) quantile of the contact temperatures",
          "[criterion.area_above_temperature]") {
    Scene scene = pin_on_disk();
    // fill(): 20 contact cells; contact temperatures (the maximum of both bodies) in descending
    // order 440, 430, 425, 418.15, then 16 x 350; the 600 K cell is outside the contact.
    const std::vector<std::pair<double, double>> expected = {{0.1, 425.0},  // k = floor(2) + 1 = 3: Theta_10%
                                                             {0.05, 430.0}, {0.15, kCritical}, {0.19, kCritical},
                                                             {0.2, 350.0},  {1.0, 350.0}};
    for (const auto& [f, theta] : expected) {
        auto criterion = configured(scene, {{"temperature_fraction", f}});
        TestContext context(scene);
        fill(context);
        criterion->run(context);
        INFO("f = " << f);
        CHECK(context.scalar("temperature_at_fraction") == theta);
        CHECK(context.scalar("max_temperature_at_fraction") == theta);
    }
    // default: the criterion's own fraction
    auto by_fraction = configured(scene, {{"fraction", 0.05}});
    TestContext context(scene);
    fill(context);
    by_fraction->run(context);
    CHECK(context.scalar("temperature_at_fraction") == 430.0);
    // no contact: the maximum temperature, as max_temperature
    context.fields["contact_mask"].setZero();
    by_fraction->run(context);
    CHECK(context.scalar("temperature_at_fraction") == 600.0);
}

TEST_CASE("temperature at the criterion's fraction decides the failure: failed exactly when T_crit < Theta_f",
          "[criterion.area_above_temperature]") {
    Scene scene = make_scene(17, 13, 1e-6, Boundary::non_periodic, steel(), steel());
    std::mt19937 random(11);
    std::uniform_real_distribution<double> uniform(300.0, 500.0);
    for (double f : {0.02, 0.1, 0.3, 0.37, 0.5}) {
        Field temperature(17, 13), mask(17, 13);
        for (Eigen::Index c = 0; c < temperature.size(); ++c) {
            temperature(c) = std::round(uniform(random));  // ties on purpose
            mask(c) = uniform(random) < 420.0 ? 1.0 : 0.0;
        }
        for (double critical = 300.5; critical < 500.0; critical += 7.0) {
            std::map<std::string, ParamValue> values = {
                {"critical_temperature", critical}, {"fraction", f}, {"latch", false}, {"body", std::string("upper")}};
            auto criterion = testing::linked_plugin<Criterion>();
            criterion->configure(make_params(testing::linked_schema(), values), scene);
            TestContext context(scene);
            context.fields["temperature.upper"] = temperature;
            context.fields["contact_mask"] = mask;
            criterion->run(context);
            INFO("f = " << f << ", T_crit = " << critical);
            const double theta = context.scalar("temperature_at_fraction");
            CHECK((context.scalar("failed") == 1.0) == (critical < theta));
        }
    }
}

TEST_CASE("the maximum of temperature_at_fraction holds over increments and coupled passes",
          "[criterion.area_above_temperature]") {
    Scene scene = pin_on_disk();
    auto criterion = configured(scene, {});
    TestContext context(scene);
    fill(context);
    context.begin_increment(0);
    criterion->run(context);
    CHECK(context.scalar("max_temperature_at_fraction") == 425.0);
    context.begin_increment(1);
    context.fields["temperature.pin"].setConstant(360.0);  // cooler: Theta_10% = 360
    criterion->run(context);
    CHECK(context.scalar("temperature_at_fraction") == 360.0);
    CHECK(context.scalar("max_temperature_at_fraction") == 425.0);
    // a coupled group runs it again in the same increment: a hot intermediate pass ...
    context.begin_coupling_iteration(1, criterion->io());
    context.fields["temperature.pin"].setConstant(500.0);
    criterion->run(context);
    CHECK(context.scalar("max_temperature_at_fraction") == 500.0);
    // ... does not count once the group's final pass is cool again
    context.begin_coupling_iteration(2, criterion->io());
    context.fields["temperature.pin"].setConstant(360.0);
    criterion->run(context);
    CHECK(context.scalar("max_temperature_at_fraction") == 425.0);
    context.begin_increment(2);
    context.fields["temperature.pin"].setConstant(450.0);
    criterion->run(context);
    CHECK(context.scalar("max_temperature_at_fraction") == 450.0);
    context.begin_increment(0);  // a new run starts from its own first increment
    context.fields["temperature.pin"].setConstant(360.0);
    criterion->run(context);
    CHECK(context.scalar("max_temperature_at_fraction") == 360.0);
}
