// Requirements (README: wear.plastic_strain): a column loses the run of failed cuboids that
// starts at its current surface, down to the linear crossing of the critical strain; an intact
// top cuboid, a protected cell or an already worn run removes nothing; a run to the bottom of the
// zone warns; the Savitzky-Golay smoothing conserves the removed volume and the clipping at 0 is
// reported; "connected" lifts out an undercut particle that "column" keeps; a coupled group
// counts each increment once; k = W / (F s); every bad input names its key.
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>

#include "tribosim/testing.hpp"

using namespace tribosim;
using namespace tribosim::testing;

namespace {

constexpr double kCritical = 0.02;  // eps_eq,max: 2 % (Table 4-1, ductile)
constexpr double kDz = 1e-6;        // m, cuboid height
constexpr double kDx = 1e-6;        // m, grid spacing

Scene square_scene(int n) {
    return make_scene(n, n, kDx, Boundary::periodic, steel(), steel());  // bodies "upper", "lower"
}

// nz cuboid layers centred at (k + 1/2) dz, e_eq = 0 everywhere
VolumeField zero_strain(int n, int nz) {
    VolumeField volume;
    for (int k = 0; k < nz; ++k) {
        volume.depths.push_back((k + 0.5) * kDz);
        volume.layers.push_back(Field::Zero(n, n));
    }
    return volume;
}

void set_column(VolumeField& volume, int i, int j, const std::vector<double>& strains) {
    for (std::size_t k = 0; k < strains.size(); ++k) volume.layers[k](i, j) = strains[k];
}

std::unique_ptr<WearLaw> configured(const Scene& scene, std::map<std::string, ParamValue> values) {
    values.emplace("critical_strain", kCritical);
    return configured_plugin<WearLaw>(values, scene);
}

TestContext context_with(const Scene& scene, const VolumeField& strain, double layer_failed = 1.0) {
    TestContext context(scene);
    context.volumes["equivalent_plastic_strain"] = strain;
    context.fields["layer_failed"] = Field::Constant(scene.grid.nx, scene.grid.ny, layer_failed);
    return context;
}

}  // namespace

TEST_CASE("a column loses its failed run down to the linear crossing of the critical strain", "[wear.plastic_strain]") {
    const Scene scene = square_scene(5);
    auto law = configured(scene, {{"smoothing_half_width", 0LL}});
    const NodeIo io = law->io();
    CHECK(io.reads == std::vector<std::string>{"equivalent_plastic_strain", "layer_failed"});
    CHECK(io.lagged_reads == std::vector<std::string>{"adhesive_wear_depth.lower"});
    CHECK(io.accumulates == std::vector<std::string>{"wear_depth.lower"});
    CHECK(io.writes.empty());

    VolumeField strain = zero_strain(5, 6);
    // failed k = 0..2; e crosses 0.02 between the centres 2.5 and 3.5 um at 0.6 of the way:
    // d = 2.5 + (0.035 - 0.02)/(0.035 - 0.01) * 1 = 3.1 um
    set_column(strain, 2, 2, {0.08, 0.05, 0.035, 0.01, 0.005, 0.0});
    set_column(strain, 0, 3, {0.02, 0.019, 0.0, 0.0, 0.0, 0.0});   // exactly critical fails: d = z_0 = 0.5 um
    set_column(strain, 4, 4, {0.019, 0.05, 0.05, 0.0, 0.0, 0.0});  // intact top cuboid (subsurface maximum)
    TestContext context = context_with(scene, strain);
    context.begin_increment(0);
    law->run(context);
    const Field& depth = context.field("wear_depth.lower");
    CHECK(std::abs(depth(2, 2) - 3.1e-6) < 1e-12 * 3.1e-6);
    CHECK(std::abs(depth(0, 3) - 0.5e-6) < 1e-12 * 0.5e-6);
    CHECK(depth(4, 4) == 0.0);
    CHECK(depth.sum() == Approx(3.6e-6).epsilon(1e-14));  // nothing anywhere else
    CHECK(context.scalar("removed_volume") == Approx(3.6e-6 * kDx * kDx).epsilon(1e-14));
    CHECK(context.scalar("removed_volume_unsmoothed") == Approx(3.6e-6 * kDx * kDx).epsilon(1e-14));
    CHECK(context.scalar("clipped_volume") == 0.0);
    CHECK(context.scalar("max_wear_depth") == Approx(3.1e-6).epsilon(1e-14));
    CHECK(context.scalar("removed_area_fraction") == Approx(2.0 / 25.0));
    CHECK(context.scalar("failed_cuboids") == 3.0 + 1.0 + 2.0);
    CHECK(context.warnings.empty());
}

TEST_CASE("protected cells lose no bulk material; protection none removes them", "[wear.plastic_strain]") {
    const Scene scene = square_scene(5);
    VolumeField strain = zero_strain(5, 4);
    set_column(strain, 1, 1, {0.05, 0.05, 0.01, 0.0});  // d = 1.5 + 0.75 = 2.25 um
    set_column(strain, 3, 3, {0.05, 0.05, 0.01, 0.0});
    auto law = configured(scene, {{"smoothing_half_width", 0LL}});
    TestContext context = context_with(scene, strain, 0.0);  // reaction layer intact everywhere ...
    context.fields["layer_failed"](3, 3) = 1.0;              // ... except here (eq. 3-17)
    law->run(context);
    CHECK(context.field("wear_depth.lower")(1, 1) == 0.0);
    CHECK(context.field("wear_depth.lower")(3, 3) == Approx(2.25e-6).epsilon(1e-14));

    auto unprotected = configured(scene, {{"smoothing_half_width", 0LL}, {"protection", std::string("none")}});
    CHECK(unprotected->io().reads == std::vector<std::string>{"equivalent_plastic_strain"});
    TestContext bare(scene);
    bare.volumes["equivalent_plastic_strain"] = strain;  // no layer_failed needed
    unprotected->run(bare);
    CHECK(bare.field("wear_depth.lower")(1, 1) == Approx(2.25e-6).epsilon(1e-14));
    CHECK(bare.field("wear_depth.lower")(3, 3) == Approx(2.25e-6).epsilon(1e-14));
}

TEST_CASE("a failed run through the deepest layer is cut at the zone bottom and warns", "[wear.plastic_strain]") {
    const Scene scene = square_scene(5);
    VolumeField strain = zero_strain(5, 3);
    set_column(strain, 2, 2, {0.1, 0.08, 0.03});
    auto law = configured(scene, {{"smoothing_half_width", 0LL}});
    TestContext context = context_with(scene, strain);
    law->run(context);
    CHECK(context.field("wear_depth.lower")(2, 2) == Approx(3.0e-6).epsilon(1e-14));  // 3 dz
    REQUIRE(context.warnings.size() == 1);
    CHECK(context.warnings[0].find("too shallow") != std::string::npos);
}

TEST_CASE("the run starts below the current surface; an identical second increment adds nothing",
          "[wear.plastic_strain]") {
    const Scene scene = square_scene(5);
    auto law = configured(scene, {{"smoothing_half_width", 0LL}});
    VolumeField strain = zero_strain(5, 5);
    // worn to 1.2 um: cuboid 0 (centre 0.5 um) is gone (contact.sam zeroes it), the run starts at
    // cuboid 1: d = 2.5 + (0.03 - 0.02)/(0.03 - 0.01) = 3.0 um, r = 1.8 um
    set_column(strain, 2, 2, {0.0, 0.05, 0.03, 0.01, 0.0});
    // a failed cuboid above the surface is not material any more: its column removes nothing
    set_column(strain, 1, 1, {0.05, 0.0, 0.0, 0.0, 0.0});
    TestContext context = context_with(scene, strain);
    context.fields["wear_depth.lower"] = Field::Zero(5, 5);
    context.fields["wear_depth.lower"](2, 2) = 1.2e-6;
    context.fields["wear_depth.lower"](1, 1) = 0.6e-6;
    context.begin_increment(3);
    law->run(context);
    CHECK(context.field("wear_depth.lower")(2, 2) == Approx(3.0e-6).epsilon(1e-14));
    CHECK(context.field("wear_depth.lower")(1, 1) == Approx(0.6e-6).epsilon(1e-14));
    CHECK(context.scalar("removed_volume") == Approx(1.8e-6 * kDx * kDx).epsilon(1e-14));
    CHECK(context.scalar("failed_cuboids") == 2.0);  // (2,2) k = 1, 2; not (1,1) k = 0 above its surface
    CHECK(context.scalar("wear_volume") == Approx(1.8e-6 * kDx * kDx).epsilon(1e-14));

    context.begin_increment(4);  // the same strains again: the failed cuboids are gone
    law->run(context);
    CHECK(context.field("wear_depth.lower")(2, 2) == Approx(3.0e-6).epsilon(1e-14));
    CHECK(context.scalar("removed_volume") == 0.0);
    CHECK(context.scalar("wear_volume") == Approx(1.8e-6 * kDx * kDx).epsilon(1e-14));

    // severe adhesive removal lowers the surface too (lagged): worn 3.0 + 0.2 um, the crossing at
    // 3.0 um lies above it, and the cuboid at 3.5 um is intact
    context.fields["adhesive_wear_depth.lower"] = Field::Zero(5, 5);
    context.fields["adhesive_wear_depth.lower"](2, 2) = 0.2e-6;
    set_column(context.volumes["equivalent_plastic_strain"], 2, 2, {0.0, 0.0, 0.0, 0.01, 0.0});
    context.begin_increment(5);
    law->run(context);
    CHECK(context.scalar("removed_volume") == 0.0);
}

TEST_CASE("smoothing conserves the removed volume; the clipped undershoot is reported", "[wear.plastic_strain]") {
    // one failed column of r = 3.1 um in a 16 x 16 grid, smoothed by the 5 x 5 quadratic filter,
    // whose weights are c = 1/25 - (x^2 + y^2 - 4)/35: only the four corners are negative
    // (-13/175), so the clipping adds 4 * 13/175 r dA and removed_volume = (1 + 52/175) r dA
    const Scene scene = square_scene(16);
    auto law = configured(scene, {});  // w = 2, p = 2 by default
    VolumeField strain = zero_strain(16, 6);
    set_column(strain, 7, 8, {0.08, 0.05, 0.035, 0.01, 0.005, 0.0});
    TestContext context = context_with(scene, strain);
    law->run(context);
    const double r = 3.1e-6, area = kDx * kDx;
    const Field& depth = context.field("wear_depth.lower");
    CHECK(context.scalar("removed_volume_unsmoothed") == Approx(r * area).epsilon(1e-12));
    CHECK(context.scalar("clipped_volume") == Approx(52.0 / 175.0 * r * area).epsilon(1e-12));
    CHECK(context.scalar("removed_volume") == Approx((1.0 + 52.0 / 175.0) * r * area).epsilon(1e-12));
    CHECK(std::abs(context.scalar("removed_volume") - context.scalar("removed_volume_unsmoothed") -
                   context.scalar("clipped_volume")) < 1e-12 * r * area);
    CHECK(depth.sum() * area == Approx(context.scalar("removed_volume")).epsilon(1e-14));
    CHECK(depth(7, 8) == Approx(27.0 / 175.0 * r).epsilon(1e-12));  // the centre weight
    CHECK(depth(5, 6) == 0.0);                                      // a clipped corner
    CHECK(depth.minCoeff() >= 0.0);
    CHECK(context.scalar("removed_area_fraction") == Approx(1.0 / 256.0));  // the failed column

    // a 3 x 3 patch of varying depth: volume before clipping = unsmoothed volume to 1e-12
    VolumeField patch = zero_strain(16, 6);
    for (int i = 6; i < 9; ++i)
        for (int j = 5; j < 8; ++j) set_column(patch, i, j, {0.08, 0.05, 0.02 + 0.004 * (i + j), 0.01, 0.0, 0.0});
    TestContext patched = context_with(scene, patch);
    law->run(patched);
    CHECK(std::abs(patched.scalar("removed_volume") - patched.scalar("clipped_volume") -
                   patched.scalar("removed_volume_unsmoothed")) < 1e-12 * patched.scalar("removed_volume_unsmoothed"));
    CHECK(patched.scalar("clipped_volume") > 0.0);
}

TEST_CASE("connected removal lifts out an undercut particle that column removal keeps", "[wear.plastic_strain]") {
    const Scene scene = square_scene(5);
    VolumeField strain = zero_strain(5, 5);
    // the particle: (1,1) failed from the surface down to k = 2; under the intact top cuboid of
    // (1,2) and (1,3) it goes on sideways in k = 1, 2. Both end at k = 2 with e = 0.03 above
    // e = 0.01: d = 2.5 + 0.5 = 3.0 um
    set_column(strain, 1, 1, {0.05, 0.05, 0.03, 0.01, 0.0});
    set_column(strain, 1, 2, {0.01, 0.05, 0.03, 0.01, 0.0});
    set_column(strain, 1, 3, {0.01, 0.00, 0.03, 0.01, 0.0});
    // a subsurface zone that touches no failed surface cuboid stays in both modes
    set_column(strain, 3, 3, {0.01, 0.05, 0.05, 0.01, 0.0});

    auto column = configured(scene, {{"smoothing_half_width", 0LL}});
    TestContext by_column = context_with(scene, strain);
    column->run(by_column);
    const Field& column_depth = by_column.field("wear_depth.lower");
    CHECK(column_depth(1, 1) == Approx(3.0e-6).epsilon(1e-14));
    CHECK(column_depth(1, 2) == 0.0);
    CHECK(column_depth(1, 3) == 0.0);
    CHECK(column_depth(3, 3) == 0.0);

    auto connected = configured(scene, {{"smoothing_half_width", 0LL}, {"removal", std::string("connected")}});
    TestContext by_particle = context_with(scene, strain);
    connected->run(by_particle);
    const Field& particle_depth = by_particle.field("wear_depth.lower");
    CHECK(particle_depth(1, 1) == Approx(3.0e-6).epsilon(1e-14));
    CHECK(particle_depth(1, 2) == Approx(3.0e-6).epsilon(1e-14));  // the intact top leaves with it
    CHECK(particle_depth(1, 3) == Approx(3.0e-6).epsilon(1e-14));  // reached through (1,2) k = 2
    CHECK(particle_depth(3, 3) == 0.0);
    CHECK(particle_depth.sum() == Approx(9.0e-6).epsilon(1e-14));
    // the two modes agree on a plain column
    CHECK(by_particle.scalar("failed_cuboids") == by_column.scalar("failed_cuboids"));
}

TEST_CASE("inside a coupled group each increment counts once", "[wear.plastic_strain]") {
    const Scene scene = square_scene(5);
    auto law = configured(scene, {{"smoothing_half_width", 0LL}});
    VolumeField strain = zero_strain(5, 5);
    set_column(strain, 2, 2, {0.05, 0.03, 0.01, 0.0, 0.0});  // d = 1.5 + 0.5 = 2.0 um
    TestContext context = context_with(scene, strain);
    context.begin_increment(0);
    context.begin_coupling_iteration(0, law->io());
    law->run(context);
    context.begin_coupling_iteration(1, law->io());  // the group runs the law again
    law->run(context);
    context.begin_coupling_iteration(2, law->io());
    law->run(context);
    CHECK(context.field("wear_depth.lower")(2, 2) == Approx(2.0e-6).epsilon(1e-14));
    CHECK(context.scalar("wear_volume") == Approx(2.0e-6 * kDx * kDx).epsilon(1e-14));

    // next increment: the plastic zone grew to k = 3 (cuboids above 2.0 um zeroed by contact.sam):
    // d = 3.5 + (0.04 - 0.02)/(0.04 - 0.0) = 4.0 um, so 2.0 um more
    set_column(context.volumes["equivalent_plastic_strain"], 2, 2, {0.0, 0.0, 0.05, 0.04, 0.0});
    context.begin_increment(1);
    for (int pass = 0; pass < 2; ++pass) {
        context.begin_coupling_iteration(pass, law->io());
        law->run(context);
    }
    CHECK(context.field("wear_depth.lower")(2, 2) == Approx(4.0e-6).epsilon(1e-14));
    CHECK(context.scalar("removed_volume") == Approx(2.0e-6 * kDx * kDx).epsilon(1e-14));
    CHECK(context.scalar("wear_volume") == Approx(4.0e-6 * kDx * kDx).epsilon(1e-14));
}

TEST_CASE("the specific wear rate is W / (F s) with the peak load", "[wear.plastic_strain]") {
    const Scene scene = square_scene(5);
    auto law = configured(scene, {{"smoothing_half_width", 0LL}});
    VolumeField strain = zero_strain(5, 4);
    TestContext context = context_with(scene, strain);
    context.load_value = 0.0;
    context.begin_increment(0);
    law->run(context);
    CHECK(context.scalar("specific_wear_rate") == 0.0);  // F s = 0

    set_column(context.volumes["equivalent_plastic_strain"], 2, 2, {0.05, 0.03, 0.01, 0.0});  // 2.0 um
    context.load_value = 0.6;                                                                 // N
    context.sliding_distance_value = 64e-6;
    context.begin_increment(1);
    law->run(context);
    const double w1 = 2.0e-6 * kDx * kDx;
    CHECK(context.scalar("specific_wear_rate") == Approx(w1 / (0.6 * 64e-6)).epsilon(1e-14));

    set_column(context.volumes["equivalent_plastic_strain"], 1, 1, {0.05, 0.01, 0.0, 0.0});  // 1.25 um
    context.load_value = 0.3;  // unloading: F stays the peak 0.6 N
    context.sliding_distance_value = 128e-6;
    context.begin_increment(2);
    law->run(context);
    const double w2 = w1 + 1.25e-6 * kDx * kDx;
    CHECK(context.scalar("wear_volume") == Approx(w2).epsilon(1e-14));
    CHECK(context.scalar("peak_load") == 0.6);
    CHECK(context.scalar("specific_wear_rate") == Approx(w2 / (0.6 * 128e-6)).epsilon(1e-14));
}

TEST_CASE("bad parameters name their key", "[wear.plastic_strain]") {
    const Scene scene = square_scene(5);
    const auto where = [&](std::map<std::string, ParamValue> values) -> std::string {
        try {
            configured_plugin<WearLaw>(values, scene);
        } catch (const ParameterError& error) {
            return error.where();
        }
        return "accepted";
    };
    CHECK(where({{"critical_strain", 0.0}}) == "critical_strain");
    CHECK(where({{"critical_strain", -0.01}}) == "critical_strain");
    CHECK(where({{"critical_strain", kCritical}, {"smoothing_half_width", 3LL}}) == "smoothing_half_width");
    CHECK(where({{"critical_strain", kCritical}, {"smoothing_half_width", -1LL}}) == "smoothing_half_width");
    CHECK(where({{"critical_strain", kCritical}, {"smoothing_half_width", 1LL}, {"smoothing_order", 3LL}}) ==
          "smoothing_order");
    CHECK(where({{"critical_strain", kCritical}, {"smoothing_order", 5LL}}) == "smoothing_order");  // p > 2w
    CHECK(where({{"critical_strain", kCritical}, {"body", std::string("nobody")}}) == "body");
    CHECK(where({{"critical_strain", kCritical}, {"smoothing_half_width", 2LL}, {"smoothing_order", 4LL}}) ==
          "accepted");
    CHECK(where({{"critical_strain", kCritical}, {"body", std::string("upper")}}) == "accepted");
    auto upper = configured(scene, {{"body", std::string("upper")}});
    CHECK(upper->io().accumulates == std::vector<std::string>{"wear_depth.upper"});
}

TEST_CASE("bad inputs name the field", "[wear.plastic_strain]") {
    const Scene scene = square_scene(5);
    auto law = configured(scene, {{"smoothing_half_width", 0LL}});
    const auto where = [&](TestContext& context) -> std::string {
        try {
            law->run(context);
        } catch (const InputError& error) {
            return error.where();
        }
        return "accepted";
    };
    const VolumeField good = zero_strain(5, 4);
    {
        TestContext context = context_with(scene, good);
        CHECK(where(context) == "accepted");
        context.volumes["equivalent_plastic_strain"].depths.pop_back();  // 4 layers, 3 depths
        CHECK(where(context) == "equivalent_plastic_strain");
    }
    {
        VolumeField uneven = good;
        uneven.depths[2] = 2.7e-6;  // not a cuboid centre
        TestContext context = context_with(scene, uneven);
        CHECK(where(context) == "equivalent_plastic_strain");
    }
    {
        VolumeField off_grid = good;
        off_grid.layers[1] = Field::Zero(4, 5);
        TestContext context = context_with(scene, off_grid);
        CHECK(where(context) == "equivalent_plastic_strain");
    }
    {
        VolumeField not_finite = good;
        not_finite.layers[3](1, 1) = std::numeric_limits<double>::quiet_NaN();
        TestContext context = context_with(scene, not_finite);
        CHECK(where(context) == "equivalent_plastic_strain");
    }
    {
        TestContext context = context_with(scene, good);
        context.fields["layer_failed"](0, 0) = std::numeric_limits<double>::infinity();
        CHECK(where(context) == "layer_failed");
    }
}
