// surface.test_constant: adds a constant height to a body (kernel tests only).
#include "tribosim/sdk.hpp"

namespace {
class ConstantSurface final : public tribosim::SurfaceModel {
public:
    static tribosim::ParameterSchema schema() {
        return tribosim::ParameterSchema()
            .body("body", "body that gets the height")
            .number("height", "m", "height added everywhere", 0.0, {-1.0, 1.0});
    }
    void configure(const tribosim::Params& params, const tribosim::Scene&) override {
        body_ = params.string("body");
        height_ = params.number("height");
    }
    tribosim::NodeIo io() const override { return {{}, {}, {}, {}, {"height." + body_}}; }
    void run(tribosim::NodeContext& context) override {
        context.output("height." + body_) += height_;
        context.set_scalar("height", height_);
    }

private:
    std::string body_;
    double height_ = 0.0;
};
}  // namespace

TRIBOSIM_PLUGIN(ConstantSurface, "test_constant", "1.0.0", "constant height (test)")
