// Requirements (README: wear_coefficient.expression): an expression that is one constant gives
// the uniform coefficient of wear_coefficient.constant exactly; the Arrhenius coefficient
// k0 exp(-Ea / (R T)) on a temperature field equals its closed form cell by cell; the node reads
// the fields the expression names; workflow parameters reach the constants; a negative or
// non-finite coefficient and malformed constants are errors naming the key and the cell.
#include <catch2/catch.hpp>

#include <cmath>

#include "tribosim/testing.hpp"

using namespace tribosim;
using namespace tribosim::testing;

namespace {

std::unique_ptr<WearCoefficient> coefficient_law(const std::string& expression, const std::string& names,
                                                 const std::vector<double>& values, const Scene& scene) {
    return configured_plugin<WearCoefficient>(
        {{"expression", expression}, {"constant_names", names}, {"constant_values", values}}, scene);
}

std::string parameter_error(const std::map<std::string, ParamValue>& values, const Scene& scene) {
    try {
        configured_plugin<WearCoefficient>(values, scene);
    } catch (const ParameterError& error) {
        return error.what();
    }
    return "no error";
}

}  // namespace

TEST_CASE("a constant expression is the uniform coefficient of wear_coefficient.constant",
          "[wear_coefficient.expression]") {
    const Scene scene = make_scene(5, 3, 1e-6, Boundary::non_periodic, steel(), steel());
    TestContext context(scene);
    for (const auto& [expression, names] : {std::pair{"k", "k"}, std::pair{"1.2e-15", ""}}) {
        auto law =
            coefficient_law(expression, names, names[0] == '\0' ? std::vector<double>{} : std::vector{1.2e-15}, scene);
        CHECK(law->reads().empty());
        Field k;
        law->evaluate(context, k);
        REQUIRE(k.rows() == 5);
        REQUIRE(k.cols() == 3);
        // wear_coefficient.constant fills every cell with k itself
        CHECK((k == 1.2e-15).all());
    }
}

TEST_CASE("the Arrhenius coefficient on the flash temperature equals its closed form",
          "[wear_coefficient.expression]") {
    const int nx = 9, ny = 6;
    const Scene scene = make_scene(nx, ny, 1e-6, Boundary::non_periodic, steel(), steel());
    const double k0 = 2.5e-12, activation_energy = 6.0e4, gas_constant = 8.314462618;  // m^2/N, J/mol, J/(mol K)
    auto law = coefficient_law("k0 * exp(-Ea / (R * temperature.pin))", "k0, Ea, R",
                               {k0, activation_energy, gas_constant}, scene);
    REQUIRE(law->reads() == std::vector<std::string>{"temperature.pin"});
    TestContext context(scene);
    Field temperature(nx, ny);
    for (int i = 0; i < nx; ++i)
        for (int j = 0; j < ny; ++j) temperature(i, j) = 293.15 + 40.0 * i + 7.0 * j;  // 293 to 648 K
    context.fields["temperature.pin"] = temperature;
    Field k;
    for (int pass = 0; pass < 2; ++pass) {  // a second pass reuses the compiled program's arrays
        law->evaluate(context, k);
        for (Eigen::Index index = 0; index < k.size(); ++index) {
            const double closed_form = k0 * std::exp(-activation_energy / (gas_constant * temperature(index)));
            CHECK(k(index) == Approx(closed_form).epsilon(1e-14));
        }
    }
    // the temperature dependence itself: ln(k2/k1) = Ea/R (1/T1 - 1/T2) between the corner cells
    const double t1 = temperature(0, 0), t2 = temperature(nx - 1, ny - 1);
    CHECK(std::log(k(nx - 1, ny - 1) / k(0, 0)) ==
          Approx(activation_energy / gas_constant * (1.0 / t1 - 1.0 / t2)).epsilon(1e-12));
}

TEST_CASE("a coefficient of pressure and temperature reads both fields", "[wear_coefficient.expression]") {
    const Scene scene = make_scene(4, 4, 1e-6, Boundary::non_periodic, steel(), steel());
    auto law =
        coefficient_law("k0 * (1 + pressure / p_ref) * sqrt(temperature.disk / 300)", "k0 p_ref", {1e-15, 1e9}, scene);
    CHECK(law->reads() == std::vector<std::string>{"pressure", "temperature.disk"});
    TestContext context(scene);
    context.fields["pressure"] = Field::Constant(4, 4, 3e9);
    context.fields["temperature.disk"] = Field::Constant(4, 4, 1200.0);
    Field k;
    law->evaluate(context, k);
    CHECK((k - 1e-15 * 4.0 * 2.0).abs().maxCoeff() <= 1e-15 * 8.0 * 1e-15);
}

TEST_CASE("a negative or non-finite coefficient names the key and the cell", "[wear_coefficient.expression]") {
    const int nx = 4, ny = 3;
    const Scene scene = make_scene(nx, ny, 1e-6, Boundary::non_periodic, steel(), steel());
    TestContext context(scene);
    Field temperature = Field::Constant(nx, ny, 400.0);
    temperature(2, 1) = 250.0;
    context.fields["temperature.pin"] = temperature;
    Field k;
    auto negative = coefficient_law("1e-15 * (temperature.pin - 300) / 100", "", {}, scene);
    try {
        negative->evaluate(context, k);
        FAIL("no error for a negative coefficient");
    } catch (const ParameterError& error) {
        CHECK(error.where() == "expression");
        CHECK(std::string(error.what())
                  .find("negative or not finite at cell (2, 1) = -5e-16 where "
                        "temperature.pin = 250") != std::string::npos);
    }
    temperature(2, 1) = 400.0;
    temperature(3, 2) = 0.0;  // 1/T -> inf, exp(-inf) = 0 is finite; log(0) is not
    context.fields["temperature.pin"] = temperature;
    auto logarithm = coefficient_law("1e-15 * log(temperature.pin / 300)", "", {}, scene);
    CHECK_THROWS_WITH(logarithm->evaluate(context, k), Catch::Contains("at cell (3, 2) = -inf"));
    auto arrhenius = coefficient_law("1e-15 * exp(-5000 / temperature.pin)", "", {}, scene);
    REQUIRE_NOTHROW(arrhenius->evaluate(context, k));
    // Eigen's vectorised exp clamps its argument at about -708: exp(-inf) -> 2.2e-308, not 0
    CHECK(k(3, 2) >= 0.0);
    CHECK(k(3, 2) < 1e-300);
}

TEST_CASE("bad expressions and constants are parameter errors naming the key", "[wear_coefficient.expression]") {
    const Scene scene = make_scene(4, 4, 1e-6, Boundary::non_periodic, steel(), steel());
    CHECK(parameter_error({{"expression", std::string("k0 * exp(-Ea / (R * T)")}}, scene) ==
          std::string("expression: expression 'k0 * exp(-Ea / (R * T)', character 23: missing ')' after the "
                      "arguments of exp"));
    CHECK(parameter_error({{"expression", std::string("k0")},
                           {"constant_names", std::string("k0, Ea")},
                           {"constant_values", std::vector{1.0}}},
                          scene) == std::string("constant_values: 1 values for 2 names in constant_names"));
    CHECK(parameter_error({{"expression", std::string("k0")},
                           {"constant_names", std::string("k0 k0")},
                           {"constant_values", std::vector{1.0, 2.0}}},
                          scene) == std::string("constant_names: 'k0' given twice"));
    CHECK(parameter_error({{"expression", std::string("k0")},
                           {"constant_names", std::string("2k")},
                           {"constant_values", std::vector{1.0}}},
                          scene)
              .find("constant_names: '2k' is not a name") == 0);
    CHECK(parameter_error({{"expression", std::string("exp")},
                           {"constant_names", std::string("exp")},
                           {"constant_values", std::vector{1.0}}},
                          scene) == std::string("constant_names: 'exp' is a function or pi, not a constant"));
    // the expression is required
    REQUIRE(linked_schema().find("expression") != nullptr);
    CHECK(linked_schema().find("expression")->required());
}
