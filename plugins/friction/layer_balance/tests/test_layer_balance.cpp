// Requirements (README: friction.layer_balance): the strain limit of eq. 3-16 with the growth time
// of eq. 3-11 (the Ch. 4.1 example: 2.04 %), the switch of eq. 3-17 on the layer's plastic strain
// (below yield, yielded but within the limit, beyond the limit, out of contact), the load-weighted
// mean friction, both stress forms on closed-form pure-pressure cases and at a Hertz centre, the
// traction on the layer, the layer material node, both modes' io and bad input.
#include <catch2/catch.hpp>

#include <cmath>

#include "tribosim/testing.hpp"

using namespace tribosim;
using namespace tribosim::testing;

namespace {

constexpr double kBath = 373.15;                                       // K, 100 degC
constexpr double kRate = 3.644e-9;                                     // m/s^0.5, Table 4-2 at 100 degC
constexpr double kTrack = 314.15e-3;                                   // m, Ch. 4.1 (100 mm track diameter)
constexpr double kContact = 300e-6;                                    // m, Ch. 4.1 apparent contact length
constexpr double kThickness = 100e-9;                                  // m, h_balance (Table 3-1)
constexpr double kLayerE = 80e9, kLayerNu = 0.3, kLayerYield = 0.7e9;  // Table 3-1, Ch. 4.1
const double kLayerShear = kLayerE / (2.0 * (1.0 + kLayerNu));

// X = K sqrt(t), recording the temperature it was asked at.
class ParabolicGrowth final : public GrowthModel {
public:
    void configure(const Params&, const Scene&) override {}
    double thickness(double time, double temperature) const override {
        temperature_ = temperature;
        return kRate * std::sqrt(time);
    }
    double time_to_grow(double thickness, double temperature) const override {
        temperature_ = temperature;
        return (thickness / kRate) * (thickness / kRate);
    }
    mutable double temperature_ = 0.0;
};

// Constant properties, with the yield stress halved above 400 K; records the last query.
class TestMaterial final : public LayerMaterial {
public:
    void configure(const Params&, const Scene&) override {}
    LayerProperties properties(double pressure, double temperature) const override {
        pressure_ = pressure;
        temperature_ = temperature;
        return {kLayerE, temperature > 400.0 ? 0.5 * kLayerYield : kLayerYield, kLayerNu, 0.0};
    }
    mutable double pressure_ = 0.0, temperature_ = 0.0;
};

Scene sliding_scene(int nx, int ny, double spacing = 1e-6) {
    Scene scene = make_scene(nx, ny, spacing, Boundary::non_periodic, steel(), steel());
    scene.bodies[0].speed = 1.0;  // |V1 - V2| = 1 m/s
    scene.bodies[0].bulk_temperature = kBath;
    scene.bodies[1].bulk_temperature = kBath;
    return scene;
}

std::map<std::string, ParamValue> constants() {
    return {{"body", std::string("lower")},
            {"balance_thickness", kThickness},
            {"track_length", kTrack},
            {"apparent_contact_length", kContact},
            {"layer_youngs_modulus", kLayerE},
            {"layer_poisson_ratio", kLayerNu},
            {"layer_yield_stress", kLayerYield},
            {"layer_friction", 0.0}};
}

std::unique_ptr<FrictionLaw> configured(const Scene& scene, std::map<std::string, ParamValue> values,
                                        const GrowthModel& growth, const LayerMaterial* material = nullptr) {
    auto law = linked_plugin<FrictionLaw>();
    Params params = make_params(linked_schema(), values);
    params.set_node("growth", "growth", &growth);
    if (material != nullptr) params.set_node("layer_material", "material", material);
    law->configure(params, scene);
    return law;
}

// A context with the given pressure, mask 1 where p > 0, and a bulk surface stress (one layer at
// depth 0) that is zero unless set: the pure-pressure closed forms.
TestContext loaded(const Scene& scene, const Field& pressure, double depth = 0.0) {
    TestContext context(scene);
    context.fields["pressure"] = pressure;
    context.fields["contact_mask"] = (pressure > 0.0).cast<double>();
    for (const char* name : {"stress.xx", "stress.yy", "stress.zz", "stress.xy", "stress.xz", "stress.yz"}) {
        VolumeField volume;
        volume.depths = {depth};
        volume.layers = {Field::Zero(pressure.rows(), pressure.cols())};
        context.volumes[name] = volume;
    }
    return context;
}

// eps_pl_zz for a trial state sigma_xx = sigma_yy, sigma_zz, no shear: -(q - sigma_y) / (3 G_l).
double axisymmetric_strain(double von_mises, double yield) {
    return von_mises > yield ? -(von_mises - yield) / (3.0 * kLayerShear) : 0.0;
}

}  // namespace

TEST_CASE("layer balance: the Ch. 4.1 strain limit (eqs 3-11, 3-16)", "[friction.layer_balance]") {
    Scene scene = sliding_scene(3, 1);
    ParabolicGrowth growth;
    auto law = configured(scene, constants(), growth);
    TestContext context = loaded(scene, Field::Zero(3, 1));
    law->run(context);
    const double t_gr = (kTrack - kContact) / 1.0;
    CHECK(t_gr == Approx(0.31385).epsilon(1e-12));
    CHECK(context.scalar("growth_time") == Approx(t_gr).epsilon(1e-12));
    CHECK(context.scalar("growth_time") == Approx(0.3139).epsilon(2e-4));  // thesis l.513
    // X = 2.04 nm per cycle, eps_zz,max = 2.04 % (thesis l.513-515, Paper F l.2669)
    CHECK(context.scalar("strain_limit") == Approx(kRate * std::sqrt(t_gr) / kThickness).epsilon(1e-12));
    CHECK(context.scalar("strain_limit") == Approx(0.0204).epsilon(1e-3));
    CHECK(growth.temperature_ == kBath);  // the bulk temperature of the body (bath_temperature 0)
    CHECK(context.scalar("contact_length") == kContact);

    // Regrowth on the balanced layer instead: h - sqrt(h^2 - K^2 t_gr) (about 100x smaller).
    auto on_layer = configured(
        scene,
        [] {
            auto v = constants();
            v["growth_allowance"] = std::string("on_layer");
            return v;
        }(),
        growth);
    TestContext second = loaded(scene, Field::Zero(3, 1));
    on_layer->run(second);
    const double grown = kRate * kRate * t_gr;
    const double allowance = kThickness - std::sqrt(kThickness * kThickness - grown);
    CHECK(second.scalar("strain_limit") == Approx(allowance / kThickness).epsilon(1e-9));
    CHECK(second.scalar("strain_limit") == Approx(2.08e-4).epsilon(2e-3));

    // An explicit bath temperature reaches the growth law.
    auto hot = configured(
        scene,
        [] {
            auto v = constants();
            v["bath_temperature"] = 423.15;
            return v;
        }(),
        growth);
    TestContext third = loaded(scene, Field::Zero(3, 1));
    hot->run(third);
    CHECK(growth.temperature_ == 423.15);
}

TEST_CASE("layer balance: the apparent contact length from the contact mask", "[friction.layer_balance]") {
    const double dx = 2e-6;
    Scene scene = sliding_scene(8, 3, dx);
    ParabolicGrowth growth;
    auto values = constants();
    values["apparent_contact_length"] = 0.0;
    auto law = configured(scene, values, growth);
    Field pressure = Field::Zero(8, 3);
    pressure(2, 0) = 1e8;  // rows 2 ... 4 in contact: 3 dx along x
    pressure(3, 2) = 1e8;
    pressure(4, 1) = 1e8;
    TestContext context = loaded(scene, pressure);
    law->run(context);
    CHECK(context.scalar("contact_length") == Approx(3.0 * dx).epsilon(1e-15));
    CHECK(context.scalar("growth_time") == Approx(kTrack - 3.0 * dx).epsilon(1e-12));
}

TEST_CASE("layer balance: mu_low below yield and within the limit, mu_high beyond it", "[friction.layer_balance]") {
    Scene scene = sliding_scene(5, 1);
    ParabolicGrowth growth;
    auto law = configured(scene, constants(), growth);
    Field pressure(5, 1);
    // out of contact, below yield, just above yield, yielded within the limit, beyond the limit
    pressure << 0.0, 0.6e9, 0.7e9 * (1.0 + 1e-9), 1.5e9, 3.0e9;
    TestContext context = loaded(scene, pressure);
    law->run(context);
    const Field& strain = context.field("layer_plastic_strain_zz");
    const Field& mu = context.field("friction_coefficient");
    const double limit = context.scalar("strain_limit");
    // thesis form with zero bulk strain: sigma_zz = -p alone, q = p, yield at p = sigma_y
    for (int i = 0; i < 5; ++i) CHECK(strain(i) == Approx(axisymmetric_strain(pressure(i), kLayerYield)).margin(1e-15));
    CHECK(strain(0) == 0.0);
    CHECK(strain(1) == 0.0);
    CHECK(strain(2) < 0.0);
    CHECK(std::abs(strain(3)) < limit);
    CHECK(std::abs(strain(4)) > limit);
    CHECK(mu(0) == 0.1);  // out of contact
    CHECK(mu(1) == 0.1);
    CHECK(mu(2) == 0.1);
    CHECK(mu(3) == 0.1);
    CHECK(mu(4) == 0.4);
    // the worn-through cells, for a running-in wear law
    const Field& failed = context.field("layer_failed");
    for (int i = 0; i < 4; ++i) CHECK(failed(i) == 0.0);
    CHECK(failed(4) == 1.0);
    const double mean = (0.1 * (0.6e9 + 0.7e9 * (1.0 + 1e-9) + 1.5e9) + 0.4 * 3.0e9) / pressure.sum();
    CHECK(context.scalar("mean_friction") == Approx(mean).epsilon(1e-14));
    CHECK(context.scalar("switched_fraction") == Approx(0.25).epsilon(1e-15));  // 1 of 4 contact cells
    CHECK(context.scalar("max_layer_indentation") == Approx(-strain(4) * kThickness).epsilon(1e-14));
}

TEST_CASE("layer balance: the thin-film form yields at sigma_y (1 - nu)/(1 - 2 nu)", "[friction.layer_balance]") {
    Scene scene = sliding_scene(2, 1);
    ParabolicGrowth growth;
    auto values = constants();
    values["form"] = std::string("thin_film");
    auto law = configured(scene, values, growth);
    const double onset = kLayerYield * (1.0 - kLayerNu) / (1.0 - 2.0 * kLayerNu);  // 1.225 GPa
    Field pressure(2, 1);
    pressure << onset * (1.0 - 1e-6), onset * 1.5;
    TestContext context = loaded(scene, pressure);
    law->run(context);
    const Field& strain = context.field("layer_plastic_strain_zz");
    CHECK(strain(0) == 0.0);
    // sigma_xx = sigma_yy = -nu/(1 - nu) p, sigma_zz = -p: q = p (1 - 2 nu)/(1 - nu)
    const double q = pressure(1) * (1.0 - 2.0 * kLayerNu) / (1.0 - kLayerNu);
    CHECK(strain(1) == Approx(axisymmetric_strain(q, kLayerYield)).epsilon(1e-12));

    // the thesis form yields at p = sigma_y: both cells
    auto thesis = configured(scene, constants(), growth);
    TestContext second = loaded(scene, pressure);
    thesis->run(second);
    CHECK(second.field("layer_plastic_strain_zz")(0) < 0.0);
    CHECK(second.field("layer_plastic_strain_zz")(1) ==
          Approx(axisymmetric_strain(pressure(1), kLayerYield)).epsilon(1e-12));
}

TEST_CASE("layer balance: the Hertz centre in both forms (README derivation)", "[friction.layer_balance]") {
    Scene scene = sliding_scene(1, 1);
    ParabolicGrowth growth;
    const double p0 = 1.370879e9, nu = 0.3, bulk_e = 210e9, mu_layer = 0.1;
    TestContext context = loaded(scene, Field::Constant(1, 1, p0));
    context.volumes["stress.xx"].layers[0](0, 0) = -(1.0 + 2.0 * nu) / 2.0 * p0;  // Johnson eq. 3.41 at r = 0
    context.volumes["stress.yy"].layers[0](0, 0) = -(1.0 + 2.0 * nu) / 2.0 * p0;
    context.volumes["stress.zz"].layers[0](0, 0) = -p0;
    const double eps = -(1.0 - 2.0 * nu) * (1.0 + nu) / (2.0 * bulk_e) * p0;  // bulk in-plane strain
    const double two_g = 2.0 * kLayerShear;
    const double lambda = kLayerNu * kLayerE / ((1.0 + kLayerNu) * (1.0 - 2.0 * kLayerNu));
    auto values = constants();
    values["layer_friction"] = mu_layer;
    {
        auto law = configured(scene, values, growth);
        law->run(context);
        const double d = p0 + two_g * eps;  // sigma_xx - sigma_zz of the layer
        const double q = std::sqrt(d * d + 3.0 * mu_layer * mu_layer * p0 * p0);
        CHECK(q == Approx(1.2885e9).epsilon(1e-4));
        const double expected = -(q - kLayerYield) / (3.0 * kLayerShear) * d / q;
        CHECK(context.field("layer_plastic_strain_zz")(0, 0) == Approx(expected).epsilon(1e-12));
        CHECK(expected == Approx(-6.2662e-3).epsilon(1e-4));
        CHECK(context.scalar("max_layer_indentation") == Approx(-expected * kThickness).epsilon(1e-12));
    }
    {
        values["form"] = std::string("thin_film");
        auto law = configured(scene, values, growth);
        law->run(context);
        const double r = lambda / (lambda + two_g);
        const double d = p0 * (1.0 - r) + two_g * eps * (1.0 + 2.0 * r);
        const double q = std::sqrt(d * d + 3.0 * mu_layer * mu_layer * p0 * p0);
        CHECK(q < kLayerYield);  // 0.635 GPa: elastic
        CHECK(context.field("layer_plastic_strain_zz")(0, 0) == 0.0);
        CHECK(context.scalar("max_layer_indentation") == 0.0);
    }
}

TEST_CASE("layer balance: the traction on the layer", "[friction.layer_balance]") {
    Scene scene = sliding_scene(1, 1);
    ParabolicGrowth growth;
    const double p = 0.65e9;  // below yield under pressure alone
    auto values = constants();
    auto frictionless = configured(scene, values, growth);
    TestContext context = loaded(scene, Field::Constant(1, 1, p));
    frictionless->run(context);
    CHECK(context.field("layer_plastic_strain_zz")(0, 0) == 0.0);
    values["layer_friction"] = 0.3;  // q = p sqrt(1 + 3 mu^2) = 0.733 GPa > sigma_y
    auto rubbing = configured(scene, values, growth);
    rubbing->run(context);
    const double q = p * std::sqrt(1.0 + 3.0 * 0.09);
    CHECK(context.field("layer_plastic_strain_zz")(0, 0) ==
          Approx(-(q - kLayerYield) / (3.0 * kLayerShear) * p / q).epsilon(1e-12));
}

TEST_CASE("layer balance: a layer material node at the local temperature", "[friction.layer_balance]") {
    Scene scene = sliding_scene(2, 1);
    ParabolicGrowth growth;
    TestMaterial material;
    auto values = constants();
    values.erase("layer_youngs_modulus");
    values.erase("layer_yield_stress");
    auto law = configured(scene, values, growth, &material);
    CHECK(law->io().optional_reads == std::vector<std::string>{"temperature.lower"});
    Field pressure = Field::Constant(2, 1, 0.5e9);
    TestContext context = loaded(scene, pressure);
    law->run(context);  // no temperature field: the bath temperature
    CHECK(material.temperature_ == kBath);
    CHECK(material.pressure_ == 0.5e9);
    CHECK(context.field("layer_plastic_strain_zz").maxCoeff() == 0.0);
    Field temperature(2, 1);
    temperature << 350.0, 450.0;  // the second cell's yield stress halves: 0.35 GPa < p
    context.fields["temperature.lower"] = temperature;
    law->run(context);
    CHECK(context.field("layer_plastic_strain_zz")(0) == 0.0);
    CHECK(context.field("layer_plastic_strain_zz")(1) ==
          Approx(axisymmetric_strain(0.5e9, 0.5 * kLayerYield)).epsilon(1e-12));

    // the node and the constants together are refused
    values["layer_yield_stress"] = 1e9;
    try {
        configured(scene, values, growth, &material);
        FAIL("accepted both a layer_material node and layer_yield_stress");
    } catch (const ParameterError& error) {
        CHECK(error.where() == "layer_yield_stress");
    }
}

TEST_CASE("layer balance: mu_low before the contact and the stress exist; io of both modes",
          "[friction.layer_balance]") {
    Scene scene = sliding_scene(3, 2);
    ParabolicGrowth growth;
    auto law = configured(scene, constants(), growth);
    const NodeIo io = law->io();
    CHECK(std::count(io.reads.begin(), io.reads.end(), "pressure") == 1);
    CHECK(std::count(io.reads.begin(), io.reads.end(), "stress.yz") == 1);
    CHECK(io.lagged_reads.empty());
    CHECK(io.writes == std::vector<std::string>{"friction_coefficient", "layer_plastic_strain_zz", "layer_failed"});
    TestContext context(scene);
    law->run(context);
    CHECK(context.field("friction_coefficient").minCoeff() == 0.1);
    CHECK(context.field("friction_coefficient").maxCoeff() == 0.1);
    CHECK(context.field("layer_plastic_strain_zz").abs().maxCoeff() == 0.0);
    CHECK(context.field("layer_failed").abs().maxCoeff() == 0.0);
    CHECK(context.scalar("mean_friction") == 0.1);
    // a given contact length: the strain limit is known before the contact runs
    CHECK(context.scalar("strain_limit") == Approx(kRate * std::sqrt(kTrack - kContact) / kThickness));

    auto values = constants();
    values["mode"] = std::string("lagged");
    auto lagged = configured(scene, values, growth);
    const NodeIo lagged_io = lagged->io();
    CHECK(lagged_io.reads.empty());
    CHECK(lagged_io.optional_reads.empty());
    CHECK(std::count(lagged_io.lagged_reads.begin(), lagged_io.lagged_reads.end(), "contact_mask") == 1);
    CHECK(std::count(lagged_io.lagged_reads.begin(), lagged_io.lagged_reads.end(), "temperature.lower") == 1);
}

TEST_CASE("layer balance: bad input names the key", "[friction.layer_balance]") {
    Scene scene = sliding_scene(3, 1);
    ParabolicGrowth growth;
    auto where = [&](std::map<std::string, ParamValue> values, const Scene& s) -> std::string {
        try {
            configured(s, values, growth);
        } catch (const InputError& error) {
            return error.where();
        }
        return "accepted";
    };
    auto with = [](const std::string& key, ParamValue value) {
        auto v = constants();
        v[key] = value;
        return v;
    };
    CHECK(where(with("track_length", 200e-6), scene) == "track_length");  // shorter than the contact
    CHECK(where(with("mu_high", 0.05), scene) == "mu_high");
    CHECK(where(with("body", std::string("nobody")), scene) == "body");
    CHECK(where(with("layer_youngs_modulus", 0.0), scene) == "layer_youngs_modulus");
    CHECK(where(with("layer_yield_stress", 0.0), scene) == "layer_yield_stress");
    CHECK(where(with("layer_poisson_ratio", 0.5), scene) == "layer_poisson_ratio");
    Scene still = scene;
    still.bodies[0].speed = 0.0;
    CHECK(where(constants(), still) == "scene.bodies.lower.speed");

    // a contact (from the mask) longer than the track: refused when it is measured
    Scene wide = sliding_scene(4, 1, 0.1);
    auto values = constants();
    values["apparent_contact_length"] = 0.0;
    values["track_length"] = 0.25;
    auto law = configured(wide, values, growth);
    TestContext context = loaded(wide, Field::Constant(4, 1, 1e6));
    try {
        law->run(context);
        FAIL("accepted a 0.4 m contact on a 0.25 m track");
    } catch (const ParameterError& error) {
        CHECK(error.where() == "track_length");
    }

    // a stress volume without a layer at depth 0
    auto surface = configured(scene, constants(), growth);
    TestContext deep = loaded(scene, Field::Constant(3, 1, 1e8), 1e-6);
    try {
        surface->run(deep);
        FAIL("accepted stress without a depth-0 layer");
    } catch (const InputError& error) {
        CHECK(error.where() == "stress.xx");
    }
}
