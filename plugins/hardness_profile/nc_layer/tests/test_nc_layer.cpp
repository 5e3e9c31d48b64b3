#include <catch2/catch.hpp>

#include "tribosim/testing.hpp"

using namespace tribosim;

namespace {
std::unique_ptr<HardnessProfile> make(const std::map<std::string, ParamValue>& values) {
    const Scene scene = testing::make_scene(4, 4, 1e-6, Boundary::non_periodic, testing::steel(), testing::steel());
    auto profile = testing::linked_plugin<HardnessProfile>();
    profile->configure(testing::make_params(testing::linked_schema(), values), scene);
    return profile;
}
}  // namespace

TEST_CASE("NC curves reproduce the printed fits (GPa, nm)") {
    struct Row {
        const char* curve;
        double z_nm, h_gpa;
    };
    // Values of the formulas as printed (thesis Fig. 4-4), evaluated independently.
    const Row rows[] = {{"monotone", 1, 6.989}, {"monotone", 100, 6.274}, {"monotone", 400, 6.001}, {"B", 1, 2.210},
                        {"B", 100, 6.567},      {"B", 400, 7.204},        {"B", 1000, 6.620},       {"C", 1, 1.200},
                        {"C", 100, 5.605},      {"C", 500, 6.415},        {"A", 100, 20.121},       {"A", 400, 11.782},
                        {"A", 500, 9.055}};
    for (const auto& row : rows) {
        const double layer = std::string(row.curve) == "A" ? 0.592e-6 : 1.5e-6;
        const auto profile = make({{"curve", std::string(row.curve)}, {"layer_thickness", layer}});
        INFO(row.curve << " at " << row.z_nm << " nm");
        CHECK(profile->hardness(row.z_nm * 1e-9) == Approx(row.h_gpa * 1e9).margin(0.002e9));
        CHECK(profile->yield_stress(row.z_nm * 1e-9) == Approx(row.h_gpa * 1e9 / 3.0).margin(0.001e9));
    }
}

TEST_CASE("NC layer: clamp near the surface, bulk below the layer") {
    const auto b = make({{"curve", std::string("B")}});
    // ln z diverges: held at its 1 nm value above 1 nm depth
    CHECK(b->hardness(0.0) == Approx(b->hardness(1e-9)));
    CHECK(b->hardness(1e-12) == Approx(2.20982e9).epsilon(1e-5));
    // continuous with the 6.6 GPa bulk within 0.03 GPa at the 1 um layer boundary
    CHECK(b->hardness(1e-6) == Approx(6.6e9).margin(0.03e9));
    CHECK(b->hardness(1.0001e-6) == Approx(6.6e9));
    CHECK(b->hardness(1e-3) == Approx(6.6e9));
    const auto mono = make({{"curve", std::string("monotone")}, {"tabor_factor", 2.8}, {"bulk_hardness", 6.0e9}});
    CHECK(mono->hardness(0.0) == Approx(7.0e9).epsilon(1e-3));
    CHECK(mono->yield_stress(5e-6) == Approx(6.0e9 / 2.8));
    CHECK_THROWS_AS(mono->hardness(-1e-9), std::invalid_argument);
}

TEST_CASE("NC curve A is rejected beyond its positive range") {
    const Scene scene = testing::make_scene(4, 4, 1e-6, Boundary::non_periodic, testing::steel(), testing::steel());
    auto profile = testing::linked_plugin<HardnessProfile>();
    CHECK_THROWS_AS(
        profile->configure(testing::make_params(testing::linked_schema(), {{"curve", std::string("A")}}), scene),
        ParameterError);
    CHECK_NOTHROW(make({{"curve", std::string("A")}, {"layer_thickness", 0.84e-6}}));
    CHECK_THROWS_AS(make({{"curve", std::string("A")}, {"layer_thickness", 0.85e-6}}), ParameterError);
}
