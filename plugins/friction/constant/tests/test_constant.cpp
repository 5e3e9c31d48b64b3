// Requirement: friction.constant writes mu on every cell and reports it as mean_friction
// (README: friction.constant).
#include <catch2/catch.hpp>

#include "tribosim/testing.hpp"

using namespace tribosim;
using namespace tribosim::testing;

TEST_CASE("friction.constant fills the field with mu", "[friction.constant]") {
    Scene scene = make_scene(6, 4, 1e-6, Boundary::non_periodic, steel(), steel());
    auto law = testing::linked_plugin<FrictionLaw>();
    law->configure(make_params(testing::linked_schema(), {{"mu", 0.123}}), scene);
    REQUIRE(law->io().writes == std::vector<std::string>{"friction_coefficient"});
    TestContext context(scene);
    context.fields["friction_coefficient"] = Field::Constant(6, 4, 7.0);  // stale value is replaced
    law->run(context);
    const Field& mu = context.field("friction_coefficient");
    REQUIRE(mu.rows() == 6);
    REQUIRE(mu.cols() == 4);
    CHECK(mu.minCoeff() == 0.123);
    CHECK(mu.maxCoeff() == 0.123);
    CHECK(context.scalar("mean_friction") == 0.123);
}

TEST_CASE("friction.constant default is the Paper C value 0.1", "[friction.constant]") {
    Scene scene = make_scene(2, 2, 1e-6, Boundary::non_periodic, steel(), steel());
    auto law = testing::linked_plugin<FrictionLaw>();
    law->configure(make_params(testing::linked_schema(), {}), scene);
    TestContext context(scene);
    law->run(context);
    CHECK(context.field("friction_coefficient").maxCoeff() == 0.1);
}
