// contact.test_linear: pressure = load / domain area everywhere (a uniform flat punch), with an
// optional failure mode to test error paths (kernel tests only): an exception, a convergence
// failure or a NaN written into one cell.
#include <cmath>
#include <stdexcept>

#include "tribosim/sdk.hpp"

namespace {
class LinearContact final : public tribosim::ContactModel {
public:
    static tribosim::ParameterSchema schema() {
        return tribosim::ParameterSchema()
            .string("fail", "where to fail on purpose", "never", {"never", "configure", "run", "converge", "nan"})
            .integer("fail_at_increment", "increment at which 'run'/'converge' failures happen", 0, {0, 1e9});
    }
    void configure(const tribosim::Params& params, const tribosim::Scene& scene) override {
        fail_ = params.string("fail");
        fail_at_ = static_cast<int>(params.integer("fail_at_increment"));
        upper_ = scene.bodies[0].name;
        lower_ = scene.bodies[1].name;
        if (fail_ == "configure") throw std::runtime_error("failing in configure as asked");
    }
    tribosim::NodeIo io() const override {
        return {{"height." + upper_, "height." + lower_}, {}, {"wear_depth." + lower_}, {"pressure"}, {}};
    }
    void run(tribosim::NodeContext& context) override {
        if (context.increment() == fail_at_ && fail_ == "run") throw std::runtime_error("failing in run as asked");
        if (context.increment() == fail_at_ && fail_ == "converge")
            throw tribosim::ConvergenceError("failing to converge as asked", 7, 0.5);
        const auto& grid = context.scene().grid;
        double wear = context.has_field("wear_depth." + lower_) ? context.field("wear_depth." + lower_).mean() : 0.0;
        context.output("pressure").setConstant(context.load() / grid.area());
        context.set_scalar("mean_pressure", context.output("pressure").mean());
        context.set_scalar("load", context.load());
        context.set_scalar("wear_seen", wear);
        context.report_convergence(1, 0.0, true);
        // "nan": a careless 0/0 in one cell after the scalars, for the kernel's check of what a
        // node wrote (the field, not a scalar, carries it)
        if (context.increment() == fail_at_ && fail_ == "nan") context.output("pressure")(1, 0) = std::nan("");
    }

private:
    std::string fail_, upper_, lower_;
    int fail_at_ = 0;
};
}  // namespace

TRIBOSIM_PLUGIN(LinearContact, "test_linear", "1.0.0", "uniform pressure (test)")
