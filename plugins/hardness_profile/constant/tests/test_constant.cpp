#include <catch2/catch.hpp>

#include "tribosim/sdk.hpp"
#include "tribosim/testing.hpp"

using namespace tribosim;

TEST_CASE("constant hardness from hardness or yield stress") {
    const Scene scene = testing::make_scene(4, 4, 1e-6, Boundary::non_periodic, testing::steel(), testing::steel());
    auto from_hardness = testing::linked_plugin<HardnessProfile>();
    from_hardness->configure(testing::make_params(testing::linked_schema(), {{"hardness", 6.6e9}}), scene);
    CHECK(from_hardness->hardness(0.0) == Approx(6.6e9));
    CHECK(from_hardness->yield_stress(1e-3) == Approx(2.2e9));

    auto from_yield = testing::linked_plugin<HardnessProfile>();
    from_yield->configure(
        testing::make_params(testing::linked_schema(), {{"yield_stress", 1.0e9}, {"tabor_factor", 2.8}}), scene);
    CHECK(from_yield->yield_stress(5e-6) == Approx(1.0e9));
    CHECK(from_yield->hardness(5e-6) == Approx(2.8e9));
    CHECK_THROWS_AS(from_yield->hardness(-1e-9), std::invalid_argument);
}

TEST_CASE("constant hardness needs exactly one of its two values") {
    const Scene scene = testing::make_scene(4, 4, 1e-6, Boundary::non_periodic, testing::steel(), testing::steel());
    auto profile = testing::linked_plugin<HardnessProfile>();
    CHECK_THROWS_AS(profile->configure(testing::make_params(testing::linked_schema(), {}), scene), ParameterError);
    CHECK_THROWS_AS(
        profile->configure(testing::make_params(testing::linked_schema(), {{"hardness", 6e9}, {"yield_stress", 2e9}}),
                           scene),
        ParameterError);
}
