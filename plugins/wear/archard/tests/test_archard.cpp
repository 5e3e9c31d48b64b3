// Requirements (README: wear.archard): the worn volume is k F S exactly for a constant pressure
// (Paper C eq. 25); a split conserves volume; a moving body's wear is uniform along x; repeated
// pass of a coupled group (the kernel restores what the law accumulates) counts once, and a new run
// starts unworn; a local coefficient node with a constant k equals the constant coefficient.
#include <catch2/catch.hpp>

#include "tribosim/testing.hpp"

using namespace tribosim;
using namespace tribosim::testing;

namespace {

constexpr double kWearRate = 1.2e-15;  // m^2/N, Paper C: 1.2e-6 mm^3/(N m)

Scene pin_on_disk(int nx, int ny, double disk_speed) {
    Scene scene = make_scene(nx, ny, 2e-6, Boundary::line_contact, steel(), steel());
    scene.bodies[0].name = "pin";
    scene.bodies[1].name = "disk";
    scene.bodies[1].speed = disk_speed;
    return scene;
}

std::unique_ptr<WearLaw> configured(const Scene& scene, std::map<std::string, ParamValue> values) {
    values.emplace("coefficient", kWearRate);
    return configured_plugin<WearLaw>(values, scene);
}

// A local coefficient of the wear_coefficient kind, as another plugin would provide it.
class UniformCoefficient final : public WearCoefficient {
public:
    explicit UniformCoefficient(double k) : k_(k) {}
    void configure(const Params&, const Scene&) override {}
    void evaluate(const NodeContext& context, Field& coefficient) const override {
        coefficient.setConstant(context.scene().grid.nx, context.scene().grid.ny, k_);
    }

private:
    double k_;
};

}  // namespace

TEST_CASE("Archard volume is k F S for a constant pressure", "[wear.archard]") {
    const int nx = 12, ny = 10;
    Scene scene = pin_on_disk(nx, ny, 1.25);
    auto law = configured(scene, {{"body", std::string("pin")}});
    CHECK(law->io().reads == std::vector<std::string>{"pressure"});
    CHECK(law->io().accumulates == std::vector<std::string>{"wear_depth.pin"});
    CHECK(law->io().writes.empty());
    TestContext context(scene);
    const double pressure = 1.3e9;
    context.fields["pressure"] = Field::Constant(nx, ny, pressure);
    const double force = pressure * scene.grid.area();
    const int increments = 7;
    const double ds = 0.0125;  // m
    for (int n = 0; n < increments; ++n) {
        context.begin_increment(n);
        context.sliding_increment_value = ds;
        law->run(context);
    }
    const double distance = increments * ds;
    CHECK(context.scalar("wear_volume") == Approx(kWearRate * force * distance).epsilon(1e-12));
    CHECK(context.scalar("wear_rate") == Approx(kWearRate * force).epsilon(1e-12));
    const Field& depth = context.field("wear_depth.pin");
    CHECK(depth.minCoeff() == Approx(kWearRate * pressure * distance).epsilon(1e-12));
    CHECK(depth.maxCoeff() == Approx(kWearRate * pressure * distance).epsilon(1e-12));
    CHECK(context.scalar("max_wear_depth") == Approx(kWearRate * pressure * distance).epsilon(1e-12));
    CHECK(context.has_field("wear_depth.disk") == false);
}

TEST_CASE("Archard local depth follows the local pressure on the stationary body", "[wear.archard]") {
    Scene scene = pin_on_disk(3, 2, 2.0);
    auto law = configured(scene, {{"body", std::string("pin")}});
    TestContext context(scene);
    Field pressure(3, 2);
    pressure << 0.0, 1e9, 2e9, 0.5e9, 0.0, 3e9;
    context.fields["pressure"] = pressure;
    context.sliding_increment_value = 0.01;
    law->run(context);
    const Field& depth = context.field("wear_depth.pin");
    for (Eigen::Index index = 0; index < depth.size(); ++index)
        CHECK(depth(index) == Approx(kWearRate * pressure(index) * 0.01).epsilon(1e-14).margin(1e-30));
}

TEST_CASE("Archard split conserves volume; the moving body's wear is uniform along x", "[wear.archard]") {
    const int nx = 8, ny = 5;
    Scene scene = pin_on_disk(nx, ny, 1.5);
    auto law = configured(scene, {{"body", std::string("pin")}, {"split", 0.3}});
    CHECK(law->io().accumulates == std::vector<std::string>{"wear_depth.pin", "wear_depth.disk"});
    TestContext context(scene);
    Field pressure = Field::Zero(nx, ny);
    for (int i = 2; i < 6; ++i)
        for (int j = 0; j < ny; ++j) pressure(i, j) = 1e9 * (1.0 + 0.1 * j) * (1.0 + 0.5 * (i - 2));
    context.fields["pressure"] = pressure;
    context.sliding_increment_value = 0.02;
    for (int n = 0; n < 3; ++n) {
        context.begin_increment(n);
        law->run(context);
    }
    const double total = kWearRate * pressure.sum() * scene.grid.cell_area() * 0.06;
    const double pin_volume = context.field("wear_depth.pin").sum() * scene.grid.cell_area();
    const double disk_volume = context.field("wear_depth.disk").sum() * scene.grid.cell_area();
    CHECK(pin_volume == Approx(0.3 * total).epsilon(1e-12));
    CHECK(disk_volume == Approx(0.7 * total).epsilon(1e-12));
    CHECK(pin_volume + disk_volume == Approx(context.scalar("wear_volume")).epsilon(1e-12));
    const Field& disk = context.field("wear_depth.disk");
    for (int j = 0; j < ny; ++j) {
        CHECK(disk.col(j).maxCoeff() == Approx(disk.col(j).minCoeff()).epsilon(1e-14));
        CHECK(disk(0, j) == Approx(0.7 * kWearRate * 0.06 * pressure.col(j).sum() / nx).epsilon(1e-12));
    }
}

TEST_CASE("Archard spreads a moving body's wear over the given track length", "[wear.archard]") {
    const int nx = 4, ny = 2;
    Scene scene = pin_on_disk(nx, ny, 1.0);
    const double track = 100.0 * scene.grid.length_x();
    auto law = configured(scene, {{"body", std::string("disk")}, {"track_length", track}});
    TestContext context(scene);
    context.fields["pressure"] = Field::Constant(nx, ny, 1e9);
    context.sliding_increment_value = 0.1;
    law->run(context);
    // Depth = k dS (nx dx p) / L_track: 1 / 100 of the depth at fixed cells.
    CHECK(context.field("wear_depth.disk").maxCoeff() == Approx(kWearRate * 0.1 * 1e9 / 100.0).epsilon(1e-12));
    CHECK(context.scalar("wear_volume") == Approx(kWearRate * 1e9 * scene.grid.area() * 0.1).epsilon(1e-12));
    CHECK_THROWS_AS(configured(scene, {{"body", std::string("disk")}, {"track_length", 0.5 * scene.grid.length_x()}}),
                    ParameterError);
}

TEST_CASE("Archard repeated passes of a coupled group count once; increment 0 restarts", "[wear.archard]") {
    Scene scene = pin_on_disk(4, 4, 1.0);
    auto law = configured(scene, {{"body", std::string("pin")}});
    TestContext context(scene);
    context.fields["pressure"] = Field::Constant(4, 4, 1e9);
    context.sliding_increment_value = 0.01;
    const double step = kWearRate * 1e9 * 0.01;
    context.begin_increment(0);
    law->run(context);
    context.begin_increment(1);
    law->run(context);
    context.fields["pressure"] = Field::Constant(4, 4, 2e9);  // a coupling iteration changed p
    context.begin_coupling_iteration(1, law->io());           // the kernel restores the old depth
    law->run(context);
    CHECK(context.field("wear_depth.pin").maxCoeff() == Approx(3.0 * step).epsilon(1e-12));
    CHECK(context.scalar("wear_volume") == Approx(3.0 * step * scene.grid.area()).epsilon(1e-12));
    context.begin_increment(2);
    law->run(context);
    CHECK(context.field("wear_depth.pin").maxCoeff() == Approx(5.0 * step).epsilon(1e-12));
    CHECK(context.scalar("wear_volume") == Approx(5.0 * step * scene.grid.area()).epsilon(1e-12));
    // A new run of the same node (next sweep point) in a fresh scene state.
    TestContext fresh(scene);
    fresh.fields["pressure"] = Field::Constant(4, 4, 1e9);
    fresh.sliding_increment_value = 0.01;
    law->run(fresh);
    CHECK(fresh.field("wear_depth.pin").maxCoeff() == Approx(step).epsilon(1e-12));
    CHECK(fresh.scalar("wear_volume") == Approx(step * scene.grid.area()).epsilon(1e-12));
}

TEST_CASE("Archard with a constant coefficient node equals the constant coefficient", "[wear.archard]") {
    const int nx = 8, ny = 5;
    Scene scene = pin_on_disk(nx, ny, 1.5);
    Field pressure = Field::Zero(nx, ny);
    for (int i = 1; i < 7; ++i)
        for (int j = 0; j < ny; ++j) pressure(i, j) = 1e9 * (1.0 + 0.2 * j) * (1.0 + 0.3 * i);
    auto constant = configured(scene, {{"body", std::string("pin")}, {"split", 0.4}});
    const PluginInfo& info = linked_plugin_info();
    Params params = make_params(info.schema(), {{"body", std::string("pin")}, {"split", 0.4}});
    const UniformCoefficient k(kWearRate);
    params.set_node("coefficient_node", "k", &k);
    auto plugin = info.create();
    auto* local = dynamic_cast<WearLaw*>(plugin.get());
    REQUIRE(local != nullptr);
    local->configure(params, scene);
    CHECK(local->io().reads == std::vector<std::string>{"pressure"});
    TestContext a(scene), b(scene);
    for (TestContext* context : {&a, &b}) {
        context->fields["pressure"] = pressure;
        context->sliding_increment_value = 0.02;
    }
    for (int n = 0; n < 3; ++n) {
        a.begin_increment(n);
        b.begin_increment(n);
        constant->run(a);
        local->run(b);
    }
    for (const char* name : {"wear_depth.pin", "wear_depth.disk"})
        CHECK((a.field(name) - b.field(name)).abs().maxCoeff() <= 1e-12 * a.field(name).maxCoeff());
    for (const char* scalar : {"wear_volume", "wear_rate", "max_wear_depth"})
        CHECK(b.scalar(scalar) == Approx(a.scalar(scalar)).epsilon(1e-12));
    // both at once is ambiguous
    params.set("coefficient", kWearRate);
    CHECK_THROWS_AS(local->configure(params, scene), ParameterError);
}
