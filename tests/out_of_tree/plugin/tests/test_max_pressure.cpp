// Requirement: criterion.max_pressure fails exactly when the maximum pressure exceeds the limit,
// with margin (limit - max p) / limit; unit-tested with <tribosim/testing.hpp> and the test main
// shipped with tribosim, without the command line.
#include <catch2/catch.hpp>

#include "tribosim/testing.hpp"

using namespace tribosim;
using namespace tribosim::testing;

TEST_CASE("criterion.max_pressure: failed and margin against the limit") {
    const Scene scene = make_scene(4, 3, 1e-6, Boundary::non_periodic, steel(), steel());
    auto node = configured_plugin<Criterion>({{"limit", 2e9}}, scene);
    REQUIRE(linked_plugin_info().name == std::string("criterion.max_pressure"));
    REQUIRE(node->io().reads == std::vector<std::string>{"pressure"});
    TestContext context(scene);
    context.fields["pressure"] = Field::Constant(4, 3, 1e9);
    context.fields["pressure"](2, 1) = 1.5e9;
    node->run(context);
    CHECK(context.scalar("failed") == 0.0);
    CHECK(context.scalar("margin") == Approx(0.25).epsilon(1e-15));
    context.fields["pressure"](0, 0) = 2.5e9;
    node->run(context);
    CHECK(context.scalar("failed") == 1.0);
    CHECK(context.scalar("max_pressure") == 2.5e9);
    CHECK(context.scalar("margin") == Approx(-0.25).epsilon(1e-15));
}

TEST_CASE("criterion.max_pressure: the limit has no default") {
    const ParamSpec* limit = linked_schema().find("limit");
    REQUIRE(limit != nullptr);
    CHECK(limit->required());
    CHECK(limit->unit == "Pa");
}
