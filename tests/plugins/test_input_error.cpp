// contact.test_input_error: uniform pressure like contact.test_linear, but it refuses a load
// above `max_load` in run() with an InputError (as a real solver refuses a load above
// hardness x area), and with `scene_problem` it reports a scene key in configure (kernel tests only).
#include <string>

#include "tribosim/sdk.hpp"

namespace {
class InputErrorContact final : public tribosim::ContactModel {
public:
    static tribosim::ParameterSchema schema() {
        return tribosim::ParameterSchema()
            .number("max_load", "N", "largest load accepted in run()", 1e300, {0, 1e300})
            .boolean("scene_problem", "refuse the material of the upper body in configure", false);
    }
    void configure(const tribosim::Params& params, const tribosim::Scene& scene) override {
        max_load_ = params.number("max_load");
        upper_ = scene.bodies[0].name;
        lower_ = scene.bodies[1].name;
        if (params.boolean("scene_problem"))
            throw tribosim::SceneError("bodies." + upper_ + ".material", "has no hardness, which this plugin needs");
    }
    tribosim::NodeIo io() const override {
        return {.reads = {"height." + upper_, "height." + lower_}, .writes = {"pressure"}};
    }
    void run(tribosim::NodeContext& context) override {
        if (context.load() > max_load_)
            throw tribosim::InputError("", "load " + std::to_string(context.load()) +
                                               " N is above what the surface can carry (" + std::to_string(max_load_) +
                                               " N)");
        const auto& grid = context.scene().grid;
        context.output("pressure").setConstant(context.load() / grid.area());
        context.set_scalar("load", context.load());
        context.report_convergence(1, 0.0, true);
    }

private:
    std::string upper_, lower_;
    double max_load_ = 0.0;
};
}  // namespace

TRIBOSIM_PLUGIN(InputErrorContact, "test_input_error", "1.0.0", "uniform pressure, refuses large loads (test)")
