// Requirements (README: wear.tribochemical): the layer indentation of the pure-pressure closed
// form (thesis stress form), h_inst = F(delta) for the sign-corrected Paper H polynomial (the
// integral by hand) and the literal form, the chord-length rule on a hand-made mask,
// K = h_inst / l and h = K ds, the accumulation inside a coupled group and over increments, the
// moving-body spreading of wear.archard (volume kept per grid line), the clamp delta <= h_balance,
// the scalars (W, dW/ds, W/(F s), l, mean and maximum delta), zero contact -> zero wear and no
// NaN, a layer material node, and bad input naming its key.
#include <catch2/catch.hpp>

#include <cmath>

#include "tribosim/testing.hpp"

using namespace tribosim;
using namespace tribosim::testing;

namespace {

constexpr double kThickness = 70e-9;                                       // m, Paper G/H
constexpr double kLayerE = 40e9, kLayerNu = 0.3, kLayerYield = 1e9 / 2.8;  // Paper G l.2938, H = 2.8 sigma_y
const double kLayerShear = kLayerE / (2.0 * (1.0 + kLayerNu));
constexpr double kDx = 1e-6;

// F(d) of Paper H eq. 6 with the signs swapped, by hand: int_0^d (8.49e13 z^2 - 1.8e20 z^3) dz.
double paper_h_integral(double d) {
    return 8.49e13 / 3.0 * d * d * d - 1.8e20 / 4.0 * d * d * d * d;
}

// Pure pressure p on a layer over an unstressed bulk, no traction (thesis form): trial stress
// (0, 0, -p), q = p, d_eps_zz = -(p - sigma_y) / (3 G_l) when p > sigma_y.
double closed_form_indentation(double p) {
    return p > kLayerYield ? (p - kLayerYield) / (3.0 * kLayerShear) * kThickness : 0.0;
}

Scene disk_scene(int nx, int ny, double disk_speed = 0.0) {
    Scene scene = make_scene(nx, ny, kDx, Boundary::non_periodic, steel(), steel());
    scene.bodies[0].name = "ball";
    scene.bodies[1].name = "disk";
    scene.bodies[1].speed = disk_speed;
    scene.bodies[0].bulk_temperature = 298.15;
    scene.bodies[1].bulk_temperature = 298.15;
    return scene;
}

std::map<std::string, ParamValue> constants(const std::string& body = "ball") {
    return {{"body", body},
            {"balance_thickness", kThickness},
            {"layer_youngs_modulus", kLayerE},
            {"layer_poisson_ratio", kLayerNu},
            {"layer_yield_stress", kLayerYield},
            {"layer_friction", 0.0}};
}

std::unique_ptr<WearLaw> configured(const Scene& scene, std::map<std::string, ParamValue> values,
                                    const LayerMaterial* material = nullptr) {
    auto law = linked_plugin<WearLaw>();
    Params params = make_params(linked_schema(), values);
    if (material != nullptr) params.set_node("layer_material", "material", material);
    law->configure(params, scene);
    return law;
}

// Pressure field, mask 1 where p > 0, zero bulk surface stress at depth 0 (the closed form).
TestContext loaded(const Scene& scene, const Field& pressure) {
    TestContext context(scene);
    context.fields["pressure"] = pressure;
    context.fields["contact_mask"] = (pressure.array() > 0.0).cast<double>().matrix();
    for (const char* name : {"stress.xx", "stress.yy", "stress.zz", "stress.xy", "stress.xz", "stress.yz"}) {
        VolumeField volume;
        volume.depths = {0.0};
        volume.layers = {Field::Zero(pressure.rows(), pressure.cols())};
        context.volumes[name] = volume;
    }
    context.load_value = pressure.sum() * scene.grid.cell_area();
    return context;
}

// 8 x 4 grid (x along rows): line y_0 has a run of 3 cells (x 1-3), y_1 runs of 2 (x 0-1) and
// 1 (x 5), y_2 none, y_3 one run of 4 (x 4-7). 4 runs, 10 cells: l = 2.5 dx.
Field chord_pressure(double p) {
    Field pressure = Field::Zero(8, 4);
    for (int i = 1; i <= 3; ++i) pressure(i, 0) = p;
    pressure(0, 1) = pressure(1, 1) = pressure(5, 1) = p;
    for (int i = 4; i <= 7; ++i) pressure(i, 3) = p;
    return pressure;
}

std::string key_of(const Scene& scene, const std::map<std::string, ParamValue>& values) {
    try {
        configured(scene, values);
    } catch (const ParameterError& error) {
        return error.where();
    }
    return "";
}

class SofteningMaterial final : public LayerMaterial {
public:
    void configure(const Params&, const Scene&) override {}
    LayerProperties properties(double pressure, double temperature) const override {
        pressure_ = pressure;
        temperature_ = temperature;
        return {kLayerE, temperature > 350.0 ? 0.5 * kLayerYield : kLayerYield, kLayerNu, 0.0};
    }
    mutable double pressure_ = 0.0, temperature_ = 0.0;
};

}  // namespace

TEST_CASE("tribochemical: h_inst = F(delta), K = h_inst / l, h = K ds on a hand-made mask", "[wear.tribochemical]") {
    Scene scene = disk_scene(8, 4);
    const double p = 1.2e9;
    auto law = configured(scene, constants());
    TestContext context = loaded(scene, chord_pressure(p));
    context.sliding_increment_value = 0.09;  // m, 9 m in 100 increments
    context.sliding_distance_value = 0.09;
    context.begin_increment(0);
    law->run(context);

    const double delta = closed_form_indentation(p);
    CHECK(delta == Approx(kThickness * (1.2e9 - kLayerYield) * 2.6 / (3.0 * 40e9)).epsilon(1e-12));
    const double h_inst = paper_h_integral(delta);
    const double length = 2.5 * kDx;  // 10 cells in 4 runs
    const double k_wear = h_inst / length;
    CHECK(context.scalar("characteristic_length") == Approx(length).epsilon(1e-14));
    CHECK(context.scalar("contact_chords") == 4.0);
    CHECK(context.field("layer_indentation")(2, 0) == Approx(delta).epsilon(1e-12));
    CHECK(context.field("tribochemical_wear_rate")(2, 0) == Approx(k_wear).epsilon(1e-12));
    CHECK(context.field("tribochemical_specific_wear_rate")(2, 0) == Approx(k_wear / p).epsilon(1e-12));
    CHECK(context.field("tribochemical_specific_wear_rate")(0, 0) == 0.0);
    // the ball is stationary in the contact frame: its depth grows cell by cell, h = K ds (eq. 4-4)
    const Field& depth = context.field("wear_depth.ball");
    CHECK(depth(2, 0) == Approx(k_wear * 0.09).epsilon(1e-12));
    CHECK(depth(6, 3) == Approx(k_wear * 0.09).epsilon(1e-12));
    CHECK(depth(0, 0) == 0.0);
    CHECK(depth(3, 2) == 0.0);
    const double area = scene.grid.cell_area();
    CHECK(context.scalar("wear_rate") == Approx(10.0 * k_wear * area).epsilon(1e-12));
    CHECK(context.scalar("wear_volume") == Approx(10.0 * k_wear * area * 0.09).epsilon(1e-12));
    CHECK(context.scalar("wear_volume") == Approx(depth.sum() * area).epsilon(1e-12));
    const double load = 10.0 * p * area;
    CHECK(context.scalar("specific_wear_rate") ==
          Approx(context.scalar("wear_volume") / (load * 0.09)).epsilon(1e-12));  // Paper H eq. 10
    // the global k equals the local k where the pressure is uniform
    CHECK(context.scalar("specific_wear_rate") == Approx(k_wear / p).epsilon(1e-12));
    CHECK(context.scalar("mean_indentation") == Approx(delta).epsilon(1e-12));
    CHECK(context.scalar("max_indentation") == Approx(delta).epsilon(1e-12));
    CHECK(context.warnings.empty());
}

TEST_CASE("tribochemical: the literal form W_perc(delta) delta and the Paper G profile", "[wear.tribochemical]") {
    Scene scene = disk_scene(8, 4);
    const double p = 1.5e9;
    const double delta = closed_form_indentation(p);
    auto literal = configured(scene, [] {
        auto v = constants();
        v["form"] = std::string("literal");
        return v;
    }());
    TestContext context = loaded(scene, chord_pressure(p));
    literal->run(context);
    const double length = 2.5 * kDx;
    CHECK(context.field("tribochemical_wear_rate")(1, 1) ==
          Approx(paper_h_integral(delta) / kThickness * delta / length).epsilon(1e-12));

    // Paper G eq. 5 in nm: h W_perc = 1.75e-7 d^2 + 0.001 d, d in nm
    auto paper_g = configured(scene, [] {
        auto v = constants();
        v["profile"] = std::string("paper_g");
        return v;
    }());
    TestContext second = loaded(scene, chord_pressure(p));
    paper_g->run(second);
    const double d_nm = delta * 1e9;
    CHECK(second.field("tribochemical_wear_rate")(1, 1) ==
          Approx((1.75e-7 * d_nm * d_nm + 0.001 * d_nm) * 1e-9 / length).epsilon(1e-12));

    // a table profile: f linear from 0 to 0.35 over 70 nm, F(d) = 0.35 d^2 / (2 * 70 nm)
    auto table = configured(scene, [] {
        auto v = constants();
        v["profile"] = std::string("table");
        v["profile_depths"] = std::vector<double>{0.0, 35e-9, 70e-9};
        v["profile_fractions"] = std::vector<double>{0.0, 0.175, 0.35};
        return v;
    }());
    TestContext third = loaded(scene, chord_pressure(p));
    table->run(third);
    CHECK(third.field("tribochemical_wear_rate")(1, 1) ==
          Approx(0.35 * delta * delta / (2.0 * kThickness) / length).epsilon(1e-12));
}

TEST_CASE("tribochemical: a given characteristic length, the clamp delta <= h_balance, no wear below yield",
          "[wear.tribochemical]") {
    Scene scene = disk_scene(8, 4);
    Field pressure = chord_pressure(0.3e9);  // below sigma_y = 0.357 GPa: elastic
    pressure(6, 3) = 500e9;                  // far beyond: delta would exceed the layer
    auto law = configured(scene, [] {
        auto v = constants();
        v["characteristic_length"] = 10e-6;
        return v;
    }());
    TestContext context = loaded(scene, pressure);
    context.sliding_increment_value = 1.0;
    law->run(context);
    CHECK(closed_form_indentation(500e9) > kThickness);
    CHECK(context.field("layer_indentation")(6, 3) == kThickness);
    CHECK(context.field("layer_indentation")(2, 0) == 0.0);
    CHECK(context.scalar("characteristic_length") == 10e-6);
    CHECK(context.scalar("max_indentation") == kThickness);
    CHECK(context.scalar("mean_indentation") == Approx(kThickness / 10.0).epsilon(1e-12));  // area mean
    CHECK(context.field("wear_depth.ball")(6, 3) == Approx(paper_h_integral(kThickness) / 10e-6).epsilon(1e-12));
    CHECK(context.field("wear_depth.ball").sum() == Approx(paper_h_integral(kThickness) / 10e-6).epsilon(1e-12));
}

TEST_CASE("tribochemical: counted once inside a coupled group, accumulated over increments", "[wear.tribochemical]") {
    Scene scene = disk_scene(8, 4);
    auto law = configured(scene, constants());
    CHECK(law->io().accumulates == std::vector<std::string>{"wear_depth.ball"});
    TestContext context = loaded(scene, chord_pressure(1.2e9));
    context.sliding_increment_value = 0.01;
    context.sliding_distance_value = 0.01;
    context.begin_increment(0);
    law->run(context);
    const Field first = context.field("wear_depth.ball");
    const double volume = context.scalar("wear_volume");
    context.begin_coupling_iteration(1, law->io());  // the group runs it again: counted once
    law->run(context);
    CHECK((context.field("wear_depth.ball") - first).cwiseAbs().maxCoeff() == 0.0);
    CHECK(context.scalar("wear_volume") == volume);
    context.begin_increment(1);
    context.sliding_distance_value = 0.02;
    law->run(context);
    CHECK(context.field("wear_depth.ball")(2, 0) == Approx(2.0 * first(2, 0)).epsilon(1e-14));
    CHECK(context.scalar("wear_volume") == Approx(2.0 * volume).epsilon(1e-14));
    // the same pressure every increment: W / (F s) does not change with s
    CHECK(context.scalar("specific_wear_rate") == Approx(volume / (context.load_value * 0.01)).epsilon(1e-12));
    // at a constant load the load-weighted rate is the same
    CHECK(context.scalar("load_weighted_specific_wear_rate") ==
          Approx(context.scalar("specific_wear_rate")).epsilon(1e-12));
    CHECK(context.scalar("load_distance") == Approx(context.load_value * 0.02).epsilon(1e-14));
    // a third increment at twice the load (the same pressure field: the same wear per metre):
    // W / integral F ds = 3 W1 / (F 0.01 + F 0.01 + 2 F 0.01), while W / (F s) uses the last load
    context.begin_increment(2);
    context.sliding_distance_value = 0.03;
    const double load = context.load_value;
    context.load_value = 2.0 * load;
    law->run(context);
    CHECK(context.scalar("wear_volume") == Approx(3.0 * volume).epsilon(1e-14));
    CHECK(context.scalar("load_weighted_specific_wear_rate") ==
          Approx(3.0 * volume / (4.0 * load * 0.01)).epsilon(1e-12));
    CHECK(context.scalar("specific_wear_rate") == Approx(3.0 * volume / (2.0 * load * 0.03)).epsilon(1e-12));
}

TEST_CASE("tribochemical: a moving body takes the wear spread along its track (as wear.archard)",
          "[wear.tribochemical]") {
    Scene scene = disk_scene(8, 4, 0.005);  // the disk moves
    const double track = 2.0 * M_PI * 47e-3;
    auto law = configured(scene, [track] {
        auto v = constants("disk");
        v["track_length"] = track;
        v["split"] = 0.75;  // a quarter to the ball, cell by cell
        return v;
    }());
    TestContext context = loaded(scene, chord_pressure(1.2e9));
    context.sliding_increment_value = 0.09;
    law->run(context);
    const Field& rate = context.field("tribochemical_wear_rate");
    const Field& disk = context.field("wear_depth.disk");
    const Field& ball = context.field("wear_depth.ball");
    for (int j = 0; j < 4; ++j) {
        const double line = rate.col(j).sum() * kDx;  // sum_i K(x_i, y_j) dx
        for (int i = 0; i < 8; ++i) CHECK(disk(i, j) == Approx(0.75 * 0.09 * line / track).epsilon(1e-12));
    }
    CHECK(ball(2, 0) == Approx(0.25 * 0.09 * rate(2, 0)).epsilon(1e-12));
    // the volume is kept: the disk's share over its whole track plus the ball's
    const double area = scene.grid.cell_area();
    const double disk_volume = disk.sum() * area / scene.grid.length_x() * track;
    CHECK(disk_volume + ball.sum() * area == Approx(context.scalar("wear_volume")).epsilon(1e-12));
}

TEST_CASE("tribochemical: nothing in contact gives zero wear and k = 0, never NaN", "[wear.tribochemical]") {
    Scene scene = disk_scene(8, 4);
    auto law = configured(scene, constants());
    TestContext context = loaded(scene, Field::Zero(8, 4));
    context.sliding_increment_value = 0.09;
    context.sliding_distance_value = 0.09;
    law->run(context);
    for (const char* name : {"wear_volume", "wear_rate", "specific_wear_rate", "characteristic_length",
                             "mean_indentation", "max_indentation"})
        CHECK(context.scalar(name) == 0.0);
    CHECK(context.field("wear_depth.ball").cwiseAbs().maxCoeff() == 0.0);
    CHECK(context.field("tribochemical_specific_wear_rate").allFinite());
    REQUIRE(context.warnings.size() == 1);
    CHECK(context.warnings[0].find("no cell in contact") != std::string::npos);
}

TEST_CASE("tribochemical: the layer material at the local pressure and contact temperature", "[wear.tribochemical]") {
    Scene scene = disk_scene(8, 4);
    SofteningMaterial material;
    auto values = constants();
    values.erase("layer_youngs_modulus");
    values.erase("layer_yield_stress");
    auto law = configured(scene, values, &material);
    CHECK(law->io().optional_reads == std::vector<std::string>{"temperature.ball"});
    const double p = 1.2e9;
    TestContext context = loaded(scene, chord_pressure(p));
    law->run(context);
    CHECK(material.pressure_ == p);
    CHECK(material.temperature_ == 298.15);  // no temperature field: the bulk temperature
    const double cold = context.field("layer_indentation")(2, 0);
    CHECK(cold == Approx(closed_form_indentation(p)).epsilon(1e-12));
    context.fields["temperature.ball"] = Field::Constant(8, 4, 400.0);
    law->run(context);
    CHECK(material.temperature_ == 400.0);
    CHECK(context.field("layer_indentation")(2, 0) ==
          Approx((p - 0.5 * kLayerYield) / (3.0 * kLayerShear) * kThickness).epsilon(1e-12));
}

TEST_CASE("tribochemical: bad input names its key", "[wear.tribochemical]") {
    Scene scene = disk_scene(8, 4);
    auto with = [](std::map<std::string, ParamValue> extra) {
        auto v = constants();
        for (auto& [key, value] : extra) v[key] = value;
        return v;
    };
    // a table short of the layer thickness
    CHECK(key_of(scene, with({{"profile", std::string("table")},
                              {"profile_depths", std::vector<double>{0.0, 50e-9}},
                              {"profile_fractions", std::vector<double>{0.0, 0.2}}})) == "profile_depths");
    // a fraction outside [0, 1]
    CHECK(key_of(scene, with({{"profile", std::string("table")},
                              {"profile_depths", std::vector<double>{0.0, 70e-9}},
                              {"profile_fractions", std::vector<double>{0.0, 1.2}}})) == "profile_fractions");
    CHECK(key_of(scene, with({{"profile", std::string("table")},
                              {"profile_depths", std::vector<double>{0.0, 70e-9}},
                              {"profile_fractions", std::vector<double>{-0.1, 0.5}}})) == "profile_fractions");
    CHECK(key_of(scene, with({{"profile", std::string("table")}})) == "profile_depths");
    CHECK(key_of(scene, with({{"profile_depths", std::vector<double>{0.0, 70e-9}}})) == "profile_depths");
    // the sign-corrected Paper H fraction passes 1 at about 127 nm: a 150 nm layer is outside its data
    CHECK(key_of(scene, with({{"balance_thickness", 150e-9}})) == "profile");
    CHECK(key_of(scene, with({{"balance_thickness", 120e-9}})).empty());
    CHECK(key_of(scene, with({{"layer_youngs_modulus", 0.0}})) == "layer_youngs_modulus");
    CHECK(key_of(scene, with({{"body", std::string("pin")}})) == "body");
    CHECK(key_of(scene, with({{"track_length", 1e-6}})) == "track_length");

    auto law = configured(scene, constants());
    TestContext context = loaded(scene, chord_pressure(1e9));
    context.volumes["stress.xz"].depths = {1e-6};
    try {
        law->run(context);
        FAIL("a stress volume without a layer at depth 0 must be refused");
    } catch (const InputError& error) {
        CHECK(error.where() == "stress.xz");
    }
}

TEST_CASE("tribochemical: the thin-film stress form yields under pure pressure only at 1.75 sigma_y",
          "[wear.tribochemical]") {
    // thin film, sigma_zz = -p, sigma_xx = sigma_yy = -nu/(1 - nu) p: q = p (1 - 2 nu)/(1 - nu)
    Scene scene = disk_scene(8, 4);
    const double onset = kLayerYield * (1.0 - kLayerNu) / (1.0 - 2.0 * kLayerNu);
    CHECK(onset == Approx(1.75 * kLayerYield).epsilon(1e-12));
    auto film = configured(scene, [] {
        auto v = constants();
        v["stress_form"] = std::string("thin_film");
        return v;
    }());
    for (const double p : {0.99 * onset, 1.2 * onset}) {
        TestContext context = loaded(scene, chord_pressure(p));
        context.sliding_increment_value = 0.1;
        film->run(context);
        INFO("p / onset = " << p / onset);
        if (p < onset) {
            CHECK(context.scalar("max_indentation") == 0.0);
            CHECK(context.scalar("wear_volume") == 0.0);
        } else {
            // radial return from q = p (1 - 2 nu)/(1 - nu): d_eps_zz = -(q - sigma_y)/(3 G) (s_zz / q = -2/3)
            const double q = p * (1.0 - 2.0 * kLayerNu) / (1.0 - kLayerNu);
            CHECK(context.scalar("max_indentation") ==
                  Approx((q - kLayerYield) / (3.0 * kLayerShear) * kThickness).epsilon(1e-12));
        }
    }
    // the thesis form yields at p = sigma_y: the same pressure wears there
    auto thesis = configured(scene, constants());
    TestContext context = loaded(scene, chord_pressure(0.99 * onset));
    thesis->run(context);
    CHECK(context.scalar("max_indentation") == Approx(closed_form_indentation(0.99 * onset)).epsilon(1e-12));
}
