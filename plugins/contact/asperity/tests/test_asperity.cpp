// Requirements (README: contact.asperity): identical summits share a patch's Hertz load and sit
// at the closed-form Hertz interference; the macroscopic Hertz contact has the closed-form size
// (the Paper C rig widths with R_eq = 8 R); the pressure field, the summit loads and the macro
// pressure each carry the load; a fully plastic footprint presses at H; bad input names its key.
#include <catch2/catch.hpp>

#include <cmath>
#include <numbers>

#include "tribosim/testing.hpp"

using namespace tribosim;
using namespace tribosim::testing;

namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kHardness = 6e9;

Scene hard_scene(int nx, int ny, double spacing, Boundary boundary) {
    Scene scene = make_scene(nx, ny, spacing, boundary, steel(), steel());
    for (Body& body : scene.bodies) body.material.hardness = kHardness;
    return scene;
}

// h = A (cos(2 pi i / period) + cos(2 pi j / period)): identical circular summits, one per period
Field egg_box(const Grid& grid, int period, double amplitude) {
    Field h(grid.nx, grid.ny);
    for (int i = 0; i < grid.nx; ++i)
        for (int j = 0; j < grid.ny; ++j)
            h(i, j) = amplitude * (std::cos(2 * kPi * i / period) + std::cos(2 * kPi * j / period));
    return h;
}

double field_sum(const Field& f, double cell_area) {
    return f.sum() * cell_area;
}

}  // namespace

TEST_CASE("identical summits share the Hertz load at the closed-form interference", "[contact.asperity]") {
    // one patch covering the grid: every summit carries F / N at the Hertz interference
    const Scene scene = hard_scene(64, 64, 1e-6, Boundary::non_periodic);
    const double amplitude = 0.1e-6;
    const int period = 4;
    auto contact = configured_plugin<ContactModel>({{"rough_body", std::string("lower")},
                                                    {"macro_shape", std::string("sphere")},
                                                    {"radius", 1e-3},
                                                    {"radius_correction", 1.0},
                                                    {"patch_length", 64e-6}},
                                                   scene);
    TestContext context(scene);
    context.fields["height.lower"] = egg_box(scene.grid, period, amplitude);
    context.load_value = 0.05;
    contact->run(context);
    const double cell = scene.grid.cell_area();
    const Field& load = context.fields.at("summit.load");
    const long loaded = (load > 0.0).count();
    // summits at i, j = 4, 8, ..., 60 (the edges are not candidates): 15 x 15
    CHECK(context.scalar("summits") == 225);
    REQUIRE(loaded == 225);
    const double per_summit = 0.05 / 225;
    CHECK(load.maxCoeff() == Approx(per_summit).epsilon(1e-9));
    CHECK(load.sum() == Approx(0.05).epsilon(1e-10));
    // discrete summit radius 1 / (A (2 - 2 cos(2 pi / period)) / dx^2), and Hertz (elastic)
    const double beta = 1.0 / (amplitude * (2 - 2 * std::cos(2 * kPi / period)) / 1e-12);
    const double modulus = scene.composite_modulus();
    const double omega = std::pow(per_summit / (4.0 / 3.0 * modulus * std::sqrt(beta)), 2.0 / 3.0);
    CHECK(context.scalar("elastic_summits") == 225);
    CHECK(context.fields.at("summit.interference").maxCoeff() == Approx(omega).epsilon(1e-8));
    CHECK(context.fields.at("summit.semi_axis_x").maxCoeff() == Approx(std::sqrt(beta * omega)).epsilon(1e-8));
    CHECK(context.scalar("real_contact_area") == Approx(225 * kPi * beta * omega).epsilon(1e-8));
    CHECK(context.scalar("separation") == Approx(2 * amplitude - omega).epsilon(1e-8));
    // load conservation: pressure field, summits and macro pressure
    CHECK(field_sum(context.fields.at("pressure"), cell) == Approx(0.05).epsilon(1e-10));
    CHECK(context.scalar("load") == Approx(0.05).epsilon(1e-10));
    CHECK(field_sum(context.fields.at("macro_pressure"), cell) == Approx(0.05).epsilon(1e-12));
    CHECK(context.scalar("hertz_half_width") == Approx(std::cbrt(3 * 0.05 * 1e-3 / (4 * modulus))).epsilon(1e-12));
    CHECK((context.fields.at("contact_mask") > 0.5).count() == (context.fields.at("pressure") > 0.0).count());
    CHECK(context.warnings.empty());  // the flat stays above the mean plane

    // pressed beyond the summits' height above the mean plane: a warning (independent summits
    // are beyond their validity), and still the load balance
    auto pressed = configured_plugin<ContactModel>({{"rough_body", std::string("lower")},
                                                    {"macro_shape", std::string("sphere")},
                                                    {"radius", 1e-4},
                                                    {"radius_correction", 1.0},
                                                    {"patch_length", 64e-6}},
                                                   scene);
    TestContext deep(scene);
    deep.fields["height.lower"] = context.fields["height.lower"];
    deep.load_value = 10.0;
    pressed->run(deep);
    CHECK(deep.scalar("separation") < 0.0);
    CHECK(deep.warnings.size() == 1);
    CHECK(field_sum(deep.fields.at("pressure"), cell) == Approx(10.0).epsilon(1e-10));
}

TEST_CASE("the macro Hertz strip with R_eq = 8 R has the Paper C rig widths", "[contact.asperity]") {
    // line contact, R = 2 mm, zeta = 8, L = 3.4 mm, steel on steel (E* = 115.4 GPa):
    // 2b = 2 sqrt(4 (F/L) R_eq / (pi E*)) = 395 / 353 / 288 / 204 um at 750 / 600 / 400 / 200 N
    const Scene scene = hard_scene(256, 32, 2e-6, Boundary::line_contact);
    auto contact = configured_plugin<ContactModel>(
        {{"rough_body", std::string("lower")}, {"radius", 2e-3}, {"contact_length", 3.4e-3}}, scene);
    const double modulus = scene.composite_modulus();
    const double loads[] = {750, 600, 400, 200}, widths[] = {395e-6, 353e-6, 288e-6, 204e-6};
    for (int n = 0; n < 4; ++n) {
        TestContext context(scene);
        context.fields["height.lower"] = egg_box(scene.grid, 4, 0.1e-6);
        context.load_value = loads[n];
        contact->run(context);
        const double b = context.scalar("hertz_half_width");
        CHECK(b == Approx(std::sqrt(4 * loads[n] / 3.4e-3 * 16e-3 / (kPi * modulus))).epsilon(1e-12));
        CHECK(2 * b == Approx(widths[n]).margin(0.5e-6));
        CHECK(context.scalar("hertz_max_pressure") == Approx(2 * loads[n] / 3.4e-3 / (kPi * b)).epsilon(1e-12));
        // the mesh carries F L_y / L; every load reported is the load on the whole contact
        const double mesh = loads[n] * scene.grid.length_y() / 3.4e-3;
        CHECK(field_sum(context.fields.at("macro_pressure"), scene.grid.cell_area()) == Approx(mesh).epsilon(1e-12));
        CHECK(field_sum(context.fields.at("pressure"), scene.grid.cell_area()) == Approx(mesh).epsilon(1e-9));
        CHECK(context.scalar("load") == Approx(loads[n]).epsilon(1e-9));
        CHECK(context.scalar("macro_load") == Approx(loads[n]).epsilon(1e-12));
        // contact only under the macro strip (patch resolution 20 um)
        CHECK(context.scalar("contact_width") <= 2 * b + 2 * 20e-6);
        CHECK(context.scalar("contact_width") >= 2 * b - 2 * 20e-6);
        // the macro pressure is symmetric about the centre line
        const Field& macro = context.fields.at("macro_pressure");
        CHECK(macro(10, 0) == Approx(macro(245, 0)).epsilon(1e-9));
        CHECK(context.warnings.size() == (context.scalar("separation") < 0.0 ? 1u : 0u));
        CHECK(context.scalar("implied_radius_correction") == Approx(8.0).epsilon(1e-12));
        // the measured width of Paper C Table 4 instead: the Hertz shape over it carries the load,
        // and zeta = pi E* b^2 / (4 w R) is the one that fits it (6.2 / 8.5 / 12.1 / 28.4)
        const double measured[] = {348e-6, 364e-6, 354e-6, 384e-6}, fitted[] = {6.2, 8.5, 12.1, 28.4};
        auto given = configured_plugin<ContactModel>({{"rough_body", std::string("lower")},
                                                      {"radius", 2e-3},
                                                      {"contact_length", 3.4e-3},
                                                      {"macro_half_width", measured[n] / 2}},
                                                     scene);
        TestContext wide(scene);
        wide.fields["height.lower"] = egg_box(scene.grid, 4, 0.1e-6);
        wide.load_value = loads[n];
        given->run(wide);
        CHECK(wide.scalar("hertz_half_width") == Approx(measured[n] / 2).epsilon(1e-15));
        CHECK(wide.scalar("hertz_max_pressure") == Approx(2 * loads[n] / 3.4e-3 / (kPi * measured[n] / 2)).epsilon(1e-12));
        CHECK(field_sum(wide.fields.at("macro_pressure"), scene.grid.cell_area()) == Approx(mesh).epsilon(1e-12));
        CHECK(wide.scalar("implied_radius_correction") == Approx(fitted[n]).margin(0.05));
    }
}

TEST_CASE("a fully plastic summit presses at the hardness over its footprint", "[contact.asperity]") {
    // one blunt summit in the middle of the grid, a load beyond its fully plastic limit: its
    // footprint covers many cells, a cell inside it carries H, and the cells carry the load
    const Scene scene = hard_scene(128, 128, 0.5e-6, Boundary::non_periodic);
    auto contact = configured_plugin<ContactModel>({{"rough_body", std::string("lower")},
                                                    {"macro_shape", std::string("sphere")},
                                                    {"radius", 5e-3},
                                                    {"radius_correction", 1.0},
                                                    {"patch_length", 64e-6}},
                                                   scene);
    TestContext context(scene);
    context.fields["height.lower"] = egg_box(scene.grid, 64, 4e-6);
    context.load_value = 0.3;
    contact->run(context);
    REQUIRE(context.scalar("summits_in_contact") == 1);
    REQUIRE(context.scalar("plastic_summits") == 1);
    const Field& pressure = context.fields.at("pressure");
    CHECK(field_sum(pressure, scene.grid.cell_area()) == Approx(0.3).epsilon(1e-10));
    CHECK(context.scalar("real_mean_pressure") == Approx(kHardness).epsilon(1e-12));
    CHECK(context.fields.at("summit.semi_axis_x")(64, 64) > 6 * 0.5e-6);
    CHECK(pressure(64, 64) == Approx(kHardness).epsilon(0.03));
    CHECK(pressure(60, 66) == Approx(kHardness).epsilon(0.03));
    CHECK(pressure.maxCoeff() <= kHardness * 1.03);
    CHECK(context.fields.at("summit.plastic_fraction")(64, 64) == 1.0);
}

TEST_CASE("contact.asperity rejects input it cannot model, naming the key", "[contact.asperity]") {
    const Scene periodic = hard_scene(32, 32, 1e-6, Boundary::non_periodic);
    CHECK_THROWS_WITH(
        configured_plugin<ContactModel>({{"rough_body", std::string("lower")}, {"radius", 2e-3}}, periodic),
        Catch::Contains("macro_shape") && Catch::Contains("line_contact"));
    CHECK_THROWS_AS(configured_plugin<ContactModel>({{"rough_body", std::string("lower")},
                                                     {"radius", 2e-3},
                                                     {"macro_shape", std::string("sphere")},
                                                     {"contact_length", 1e-3}},
                                                    periodic),
                    ParameterError);
    Scene soft = make_scene(32, 32, 1e-6, Boundary::non_periodic, steel(), steel());
    CHECK_THROWS_WITH(
        configured_plugin<ContactModel>(
            {{"rough_body", std::string("lower")}, {"radius", 2e-3}, {"macro_shape", std::string("sphere")}}, soft),
        Catch::Contains("hardness"));
    // a macro contact wider than the grid
    auto contact = configured_plugin<ContactModel>(
        {{"rough_body", std::string("lower")}, {"radius", 2e-3}, {"macro_shape", std::string("sphere")}}, periodic);
    TestContext context(periodic);
    context.fields["height.lower"] = egg_box(periodic.grid, 4, 0.1e-6);
    context.load_value = 100.0;
    CHECK_THROWS_AS(contact->run(context), InputError);
}
