// layer_material.zddp: anvil effect (continuity at p_th, cap at E_max), the yield-stress forms,
// temperature softening (table, arctan), the Poisson ratio in LayerProperties, errors by key.
#include <catch2/catch.hpp>

#include <cmath>
#include <numbers>
#include <string>

#include "tribosim/testing.hpp"

using namespace tribosim;

namespace {

std::unique_ptr<LayerMaterial> layer(const std::map<std::string, ParamValue>& values = {}) {
    return testing::configured_plugin<LayerMaterial>(
        values, testing::make_scene(4, 4, 1e-6, Boundary::non_periodic, testing::steel(), testing::steel()));
}

template <class F>
std::string where_of(F&& f) {
    try {
        f();
    } catch (const InputError& error) {
        return error.where();
    }
    return "no error";
}

const double room = 297.15;

}  // namespace

TEST_CASE("layer_material.zddp: the entry point names the plugin; LayerProperties carries the Poisson ratio") {
    CHECK(std::string(testing::linked_plugin_info().name) == "layer_material.zddp");
    CHECK(std::string(testing::linked_plugin_info().kind) == "layer_material");
    CHECK(layer()->properties(1e9, room).poisson_ratio == 0.3);
    CHECK(layer({{"poisson_ratio", 0.25}})->properties(1e9, room).poisson_ratio == 0.25);
}

TEST_CASE("layer_material.zddp: anvil effect E = E0 + 35 (p - 2 GPa)+, continuous at p_th, capped at 120 GPa") {
    const auto l = layer();
    CHECK(l->properties(0.0, room).youngs_modulus == 80e9);
    CHECK(l->properties(2e9, room).youngs_modulus == 80e9);
    CHECK(l->properties(2e9 * (1.0 + 1e-9), room).youngs_modulus == Approx(80e9).epsilon(1e-9));
    CHECK(l->properties(2.5e9, room).youngs_modulus == Approx(80e9 + 35.0 * 0.5e9).epsilon(1e-14));
    const double at_cap = 2e9 + 40e9 / 35.0;  // 3.143 GPa
    CHECK(l->properties(at_cap * (1.0 - 1e-6), room).youngs_modulus == Approx(120e9).epsilon(1e-5));
    CHECK(l->properties(at_cap * (1.0 - 1e-6), room).youngs_modulus < 120e9);
    CHECK(l->properties(5e9, room).youngs_modulus == 120e9);
    CHECK(layer({{"anvil_slope", 0.0}})->properties(5e9, room).youngs_modulus == 80e9);
}

TEST_CASE("layer_material.zddp: the yield-stress forms of the thesis") {
    CHECK(layer()->properties(3e9, room).yield_stress == 0.7e9);
    CHECK(layer()->properties(3e9, room).hydrostatic_yield_slope == 0.0);
    // Ch. 4.3 / Paper E: sigma_y0 + alpha p_h, evaluated by the consumer at the layer's p_h
    const auto hydro = layer(
        {{"yield_form", std::string("hydrostatic")}, {"yield_stress", 0.5e9}, {"yield_pressure_coefficient", 0.3}});
    CHECK(hydro->properties(1e9, room).yield_stress == 0.5e9);
    CHECK(hydro->properties(1e9, room).hydrostatic_yield_slope == 0.3);
    // continuous threshold form: sigma_y0 + alpha (p - p_th)+
    const auto threshold = layer({{"yield_form", std::string("threshold")}});
    CHECK(threshold->properties(2e9, room).yield_stress == 0.7e9);
    CHECK(threshold->properties(2e9 * (1.0 + 1e-9), room).yield_stress == Approx(0.7e9).epsilon(1e-9));
    CHECK(threshold->properties(3e9, room).yield_stress == Approx(0.8e9).epsilon(1e-14));
    // as printed in Papers G/H: sigma_y0 + alpha p for p > p_th, a jump of alpha p_th = 0.2 GPa
    const auto jump = layer({{"yield_form", std::string("threshold_jump")}});
    CHECK(jump->properties(2e9, room).yield_stress == 0.7e9);
    CHECK(jump->properties(2e9 * (1.0 + 1e-12), room).yield_stress == Approx(0.9e9).epsilon(1e-9));
    CHECK(jump->properties(3e9, room).yield_stress == Approx(1.0e9).epsilon(1e-14));
}

TEST_CASE("layer_material.zddp: softening is off unless given; table softening is linear in T") {
    CHECK(layer()->properties(1e9, 600.0).yield_stress == 0.7e9);  // no softening: T not used
    const std::map<std::string, ParamValue> table{{"softening", std::string("table")},
                                                  {"softening_temperatures", std::vector<double>{300.0, 400.0, 500.0}},
                                                  {"softening_youngs_factors", std::vector<double>{1.0, 0.9, 0.5}},
                                                  {"softening_yield_factors", std::vector<double>{1.0, 0.5, 0.2}}};
    const auto l = layer(table);
    CHECK(l->properties(1e9, 350.0).youngs_modulus == Approx(0.95 * 80e9).epsilon(1e-14));
    CHECK(l->properties(1e9, 450.0).yield_stress == Approx(0.35 * 0.7e9).epsilon(1e-14));
    CHECK(where_of([&] { l->properties(1e9, 299.0); }) == "temperature");
    auto clamped = table;
    clamped["softening_outside_table"] = std::string("clamp");
    CHECK(layer(clamped)->properties(1e9, 900.0).yield_stress == Approx(0.2 * 0.7e9).epsilon(1e-14));
    auto bad = table;
    bad["softening_temperatures"] = std::vector<double>{300.0, 500.0, 400.0};
    CHECK(where_of([&] { layer(bad); }) == "softening_temperatures");
    bad = table;
    bad["softening_yield_factors"] = std::vector<double>{1.0, 0.5};
    CHECK(where_of([&] { layer(bad); }) == "softening_yield_factors");
    CHECK(where_of([] { layer({{"softening", std::string("table")}}); }) == "softening_temperatures");
}

TEST_CASE("layer_material.zddp: arctan softening is 1 at the reference temperature; example values for l.2882") {
    // T_t = 80 C, w = 10 K, C_inf = 0: C(80 C) = (pi/2) / (pi/2 + atan(5.6)) = 0.530
    const auto l = layer({{"softening", std::string("arctan")},
                          {"youngs_softening_transition", 473.15},
                          {"youngs_softening_width", 20.0},
                          {"youngs_softening_residual", 0.5},
                          {"yield_softening_transition", 353.15},
                          {"yield_softening_width", 10.0}});
    CHECK(l->properties(1e9, room).yield_stress == Approx(0.7e9).epsilon(1e-14));
    CHECK(l->properties(1e9, room).youngs_modulus == Approx(80e9).epsilon(1e-14));
    const double c80 = (0.5 * std::numbers::pi) / (0.5 * std::numbers::pi + std::atan(5.6));
    CHECK(c80 == Approx(0.5298).epsilon(1e-4));
    CHECK(l->properties(1e9, 353.15).yield_stress == Approx(c80 * 0.7e9).epsilon(1e-13));
    // E: C_E = 0.5 + 0.5 (pi/2) / (pi/2 + atan(8.8)) at its transition
    const double ce = 0.5 + 0.5 * (0.5 * std::numbers::pi) / (0.5 * std::numbers::pi + std::atan(176.0 / 20.0));
    CHECK(l->properties(1e9, 473.15).youngs_modulus == Approx(ce * 80e9).epsilon(1e-13));
    CHECK(where_of([] {
              layer({{"softening", std::string("arctan")},
                     {"youngs_softening_transition", 473.15},
                     {"youngs_softening_width", 20.0},
                     {"yield_softening_transition", 353.15}});
          }) == "yield_softening_width");
    CHECK(where_of([&] { l->properties(1e9, -1.0); }) == "temperature");
}

TEST_CASE("layer_material.zddp: bad input names the key") {
    CHECK(where_of([] { layer()->properties(-1.0, room); }) == "pressure");
    CHECK(where_of([] { layer({{"max_youngs_modulus", 50e9}}); }) == "max_youngs_modulus");
    CHECK(where_of([] { layer({{"poisson_ratio", 0.5}}); }) == "poisson_ratio");
}
