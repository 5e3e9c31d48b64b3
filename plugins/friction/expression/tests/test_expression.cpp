// Requirements (README: friction.expression): mu = a + b T on a temperature field equals its
// closed form cell by cell, the load-weighted mean_friction equals sum(mu p) / sum(p) (the mean
// over the contact without a pressure), the node reads the named fields and writes the friction
// field, and a negative coefficient is an error naming the key and the cell.
#include <catch2/catch.hpp>

#include "tribosim/testing.hpp"

using namespace tribosim;
using namespace tribosim::testing;

namespace {

std::unique_ptr<FrictionLaw> friction_law(const std::string& expression, const std::string& names,
                                          const std::vector<double>& values, const Scene& scene) {
    return configured_plugin<FrictionLaw>(
        {{"expression", expression}, {"constant_names", names}, {"constant_values", values}}, scene);
}

}  // namespace

TEST_CASE("mu = a + b T: the closed form cell by cell and the load-weighted mean", "[friction.expression]") {
    const int nx = 6, ny = 4;
    const Scene scene = make_scene(nx, ny, 1e-6, Boundary::non_periodic, steel(), steel());
    const double a = 0.08, b = 2.5e-4;  // 1, 1/K
    auto law = friction_law("a + b * (temperature.pin - 293.15)", "a, b", {a, b}, scene);
    const NodeIo io = law->io();
    CHECK(io.reads == std::vector<std::string>{"temperature.pin"});
    CHECK(io.optional_reads == std::vector<std::string>{"pressure", "contact_mask"});
    CHECK(io.writes == std::vector<std::string>{"friction_coefficient"});

    TestContext context(scene);
    Field temperature(nx, ny), pressure = Field::Zero(nx, ny);
    for (int i = 0; i < nx; ++i)
        for (int j = 0; j < ny; ++j) {
            temperature(i, j) = 293.15 + 60.0 * i + 11.0 * j;
            if (i > 0 && i < nx - 1) pressure(i, j) = 1e9 * (1.0 + 0.5 * i) * (1.0 + 0.1 * j);
        }
    context.fields["temperature.pin"] = temperature;
    context.fields["pressure"] = pressure;
    law->run(context);
    const Field& mu = context.field("friction_coefficient");
    double weighted = 0.0;
    for (Eigen::Index index = 0; index < mu.size(); ++index) {
        const double closed_form = a + b * (temperature(index) - 293.15);
        CHECK(mu(index) == Approx(closed_form).epsilon(1e-14));
        weighted += closed_form * pressure(index);
    }
    CHECK(context.scalar("mean_friction") == Approx(weighted / pressure.sum()).epsilon(1e-13));
    // the weight matters: the plain mean over all cells differs
    CHECK(std::abs(context.scalar("mean_friction") - mu.mean()) > 1e-3);

    // without a pressure: the mean over the contact cells of the mask
    TestContext unloaded(scene);
    unloaded.fields["temperature.pin"] = temperature;
    Field mask = Field::Zero(nx, ny);
    mask.row(2).setOnes();
    unloaded.fields["contact_mask"] = mask;
    law->run(unloaded);
    CHECK(unloaded.scalar("mean_friction") == Approx(a + b * (60.0 * 2 + 11.0 * 1.5)).epsilon(1e-13));
}

TEST_CASE("a friction law of pressure reads it once; a constant expression is friction.constant",
          "[friction.expression]") {
    const Scene scene = make_scene(3, 3, 1e-6, Boundary::non_periodic, steel(), steel());
    auto pressure_law = friction_law("mu0 * (pressure / p0) ^ (-1/3)", "mu0, p0", {0.1, 1e9}, scene);
    CHECK(pressure_law->io().reads == std::vector<std::string>{"pressure"});
    CHECK(pressure_law->io().optional_reads == std::vector<std::string>{"contact_mask"});
    TestContext context(scene);
    context.fields["pressure"] = Field::Constant(3, 3, 8e9);
    pressure_law->run(context);
    CHECK((context.field("friction_coefficient") - 0.05).abs().maxCoeff() <= 1e-15);
    CHECK(context.scalar("mean_friction") == Approx(0.05).epsilon(1e-14));

    auto constant = friction_law("0.1", "", {}, scene);
    TestContext plain(scene);
    constant->run(plain);
    CHECK((plain.field("friction_coefficient") == 0.1).all());
    CHECK(plain.scalar("mean_friction") == Approx(0.1).epsilon(1e-15));
}

TEST_CASE("a negative coefficient of friction is an error naming the cell", "[friction.expression]") {
    const Scene scene = make_scene(3, 2, 1e-6, Boundary::non_periodic, steel(), steel());
    auto law = friction_law("0.4 - 1e-3 * (temperature.disk - 300)", "", {}, scene);
    TestContext context(scene);
    Field temperature = Field::Constant(3, 2, 400.0);
    temperature(1, 1) = 800.0;
    context.fields["temperature.disk"] = temperature;
    try {
        law->run(context);
        FAIL("no error for mu < 0");
    } catch (const ParameterError& error) {
        CHECK(error.where() == "expression");
        CHECK(std::string(error.what()).find("at cell (1, 1) = -0.1 where temperature.disk = 800") !=
              std::string::npos);
    }
    CHECK_THROWS_AS(friction_law("friction_coefficient * 2", "", {}, scene), ParameterError);
    CHECK_THROWS_AS(friction_law("0.1 +", "", {}, scene), ParameterError);
}
