// contact.sam on small grids: Johnson's first-yield constants, elastic below yield, onset of
// plasticity at the Hertz first-yield load and depth, consistency of the converged state with the
// yield surface, state carried between increments, friction, depth-dependent yield, validity and
// convergence reporting. Heavier cases (100 and 500 x first yield, perfectly plastic sphere) are
// studies: workflows/validation/sam_sphere.json and `tribosim bench sam`.
#include <catch2/catch.hpp>

#include <algorithm>
#include <array>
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

namespace {

// relative max-norm difference of two volume fields
double volume_difference(const VolumeField& a, const VolumeField& b) {
    double difference = 0.0, scale = 0.0;
    for (int k = 0; k < a.nz(); ++k) {
        difference = std::max(difference, (a.layers[k] - b.layers[k]).abs().maxCoeff());
        scale = std::max(scale, a.layers[k].abs().maxCoeff());
    }
    return scale > 0.0 ? difference / scale : difference;
}

void run_increment(Setup& setup, int increment, double load) {
    setup.context.increment_value = increment;
    setup.context.load_value = load;
    setup.node->run(setup.context);
}

}  // namespace

TEST_CASE("contact.sam: wear is read from the previous increment, no graph cycle with a wear law") {
    auto setup = make_setup(1.0, {});
    const NodeIo io = setup->node->io();
    for (const char* name :
         {"wear_depth.upper", "wear_depth.lower", "adhesive_wear_depth.upper", "adhesive_wear_depth.lower"}) {
        INFO(name);
        CHECK(std::find(io.lagged_reads.begin(), io.lagged_reads.end(), name) != io.lagged_reads.end());
        CHECK(std::find(io.optional_reads.begin(), io.optional_reads.end(), name) == io.optional_reads.end());
        CHECK(std::find(io.reads.begin(), io.reads.end(), name) == io.reads.end());
    }
    for (const char* name : {"stress.xx", "stress.zz", "stress.xz", "equivalent_plastic_strain"})
        CHECK(std::find(io.writes.begin(), io.writes.end(), name) != io.writes.end());
}

TEST_CASE("contact.sam: a load cycle below the shakedown limit repeats the first loading (sphere)") {
    // up to 3 F_c, down to zero, up again: the second loading is elastic (Johnson 1985 ch. 9:
    // a sphere shakes down below about 2 x the first-yield pressure p0), so pressure and plastic
    // strain equal those of the first loading, and a permanent dent stays after unloading
    const Case hertz;
    const double peak = 3.0 * hertz.first_yield_load;
    auto setup = make_setup(peak, {});
    run_increment(*setup, 0, 0.5 * peak);
    run_increment(*setup, 1, peak);
    const auto& c = setup->context;
    const Field first_pressure = c.field("pressure");
    const VolumeField first_strain = c.volume("equivalent_plastic_strain");
    const VolumeField first_strain_xz = c.volume("plastic_strain.xz");
    const Field first_dent = c.field("plastic_displacement");
    REQUIRE(c.scalar("max_equivalent_plastic_strain") > 0.0);

    run_increment(*setup, 2, 0.5 * peak);
    run_increment(*setup, 3, 0.0);
    CHECK(c.converged);
    CHECK(c.scalar("load") == Approx(0.0).margin(1e-12));
    CHECK(c.field("pressure").maxCoeff() == 0.0);
    // unloading is elastic: no new plastic strain, the dent is the one at the peak
    CHECK(volume_difference(c.volume("equivalent_plastic_strain"), first_strain) < 1e-3);
    const Field& dent = c.field("plastic_displacement");
    CHECK(dent.maxCoeff() > 0.0);
    CHECK(dent.maxCoeff() == Approx(first_dent.maxCoeff()).epsilon(1e-3));
    CHECK(dent(12, 12) == Approx(dent.maxCoeff()).epsilon(0.05));  // deepest at the centre
    // the unloaded surfaces touch where separation + dent is smallest; the gap is the rest
    const Field& height = c.field("height.upper");
    const Field separated = (height.maxCoeff() - height) + dent;
    CHECK((c.field("gap") - (separated - separated.minCoeff())).abs().maxCoeff() < 1e-15);

    run_increment(*setup, 4, 0.5 * peak);
    run_increment(*setup, 5, peak);
    CHECK(c.converged);
    const double peak_pressure = first_pressure.maxCoeff();
    CHECK((c.field("pressure") - first_pressure).abs().maxCoeff() < 1e-3 * peak_pressure);
    CHECK(volume_difference(c.volume("equivalent_plastic_strain"), first_strain) < 1e-3);
    CHECK(volume_difference(c.volume("plastic_strain.xz"), first_strain_xz) < 1e-3);
    CHECK(c.scalar("plastic_iterations") == 0);  // the reloading stays inside the yield surface
}

TEST_CASE("contact.sam: worn material loses its eigenstrain, the rest keeps it") {
    const Case hertz;
    const double peak = 6.0 * hertz.first_yield_load;
    auto setup = make_setup(peak, {});
    auto& c = setup->context;
    run_increment(*setup, 0, peak);
    const VolumeField before = c.volume("equivalent_plastic_strain");
    const double dz = before.depths[1] - before.depths[0];
    // wear of the plastic (second) body, 2.5 layers deep over the centre, 0.2 layers elsewhere
    Field wear = Field::Constant(24, 24, 0.2 * dz);
    wear.block(8, 8, 8, 8).setConstant(2.5 * dz);
    c.fields["wear_depth.lower"] = wear;
    long expected = 0;
    for (int k = 0; k < 3; ++k) expected += (before.layers[k].block(8, 8, 8, 8) > 0.0).count();
    REQUIRE(expected > 0);
    run_increment(*setup, 1, 0.0);  // unloading: no new plastic strain, only the removal
    CHECK(c.converged);
    CHECK(c.scalar("removed_cuboids") == static_cast<double>(expected));
    const VolumeField& after = c.volume("equivalent_plastic_strain");
    for (int k = 0; k < after.nz(); ++k)
        for (int i = 0; i < 24; ++i)
            for (int j = 0; j < 24; ++j) {
                const bool worn = after.depths[k] < wear(i, j);
                INFO("layer " << k << " cell " << i << ", " << j);
                if (worn) {
                    REQUIRE(after.layers[k](i, j) == 0.0);
                    REQUIRE(c.volume("plastic_strain.xx").layers[k](i, j) == 0.0);
                    REQUIRE(c.volume("plastic_strain.xz").layers[k](i, j) == 0.0);
                } else {
                    REQUIRE(after.layers[k](i, j) == Approx(before.layers[k](i, j)).margin(1e-12));
                }
            }
    // the removal is applied once: a further increment at zero load changes nothing
    run_increment(*setup, 2, 0.0);
    CHECK(c.scalar("removed_cuboids") == 0.0);
    // a wear depth below the plastic zone is warned about, never NaN
    c.fields["wear_depth.lower"] = Field::Constant(24, 24, 2.0 * before.depths.back());
    run_increment(*setup, 3, 0.0);
    CHECK(c.field("plastic_displacement").allFinite());
    CHECK(max_over(c.volume("equivalent_plastic_strain")) == 0.0);
    bool warned = false;
    for (const auto& w : c.warnings) warned = warned || w.find("below the plastic zone") != std::string::npos;
    CHECK(warned);
}

TEST_CASE("contact.sam: the wear depth lowers the surface it presses, read as the previous increment's") {
    const Case hertz;
    const double load = 0.8 * hertz.first_yield_load;  // elastic: the wear acts through the geometry only
    auto setup = make_setup(load, {});
    auto& c = setup->context;
    run_increment(*setup, 0, load);
    // a flat worn into the sphere's top, as adhesive wear of the first body
    const double a = hertz.contact_radius(load);
    Field worn(24, 24);
    for (int i = 0; i < 24; ++i)
        for (int j = 0; j < 24; ++j) {
            const double r2 = std::pow(c.scene().grid.x(i), 2) + std::pow(c.scene().grid.y(j), 2);
            worn(i, j) = std::max(0.0, (0.5 * a * a - r2) / (2.0 * radius));
        }
    c.fields["adhesive_wear_depth.upper"] = worn;
    run_increment(*setup, 1, load);
    CHECK(c.scalar("load") == Approx(load).epsilon(1e-8));
    // the same as a fresh contact of the worn shape
    auto reference = make_setup(load, {});
    reference->context.fields["height.upper"] -= worn;
    run_increment(*reference, 0, load);
    const Field& p = c.field("pressure");
    CHECK((p - reference->context.field("pressure")).abs().maxCoeff() < 1e-6 * p.maxCoeff());
    CHECK(p(12, 12) < 0.9 * reference->context.field("pressure").maxCoeff());  // the flat top's edge carries more
}

TEST_CASE("contact.sam: the surface stress is the Love stress at z = 0 plus the top layer's residual") {
    const Case hertz;
    const double mu = 0.3;
    // elastic: exactly the Love surface stress of the pressure and traction (stress.love at depth 0)
    {
        const double load = 0.5 * hertz.first_yield_load;
        auto setup = make_setup(load, {{"friction", mu}});
        auto& c = setup->context;
        run_increment(*setup, 0, load);
        REQUIRE(c.scalar("plastic_iterations") == 0);
        const Grid& grid = c.scene().grid;
        numerics::SubsurfaceStress love(grid, {0.0}, nu);
        const Field& p = c.field("pressure");
        const Field q = c.field("shear_traction");
        std::array<VolumeField, 6> reference;
        love.compute(p, &q, reference);
        const char* names[6] = {"stress.xx", "stress.yy", "stress.zz", "stress.xy", "stress.xz", "stress.yz"};
        const double p_max = p.maxCoeff();
        for (int comp = 0; comp < 6; ++comp) {
            INFO(names[comp]);
            const VolumeField& s = c.volume(names[comp]);
            REQUIRE(s.depths == std::vector<double>{0.0});
            CHECK((s.layers[0] - reference[comp].layers[0]).abs().maxCoeff() < 1e-9 * p_max);
        }
        CHECK((c.volume("stress.zz").layers[0] + p).abs().maxCoeff() < 1e-6 * p_max);  // sigma_zz = -p
    }
    // after plastic loading and unloading: no normal or shear traction on the free surface,
    // an in-plane residual stress that is symmetric about the sphere's axis
    {
        const double peak = 4.0 * hertz.first_yield_load;
        auto setup = make_setup(peak, {});
        auto& c = setup->context;
        run_increment(*setup, 0, peak);
        run_increment(*setup, 1, 0.0);
        const Field& xx = c.volume("stress.xx").layers[0];
        const Field& yy = c.volume("stress.yy").layers[0];
        CHECK(c.volume("stress.zz").layers[0].abs().maxCoeff() == 0.0);
        CHECK(c.volume("stress.xz").layers[0].abs().maxCoeff() == 0.0);
        CHECK(xx.abs().maxCoeff() > 1e6);  // Pa: a residual stress is left
        CHECK(xx.allFinite());
        CHECK((xx - yy.transpose()).abs().maxCoeff() < 1e-6 * xx.abs().maxCoeff());  // x <-> y symmetry
        CHECK((xx - xx.colwise().reverse()).abs().maxCoeff() < 1e-6 * xx.abs().maxCoeff());
    }
}
