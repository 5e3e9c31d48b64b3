// surface.test_throwing_constructor / surface.test_throwing_run: well-formed plugins whose
// constructor, or run(), throws (THROW_IN_CONSTRUCTOR selects); the kernel must end the run with
// exit code 1 and a message naming the node and the plugin. Parameters as surface.test_constant,
// so that either can replace it in a workflow.
#include <stdexcept>

#include "tribosim/sdk.hpp"

namespace {
class ThrowingSurface final : public tribosim::SurfaceModel {
public:
    ThrowingSurface() {
        if (THROW_IN_CONSTRUCTOR) throw std::runtime_error("failing in the constructor on purpose");
    }
    static tribosim::ParameterSchema schema() {
        return tribosim::ParameterSchema()
            .body("body", "body that gets the height")
            .number("height", "m", "height added everywhere", 0.0, {-1.0, 1.0});
    }
    void configure(const tribosim::Params& params, const tribosim::Scene&) override { body_ = params.string("body"); }
    tribosim::NodeIo io() const override { return {.adds = {"height." + body_}}; }
    void run(tribosim::NodeContext&) override { throw std::runtime_error("failing in run() on purpose"); }

private:
    std::string body_;
};
}  // namespace

#if THROW_IN_CONSTRUCTOR
TRIBOSIM_PLUGIN(ThrowingSurface, "test_throwing_constructor", "1.0.0", "constructor throws (test)")
#else
TRIBOSIM_PLUGIN(ThrowingSurface, "test_throwing_run", "1.0.0", "run() throws (test)")
#endif
