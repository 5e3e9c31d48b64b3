// Requirement (README: criterion.friction_above): the overall friction is load weighted,
// sum(mu p)/sum(p), on a constructed field; failed and the sign of the margin follow the limit.
#include <catch2/catch.hpp>

#include "tribosim/testing.hpp"

using namespace tribosim;
using namespace tribosim::testing;

namespace {

std::unique_ptr<Criterion> configured(const Scene& scene, std::map<std::string, ParamValue> values) {
    auto criterion = testing::linked_plugin<Criterion>();
    criterion->configure(make_params(testing::linked_schema(), values), scene);
    return criterion;
}

// 2 x 2 cells: mu 0.4 on the cell carrying half of the load, 0.1 elsewhere (one unloaded cell):
// sum(mu p)/sum(p) = (0.4 x 2 + 0.1 x 1 + 0.1 x 1) / 4 = 0.25; the plain area mean is 0.175.
void fill(TestContext& context) {
    Field friction(2, 2), pressure(2, 2);
    friction << 0.4, 0.1, 0.1, 0.1;
    pressure << 2e9, 1e9, 1e9, 0.0;
    context.fields["friction_coefficient"] = friction;
    context.fields["pressure"] = pressure;
}

}  // namespace

TEST_CASE("friction criterion uses the load-weighted friction", "[criterion.friction_above]") {
    Scene scene = make_scene(2, 2, 2e-6, Boundary::line_contact, steel(), steel());
    auto criterion = configured(scene, {});
    CHECK(criterion->io().reads == std::vector<std::string>{"friction_coefficient", "pressure"});
    TestContext context(scene);
    fill(context);
    criterion->run(context);
    CHECK(context.scalar("overall_friction") == Approx(0.25).epsilon(1e-14));
    CHECK(context.scalar("failed") == 1.0);
    CHECK(context.scalar("margin") == Approx(-0.1).epsilon(1e-12));

    auto lenient = configured(scene, {{"friction", 0.275}});
    TestContext second(scene);
    fill(second);
    lenient->run(second);
    CHECK(second.scalar("failed") == 0.0);
    CHECK(second.scalar("margin") == Approx(0.025).epsilon(1e-12));
}

TEST_CASE("friction criterion without load warns and uses the field mean", "[criterion.friction_above]") {
    Scene scene = make_scene(2, 2, 2e-6, Boundary::line_contact, steel(), steel());
    auto criterion = configured(scene, {{"friction", 0.2}});
    TestContext context(scene);
    fill(context);
    context.fields["pressure"].setZero();
    criterion->run(context);
    CHECK(context.scalar("overall_friction") == Approx(0.175).epsilon(1e-14));
    CHECK(context.scalar("failed") == 0.0);
    CHECK(context.warnings.size() == 1);
}
