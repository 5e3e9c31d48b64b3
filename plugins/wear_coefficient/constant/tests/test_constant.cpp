// Requirement (README: wear_coefficient.constant): the coefficient is the given k in every cell,
// and a negative k is refused by the schema.
#include <catch2/catch.hpp>

#include "tribosim/testing.hpp"

using namespace tribosim;
using namespace tribosim::testing;

TEST_CASE("constant wear coefficient fills the grid with k", "[wear_coefficient.constant]") {
    const Scene scene = make_scene(5, 3, 1e-6, Boundary::non_periodic, steel(), steel());
    const PluginInfo& info = linked_plugin_info();
    auto plugin = info.create();
    auto* coefficient = dynamic_cast<WearCoefficient*>(plugin.get());
    REQUIRE(coefficient != nullptr);
    coefficient->configure(make_params(info.schema(), {{"coefficient", 1.2e-15}}), scene);
    CHECK(coefficient->reads().empty());
    TestContext context(scene);
    Field k;
    coefficient->evaluate(context, k);
    REQUIRE(k.rows() == 5);
    REQUIRE(k.cols() == 3);
    CHECK(k.minCoeff() == 1.2e-15);
    CHECK(k.maxCoeff() == 1.2e-15);
    const ParamSpec* spec = info.schema().find("coefficient");
    REQUIRE(spec != nullptr);
    CHECK(spec->minimum == 0.0);
}
