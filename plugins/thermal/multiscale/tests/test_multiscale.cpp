// Requirements (README: thermal.multiscale): a plastic micro contact heats both bodies as a uniform
// square source of its area, and an elastic one as a Hertz source, at the closed-form centre
// temperatures of a stationary source (C&J), the heat mu F U split equally between equal bodies;
// a distant neighbour adds the point-source rise P / (2 pi K r) erfc(r / (2 sqrt(kappa t)));
// the outputs are consistent (heat flux, summit table at centre cells only); bad input names its key.
#include <catch2/catch.hpp>

#include <cmath>
#include <numbers>

#include "tribosim/numerics/moving_heat_source.hpp"
#include "tribosim/testing.hpp"

using namespace tribosim;
using namespace tribosim::testing;

namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kSpeed = 1e-5;  // m/s: micro Peclet ~ 1e-6, contact time ~ 0.2 s (nearly steady)
constexpr double kMu = 0.1;

Scene slow_scene() {
    Scene scene = make_scene(64, 64, 1e-6, Boundary::non_periodic, steel(), steel());
    scene.bodies[0].speed = 0.0;
    scene.bodies[1].speed = kSpeed;
    scene.bodies[0].bulk_temperature = scene.bodies[1].bulk_temperature = 300.0;
    return scene;
}

// summits (i, j, load, semi-axis, plastic fraction) on an otherwise empty table; no macro pressure
void put_summits(TestContext& context, const std::vector<std::tuple<int, int, double, double, double>>& summits) {
    const Grid& g = context.scene().grid;
    for (const char* name : {"pressure", "macro_pressure", "summit.load", "summit.semi_axis_x", "summit.semi_axis_y",
                             "summit.plastic_fraction"})
        context.fields[name] = Field::Zero(g.nx, g.ny);
    for (const auto& [i, j, load, semi, plastic] : summits) {
        context.fields["summit.load"](i, j) = load;
        context.fields["pressure"](i, j) = load / g.cell_area();
        context.fields["summit.semi_axis_x"](i, j) = semi;
        context.fields["summit.semi_axis_y"](i, j) = semi;
        context.fields["summit.plastic_fraction"](i, j) = plastic;
    }
}

double conductivity() {
    return steel().conductivity;
}
double diffusivity() {
    const Material m = steel();
    return m.conductivity / (m.density * m.specific_heat);
}
// long-time deficit of a source of power P after t: P / (2 pi K sqrt(pi kappa t)) (point source)
double deficit(double power, double time) {
    return power / (2 * kPi * conductivity() * std::sqrt(kPi * diffusivity() * time));
}

}  // namespace

TEST_CASE("a plastic micro contact heats like a uniform square of its area", "[thermal.multiscale]") {
    const Scene scene = slow_scene();
    auto thermal = configured_plugin<ThermalModel>({{"friction", kMu}}, scene);
    TestContext context(scene);
    const double load = 1e-3, a = 1e-6;
    put_summits(context, {{32, 32, load, a, 1.0}});
    thermal->run(context);
    // each body takes half of P = mu F U (equal bodies, nearly stationary); the centre of a
    // uniform square of side s = sqrt(pi) a: 2 q s ln(1 + sqrt 2) / (pi K), q = P / s^2
    const double half_power = 0.5 * kMu * load * kSpeed;
    const double side = std::sqrt(kPi) * a, time = 2 * a / kSpeed;
    const double expected =
        2 * (half_power / (side * side)) * side * std::log(1 + std::sqrt(2.0)) / (kPi * conductivity()) -
        deficit(half_power, time);
    CHECK(context.fields.at("partition_factor")(32, 32) == Approx(0.5).epsilon(1e-6));
    CHECK(context.fields.at("temperature.upper")(32, 32) - 300.0 == Approx(expected).epsilon(1e-4));
    CHECK(context.fields.at("temperature.lower")(32, 32) - 300.0 == Approx(expected).epsilon(1e-4));
    CHECK(context.fields.at("summit.max_temperature")(32, 32) - 300.0 == Approx(expected).epsilon(1e-4));
    CHECK((context.fields.at("summit.max_temperature") > 0.0).count() == 1);
    CHECK(context.scalar("summits_heated") == 1);
    CHECK(context.scalar("max_contact_time") == Approx(time).epsilon(1e-12));
    CHECK(context.scalar("total_heat") == Approx(kMu * load * kSpeed).epsilon(1e-12));
    CHECK(context.scalar("micro_peclet") < 1e-5);
}

TEST_CASE("an elastic micro contact heats like a Hertz source", "[thermal.multiscale]") {
    // centre of a stationary circular Hertz flux: q0 pi a / (4 K) = 3 P / (8 a K), P = 2/3 pi a^2 q0
    const Scene scene = slow_scene();
    const double load = 1e-3, a = 1e-6, time = 2 * a / kSpeed;
    const double half_power = 0.5 * kMu * load * kSpeed;
    const double expected = 3 * half_power / (8 * a * conductivity()) - deficit(half_power, time);
    double previous_error = 1.0;
    for (long long m : {8LL, 32LL}) {
        auto thermal = configured_plugin<ThermalModel>({{"friction", kMu}, {"hertz_subdivisions", m}}, scene);
        TestContext context(scene);
        put_summits(context, {{32, 32, load, a, 0.2}});
        thermal->run(context);
        const double rise = context.fields.at("summit.max_temperature")(32, 32) - 300.0;
        const double error = std::abs(rise / expected - 1);
        INFO("subdivisions " << m << ": rise " << rise << " K, closed form " << expected << " K");
        CHECK(error < previous_error);
        CHECK(error < (m == 8 ? 0.03 : 0.01));
        previous_error = error;
    }
}

TEST_CASE("a distant micro contact adds the point-source rise", "[thermal.multiscale]") {
    const Scene scene = slow_scene();
    auto thermal = configured_plugin<ThermalModel>({{"friction", kMu}, {"neighbour_cutoff", 30e-6}}, scene);
    TestContext context(scene);
    const double load = 1e-3, a = 0.5e-6, r = 20e-6, time = 2 * a / kSpeed;
    put_summits(context, {{22, 32, load, a, 1.0}, {42, 32, load, a, 1.0}});
    thermal->run(context);
    TestContext alone(scene);
    put_summits(alone, {{22, 32, load, a, 1.0}});
    auto single = configured_plugin<ThermalModel>({{"friction", kMu}}, scene);
    single->run(alone);
    const double half_power = 0.5 * kMu * load * kSpeed;
    const double point =
        half_power / (2 * kPi * conductivity() * r) * std::erfc(r / (2 * std::sqrt(diffusivity() * time)));
    const double added =
        context.fields.at("summit.max_temperature")(22, 32) - alone.fields.at("summit.max_temperature")(22, 32);
    CHECK(added == Approx(point).epsilon(2e-3));
    CHECK(context.scalar("max_neighbour_rise") == Approx(point).epsilon(2e-3));
    // both summits see the same neighbour rise (equal summits, nearly stationary bodies)
    CHECK(context.fields.at("summit.max_temperature")(42, 32) ==
          Approx(context.fields.at("summit.max_temperature")(22, 32)).epsilon(1e-9));
    // beyond the cut-off a neighbour is left out
    auto near = configured_plugin<ThermalModel>({{"friction", kMu}, {"neighbour_cutoff", 10e-6}}, scene);
    TestContext cut(scene);
    put_summits(cut, {{22, 32, load, a, 1.0}, {42, 32, load, a, 1.0}});
    near->run(cut);
    CHECK(cut.scalar("max_neighbour_rise") == 0.0);
}

TEST_CASE("a neighbour's heat is carried downstream by the moving body", "[thermal.multiscale]") {
    // two equal plastic summits 6 um apart along x on a disk at 5 m/s (micro Peclet ~ 0.1), the
    // pin stationary: by symmetry both have the same self-heating and partition f, and only the
    // disk's neighbour rise differs, by (1 - f) P [G(+d) - G(-d)], G the rise per watt of the
    // source rectangle on the disk at the target's centre; heat released upstream reaches the
    // downstream summit
    Scene scene = make_scene(48, 48, 1e-6, Boundary::non_periodic, steel(), steel());
    scene.bodies[0].speed = 0.0;
    scene.bodies[1].speed = 5.0;
    scene.bodies[0].bulk_temperature = scene.bodies[1].bulk_temperature = 300.0;
    const double load = 2e-3, a = 1e-6, d = 6e-6;
    for (const double far : {1e-5, 0.0}) {
        auto thermal = configured_plugin<ThermalModel>(
            {{"friction", kMu}, {"macro_heating_time", 1e-3}, {"neighbour_far_tolerance", far}}, scene);
        TestContext context(scene);
        put_summits(context, {{20, 24, load, a, 1.0}, {26, 24, load, a, 1.0}});
        thermal->run(context);
        const double f = context.fields.at("partition_factor")(20, 24);
        CHECK(context.fields.at("partition_factor")(26, 24) == Approx(f).epsilon(1e-12));
        numerics::HeatedBody disk{.speed = 5.0, .conductivity = conductivity(), .diffusivity = diffusivity(),
                                  .heating_time = 2 * a / 5.0};
        const double half = 0.5 * std::sqrt(kPi) * a, per_watt = 1.0 / (kPi * a * a);
        const double downstream = per_watt * numerics::rectangle_surface_temperature(d, 0, half, half, disk, 1e-10);
        const double upstream = per_watt * numerics::rectangle_surface_temperature(-d, 0, half, half, disk, 1e-10);
        const double power = kMu * load * 5.0;
        const double expected = (1 - f) * power * (downstream - upstream);
        const Field& disk_temperature = context.fields.at("temperature.lower");
        const double difference = disk_temperature(26, 24) - disk_temperature(20, 24);
        INFO("far tolerance " << far << ": partition " << f << ", difference " << difference << " K, expected "
                              << expected << " K");
        CHECK(downstream > 3 * upstream);
        CHECK(difference > 0.0);
        CHECK(difference == Approx(expected).epsilon(1e-4));
        // the pin is stationary: its neighbour rise is the same at both summits
        const Field& pin_temperature = context.fields.at("temperature.upper");
        CHECK(pin_temperature(26, 24) == Approx(pin_temperature(20, 24)).epsilon(1e-9));
    }
}

TEST_CASE("the point-source far field of the neighbours equals their quadrature", "[thermal.multiscale]") {
    // a cluster of elastic and plastic summits 3 - 12 um apart on a fast disk (micro Peclet ~ 1)
    Scene scene = make_scene(48, 48, 1e-6, Boundary::non_periodic, steel(), steel());
    scene.bodies[0].speed = 0.0;
    scene.bodies[1].speed = 5.0;
    scene.bodies[0].bulk_temperature = scene.bodies[1].bulk_temperature = 300.0;
    const std::vector<std::tuple<int, int, double, double, double>> summits = {
        {20, 20, 2e-3, 1.0e-6, 0.0}, {24, 21, 1e-3, 0.8e-6, 1.0}, {17, 26, 3e-3, 1.2e-6, 0.0},
        {29, 24, 1e-3, 0.7e-6, 0.0}, {23, 30, 2e-3, 1.0e-6, 1.0}, {32, 18, 1e-3, 0.9e-6, 0.0}};
    double largest_neighbour = 0.0;
    Field fast_temperature, exact_temperature;
    for (const double far : {1e-5, 0.0}) {
        auto thermal = configured_plugin<ThermalModel>(
            {{"friction", kMu}, {"macro_heating_time", 1e-3}, {"neighbour_far_tolerance", far}}, scene);
        TestContext context(scene);
        put_summits(context, summits);
        thermal->run(context);
        (far > 0.0 ? fast_temperature : exact_temperature) = context.fields.at("summit.max_temperature");
        largest_neighbour = context.scalar("max_neighbour_rise");
        CHECK(context.scalar("max_micro_rise") > 1.0);
    }
    CHECK(largest_neighbour > 0.05);  // the neighbours matter here
    for (const auto& [i, j, load, semi, plastic] : summits)
        CHECK(std::abs(fast_temperature(i, j) - exact_temperature(i, j)) < 1e-5 * (exact_temperature(i, j) - 300.0));
}

TEST_CASE("the tabulated Hertz self-heating equals the quadrature", "[thermal.multiscale]") {
    // 24 elastic summits of aspect ratio a_y / a_x 0.3-3 and Fourier number kappa dt / a_x^2
    // 0.3-30 (a_x 0.4-40 um at U = 2 m/s) on the stationary pin and the moving disk
    Scene scene = make_scene(64, 64, 1e-6, Boundary::non_periodic, steel(), steel());
    scene.bodies[0].speed = 0.0;
    scene.bodies[1].speed = 2.0;
    scene.bodies[0].bulk_temperature = scene.bodies[1].bulk_temperature = 300.0;
    const double fourier_per_metre = 2.0 * diffusivity() / 2.0;  // F a_x = 2 kappa / U
    Field temperature[2];
    for (const bool table : {true, false}) {
        auto thermal = configured_plugin<ThermalModel>(
            {{"friction", kMu}, {"macro_heating_time", 1e-3}, {"self_heating_table", table}}, scene);
        TestContext context(scene);
        const Grid& g = scene.grid;
        for (const char* name : {"pressure", "macro_pressure", "summit.load", "summit.semi_axis_x",
                                 "summit.semi_axis_y", "summit.plastic_fraction"})
            context.fields[name] = Field::Zero(g.nx, g.ny);
        for (int n = 0; n < 24; ++n) {
            const int i = 6 + 10 * (n % 6), j = 8 + 16 * (n / 6);
            const double fourier = 0.3 * std::pow(100.0, n / 23.0);
            const double ratio = 0.3 * std::pow(10.0, ((7 * n) % 24) / 23.0);
            const double semi_x = fourier_per_metre / fourier;
            context.fields["summit.load"](i, j) = 1e-3;
            context.fields["pressure"](i, j) = 1e-3 / g.cell_area();
            context.fields["summit.semi_axis_x"](i, j) = semi_x;
            context.fields["summit.semi_axis_y"](i, j) = ratio * semi_x;
        }
        thermal->run(context);
        CHECK(context.scalar("tabulated_self_heating") == (table ? 48 : 0));
        CHECK(context.scalar("direct_self_heating") == (table ? 0 : 48));
        temperature[table ? 0 : 1] = context.fields.at("summit.max_temperature");
    }
    const Field& direct = temperature[1];
    for (Eigen::Index n = 0; n < direct.size(); ++n)
        if (direct.data()[n] > 0.0)
            CHECK(std::abs(temperature[0].data()[n] - direct.data()[n]) < 1e-6 * (direct.data()[n] - 300.0));
}

TEST_CASE("thermal.multiscale rejects input it cannot model, naming the key", "[thermal.multiscale]") {
    Scene still = slow_scene();
    still.bodies[1].speed = 0.0;
    CHECK_THROWS_AS(configured_plugin<ThermalModel>({}, still), InputError);
    Scene line = make_scene(16, 16, 1e-6, Boundary::line_contact, steel(), steel());
    line.bodies[1].speed = 1.0;  // body 1 stationary on a grid periodic in y: no steady state
    CHECK_THROWS_WITH(configured_plugin<ThermalModel>({}, line), Catch::Contains("macro_heating_time"));
    CHECK_NOTHROW(configured_plugin<ThermalModel>({{"macro_heating_time", 1.0}}, line));
    CHECK_THROWS_WITH(configured_plugin<ThermalModel>({{"macro_heating_time", 1.0}, {"loop_time", true}}, line),
                      Catch::Contains("loop_time"));
}

TEST_CASE("a line contact's macro temperature on one row equals the whole grid's", "[thermal.multiscale]") {
    // a Hertz strip, uniform along y: solved on one row spanning L_y; a friction field that varies
    // by 1e-12 along y forces the whole grid: both agree
    Scene scene = make_scene(48, 16, 2e-6, Boundary::line_contact, steel(), steel());
    scene.bodies[1].speed = 1.0;
    const Grid& g = scene.grid;
    TestContext context(scene);
    put_summits(context, {{24, 8, 0.02, 2e-6, 0.0}, {30, 3, 0.01, 1e-6, 1.0}});
    for (int i = 0; i < g.nx; ++i) {
        const double u = g.x(i) / 30e-6;
        context.fields["macro_pressure"].row(i).setConstant(u * u < 1 ? 1e9 * std::sqrt(1 - u * u) : 0.0);
    }
    auto row = configured_plugin<ThermalModel>({{"friction", kMu}, {"macro_heating_time", 0.01}}, scene);
    row->run(context);
    TestContext whole(scene);
    whole.fields = context.fields;
    whole.fields["friction_coefficient"] = Field::Constant(g.nx, g.ny, kMu);
    for (int j = 0; j < g.ny; ++j) whole.fields["friction_coefficient"](0, j) *= 1 + 1e-12 * j;
    auto full = configured_plugin<ThermalModel>({{"friction", kMu}, {"macro_heating_time", 0.01}}, scene);
    full->run(whole);
    CHECK(context.scalar("max_macro_temperature") > 300.0);  // heated: about 36 K
    for (const char* name : {"temperature.upper", "temperature.lower", "summit.max_temperature"}) {
        const Field& a = context.fields.at(name);
        const Field& b = whole.fields.at(name);
        CHECK((a - b).abs().maxCoeff() < 1e-6 * (b.abs().maxCoeff()));
    }
    CHECK(context.fields.at("partition_factor")(24, 0) ==
          Approx(whole.fields.at("partition_factor")(24, 0)).epsilon(1e-5));
}
