// wear.test_uniform: cumulative uniform wear depth = rate * load * sliding distance, and
// criterion.test_threshold: failed when the mean pressure exceeds a threshold (kernel tests).
#include "tribosim/sdk.hpp"

namespace {
#if TEST_WEAR_KIND == 1
class UniformWear final : public tribosim::WearLaw {
public:
    static tribosim::ParameterSchema schema() {
        return tribosim::ParameterSchema().number("rate", "m/(N m)", "depth per load and sliding distance", 1e-9,
                                                  {0.0, 1.0});
    }
    void configure(const tribosim::Params& params, const tribosim::Scene& scene) override {
        rate_ = params.number("rate");
        field_ = "wear_depth." + scene.bodies[1].name;
    }
    tribosim::NodeIo io() const override { return {{"pressure"}, {}, {}, {field_}, {}}; }
    void run(tribosim::NodeContext& context) override {
        auto& depth = context.output(field_);
        depth += rate_ * context.load() * context.sliding_increment();
        context.set_scalar("depth", depth.mean());
    }

private:
    double rate_ = 0;
    std::string field_;
};
TRIBOSIM_PLUGIN(UniformWear, "test_uniform", "1.0.0", "uniform cumulative wear (test)")
#else
class Threshold final : public tribosim::Criterion {
public:
    static tribosim::ParameterSchema schema() {
        return tribosim::ParameterSchema().number("threshold", "Pa", "mean pressure that fails", 1.0,
                                                  {0.0, 1e12, true});
    }
    void configure(const tribosim::Params& params, const tribosim::Scene&) override {
        threshold_ = params.number("threshold");
    }
    tribosim::NodeIo io() const override { return {{"pressure"}, {}, {}, {}, {}}; }
    std::optional<std::string> skip_reason(const tribosim::NodeContext& context) const override {
        if (context.load() <= 0.0) return std::string("no load");
        return std::nullopt;
    }
    void run(tribosim::NodeContext& context) override {
        double mean = context.field("pressure").mean();
        context.set_scalar("failed", mean > threshold_ ? 1.0 : 0.0);
        context.set_scalar("margin", (threshold_ - mean) / threshold_);
    }

private:
    double threshold_ = 1.0;
};
TRIBOSIM_PLUGIN(Threshold, "test_threshold", "1.0.0", "mean pressure threshold (test)")
#endif
}  // namespace
