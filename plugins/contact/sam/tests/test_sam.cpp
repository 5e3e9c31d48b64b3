// contact.sam on small grids: Johnson's first-yield constants, elastic below yield, onset of
// plasticity at the Hertz first-yield load and depth, consistency of the converged state with the
// yield surface, state carried between increments, friction, depth-dependent yield, validity and
// convergence reporting. Heavier cases (100 and 500 x first yield, perfectly plastic sphere) are
// studies: workflows/validation/sam_sphere.json and `tribosim bench sam`.
#include <catch2/catch.hpp>

#include <cmath>
#include <numbers>

#include "tribosim/numerics/sam.hpp"
#include "tribosim/testing.hpp"

using namespace tribosim;

namespace {

constexpr double pi = std::numbers::pi;
constexpr double youngs = 210e9, nu = 0.3, radius = 0.5e-3;

// Johnson 1985 eq. 3.45: stresses on the axis of a Hertz point contact, per p0, at z / a = t.
double axis_von_mises(double t, double poisson) {
    const double sz = -1.0 / (1.0 + t * t);
    const double sr = -(1.0 + poisson) * (1.0 - t * std::atan(1.0 / t)) + 0.5 / (1.0 + t * t);
    return std::abs(sr - sz);
}

struct FirstYield {
    double ratio = 0.0;  // p0 / sigma_y at first yield
    double depth = 0.0;  // z / a of the maximum
};
FirstYield johnson_first_yield(double poisson) {
    FirstYield best;
    double max_vm = 0.0;
    for (int s = 1; s < 20000; ++s) {
        const double t = s * 1e-4;
        const double vm = axis_von_mises(t, poisson);
        if (vm > max_vm) {
            max_vm = vm;
            best.depth = t;
        }
    }
    best.ratio = 1.0 / max_vm;
    return best;
}

struct Case {
    double composite = youngs / (2.0 * (1.0 - nu * nu));  // two steel bodies
    double yield = numerics::SwiftHardening{}.yield_stress(0.0);
    double first_yield_p0 = johnson_first_yield(nu).ratio * yield;
    double first_yield_a = pi * first_yield_p0 * radius / (2.0 * composite);
    double first_yield_load = 2.0 / 3.0 * pi * first_yield_a * first_yield_a * first_yield_p0;
    double contact_radius(double load) const { return first_yield_a * std::cbrt(load / first_yield_load); }
    double hertz_p0(double load) const { return first_yield_p0 * std::cbrt(load / first_yield_load); }
};

struct Setup {
    testing::TestContext context;
    std::unique_ptr<ContactModel> node;
};

// a sphere on a flat of the same steel, grid over +-1.6 a(load_for_grid), zone 1.0 a deep
std::unique_ptr<Setup> make_setup(double load_for_grid, std::map<std::string, ParamValue> values, int n = 24,
                                  int layers = 12, const HardnessProfile* profile = nullptr) {
    const Case hertz;
    const double a = hertz.contact_radius(load_for_grid);
    const double spacing = 3.2 * a / n;
    Scene scene = testing::make_scene(n, n, spacing, Boundary::non_periodic, testing::steel(), testing::steel());
    auto setup = std::make_unique<Setup>(Setup{testing::TestContext(scene), testing::linked_plugin<ContactModel>()});
    values.emplace("max_depth", 1.0 * a);
    values.emplace("depth_points", static_cast<long long>(layers));
    Params params = testing::make_params(testing::linked_schema(), values);
    if (profile) params.set_node("hardness_profile", "profile", profile);
    setup->node->configure(params, scene);
    Field height(n, n);
    for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j) {
            const double x = scene.grid.x(i), y = scene.grid.y(j);
            height(i, j) = -(x * x + y * y) / (2.0 * radius);
        }
    setup->context.fields["height.upper"] = height;
    return setup;
}

double max_over(const VolumeField& v) {
    double m = 0.0;
    for (const auto& layer : v.layers) m = std::max(m, layer.maxCoeff());
    return m;
}

class LinearProfile final : public HardnessProfile {
public:
    LinearProfile(double surface, double bulk, double thickness)
        : surface_(surface),
          bulk_(bulk),
          thickness_(thickness) {}
    void configure(const Params&, const Scene&) override {}
    double hardness(double depth) const override { return 3.0 * yield_stress(depth); }
    double yield_stress(double depth) const override {
        queried_depths.push_back(depth);
        return depth >= thickness_ ? bulk_ : surface_ + (bulk_ - surface_) * depth / thickness_;
    }
    mutable std::vector<double> queried_depths;  // where the node sampled the profile

private:
    double surface_, bulk_, thickness_;
};

}  // namespace

TEST_CASE("Johnson's first yield of a Hertz point contact: p0 = 1.60 sigma_y at z = 0.48 a (nu = 0.3)") {
    const FirstYield first = johnson_first_yield(0.3);
    CHECK(first.ratio == Approx(1.60).margin(0.015));  // 1.613; Johnson rounds to 1.60
    CHECK(first.depth == Approx(0.48).margin(0.01));
    // F_c = pi^3 R^2 (1.60 sigma_y)^3 / (6 E*^2) (Johnson 1985, sec. 6.2); the thesis eq. 3-10 as
    // printed, (pi sigma_y)^3 (3 R / E*)^2, is 9 * 6 / 1.60^3 = 13.2 times larger.
    const Case hertz;
    const double thesis = std::pow(pi * hertz.yield, 3) * std::pow(3.0 * radius / hertz.composite, 2);
    CHECK(thesis / hertz.first_yield_load == Approx(54.0 / std::pow(first.ratio, 3)).epsilon(1e-9));
    CHECK(hertz.first_yield_load == Approx(3.81).margin(0.01));  // N, AISI 52100 sphere, Swift yield 2107 MPa
}

TEST_CASE("contact.sam: elastic below first yield, no plasticity loop") {
    const Case hertz;
    const double load = 0.9 * hertz.first_yield_load;
    auto setup = make_setup(load, {});
    setup->context.load_value = load;
    setup->node->run(setup->context);
    const auto& c = setup->context;
    CHECK(c.scalar("plastic_iterations") == 0);
    CHECK(c.scalar("max_equivalent_plastic_strain") == 0.0);
    CHECK(c.scalar("residual_depth") == 0.0);
    CHECK(c.scalar("load") == Approx(load).epsilon(1e-8));
    CHECK(c.scalar("max_pressure") == Approx(hertz.hertz_p0(load)).epsilon(0.02));
    // discrete maximum von Mises at the cell centres, per yield stress, scales as F^(1/3)
    CHECK(c.scalar("elastic_yield_ratio") == Approx(std::cbrt(0.9)).epsilon(0.03));
    CHECK(c.converged);
    CHECK(max_over(c.volume("plastic_strain.zz")) == 0.0);
}

TEST_CASE("contact.sam: plasticity starts at the first-yield load, at 0.48 a") {
    const Case hertz;
    for (double factor : {0.97, 1.05}) {
        const double load = factor * hertz.first_yield_load;
        auto setup = make_setup(load, {});
        setup->context.load_value = load;
        setup->node->run(setup->context);
        const auto& c = setup->context;
        INFO("load / F_c = " << factor);
        if (factor < 1.0) {
            CHECK(c.scalar("plastic_iterations") == 0);
        } else {
            CHECK(c.scalar("plastic_iterations") > 0);
            CHECK(c.scalar("max_equivalent_plastic_strain") > 0.0);
            const double a = hertz.contact_radius(load);
            CHECK(c.scalar("depth_max_equivalent_plastic_strain") == Approx(0.48 * a).margin(a / 12.0));
        }
    }
}

TEST_CASE("contact.sam: the converged state lies on the yield surface where it yielded") {
    const Case hertz;
    const double load = 4.0 * hertz.first_yield_load;
    const bool nested = GENERATE(false, true);
    INFO("nested loops " << nested);
    auto setup = make_setup(load, {{"yield_tolerance", 1e-3}, {"nested_loops", nested}});
    setup->context.load_value = load;
    setup->node->run(setup->context);
    const auto& c = setup->context;
    // the solver's yield surface: the Swift law scaled to the layer's initial yield stress B C^n
    const numerics::SwiftHardening swift;
    const auto yield_stress = [&](double strain) {
        return swift.yield_stress(0.0) * swift.yield_stress(strain) /
               (swift.strength * std::pow(swift.offset, swift.exponent));
    };
    const VolumeField& eq = c.volume("equivalent_plastic_strain");
    const VolumeField& vm = c.volume("von_mises");
    double worst_outside = 0.0, worst_plastic = 0.0, trace = 0.0, magnitude = 0.0;
    for (int k = 0; k < eq.nz(); ++k)
        for (int i = 0; i < 24; ++i)
            for (int j = 0; j < 24; ++j) {
                const double yield = yield_stress(eq.layers[k](i, j));
                worst_outside = std::max(worst_outside, vm.layers[k](i, j) / yield - 1.0);
                if (eq.layers[k](i, j) > 0.0)
                    worst_plastic = std::max(worst_plastic, std::abs(vm.layers[k](i, j) / yield - 1.0));
                trace += c.volume("plastic_strain.xx").layers[k](i, j) + c.volume("plastic_strain.yy").layers[k](i, j) +
                         c.volume("plastic_strain.zz").layers[k](i, j);
                magnitude += eq.layers[k](i, j);
            }
    CHECK(worst_outside <= 1e-3 + 1e-12);
    // cells that yielded in this step end on the surface (within the loop's tolerance, up to
    // slight elastic unloading by their neighbours)
    // (the nested loops restart each plasticity loop from the step's state and end closer to it;
    // the interleaved loop accumulates strain while the pressure settles)
    CHECK(worst_plastic < (nested ? 0.03 : 0.05));
    CHECK(std::abs(trace) < 1e-9 * magnitude + 1e-15);  // plastic flow is isochoric
    CHECK(magnitude > 0.0);
    // a permanent dent, deepest at the centre, both bodies alike = twice the flat's
    CHECK(c.scalar("residual_depth") > 0.0);
    const Field& dent = c.field("plastic_displacement");
    CHECK(dent(12, 12) == Approx(dent.maxCoeff()).epsilon(0.05));
    CHECK(dent.allFinite());
    CHECK(c.field("pressure").minCoeff() >= 0.0);
}

TEST_CASE("contact.sam: plastic strain is carried between increments") {
    const Case hertz;
    const double f1 = 2.0 * hertz.first_yield_load, f2 = 4.0 * hertz.first_yield_load;
    auto incremental = make_setup(f2, {});
    incremental->context.load_value = f1;
    incremental->node->run(incremental->context);
    const double first = incremental->context.scalar("max_equivalent_plastic_strain");
    incremental->context.increment_value = 1;
    incremental->context.load_value = f2;
    incremental->node->run(incremental->context);
    // a second pass of the same increment (coupling iteration) restarts from the same state
    const double second = incremental->context.scalar("max_equivalent_plastic_strain");
    incremental->node->run(incremental->context);
    CHECK(incremental->context.scalar("max_equivalent_plastic_strain") == Approx(second).epsilon(1e-10));
    CHECK(second > first);

    auto stepped = make_setup(f2, {{"load_steps", 2LL}});
    stepped->context.load_value = f2;
    stepped->node->run(stepped->context);
    CHECK(stepped->context.scalar("max_equivalent_plastic_strain") == Approx(second).epsilon(1e-3));
    CHECK(stepped->context.scalar("residual_depth") ==
          Approx(incremental->context.scalar("residual_depth")).epsilon(1e-3));
}

TEST_CASE("contact.sam: friction moves the plastic zone towards the surface") {
    const Case hertz;
    const double load = 3.0 * hertz.first_yield_load;
    double depth[2];
    int index = 0;
    for (double mu : {0.0, 0.4}) {
        auto setup = make_setup(load, {{"friction", mu}});
        setup->context.load_value = load;
        setup->node->run(setup->context);
        depth[index++] = setup->context.scalar("depth_max_equivalent_plastic_strain");
        CHECK(setup->context.field("shear_traction").maxCoeff() ==
              Approx(mu * setup->context.field("pressure").maxCoeff()));
    }
    const double a = hertz.contact_radius(load);
    CHECK(depth[0] > 0.35 * a);
    CHECK(depth[1] < 0.2 * a);  // at mu = 0.4 the von Mises maximum is at the surface (Johnson fig. 7.?)
}

TEST_CASE("contact.sam: a depth-dependent yield stress from a hardness profile node") {
    const Case hertz;
    const double load = 2.0 * hertz.first_yield_load;
    const double a = hertz.contact_radius(load);
    // soft layer at the surface (0.4 sigma_y) over the Swift bulk yield, 0.3 a thick
    const LinearProfile soft(0.4 * hertz.yield, hertz.yield, 0.3 * a);
    auto setup = make_setup(load, {}, 24, 12, &soft);
    setup->context.load_value = load;
    setup->node->run(setup->context);
    // the initial yield stress of each layer is the profile at the layer's centre (k + 1/2) a / 12
    REQUIRE(soft.queried_depths.size() >= 12);
    CHECK(soft.queried_depths[0] == Approx(a / 24.0));
    CHECK(soft.queried_depths[11] == Approx(11.5 * a / 12.0));
    CHECK(soft.yield_stress(soft.queried_depths[11]) == Approx(hertz.yield));
    CHECK(setup->context.scalar("depth_max_equivalent_plastic_strain") < 0.3 * a);
    // and yield_stress together with a profile is rejected
    auto node = testing::linked_plugin<ContactModel>();
    Params params = testing::make_params(testing::linked_schema(), {{"max_depth", a}, {"yield_stress", 1e9}});
    params.set_node("hardness_profile", "profile", &soft);
    CHECK_THROWS_AS(node->configure(params, setup->context.scene()), ParameterError);
}

TEST_CASE("contact.sam: beyond the validity limit and non-convergence are reported, never NaN") {
    const Case hertz;
    const double load = 3.0 * hertz.first_yield_load;
    {
        auto setup = make_setup(load, {{"validity_limit", 1e-3}});
        setup->context.load_value = load;
        CHECK_THROWS_AS(setup->node->run(setup->context), ConvergenceError);
        CHECK_FALSE(setup->context.converged);
    }
    {
        // allowed: continues up to 10 x the limit, with a warning
        auto setup = make_setup(load, {{"validity_limit", 1e-3}, {"allow_beyond_validity", true}});
        setup->context.load_value = load;
        setup->node->run(setup->context);
        bool warned = false;
        for (const auto& w : setup->context.warnings) warned = warned || w.find("validity limit") != std::string::npos;
        CHECK(warned);
        CHECK(setup->context.converged);
    }
    {
        auto setup = make_setup(load, {{"max_plastic_iterations", 1LL}});
        setup->context.load_value = load;
        try {
            setup->node->run(setup->context);
            FAIL("expected a ConvergenceError");
        } catch (const ConvergenceError& error) {
            CHECK(std::isfinite(error.residual()));
            CHECK(error.residual() > 1e-3);
            CHECK(std::string(error.what()).find("plasticity loop") != std::string::npos);
        }
        CHECK_FALSE(setup->context.converged);
    }
}
