// wear.severe_adhesive: where the boundary layer failed, remove the surface-connected volume
// above yield (Paper D).
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "tribosim/numerics/field_statistics.hpp"
#include "tribosim/numerics/volume_removal.hpp"
#include "tribosim/sdk.hpp"

namespace {

using namespace tribosim;

class SevereAdhesiveWear final : public WearLaw {
public:
    static ParameterSchema schema();
    void configure(const Params& params, const Scene& scene) override;
    NodeIo io() const override;
    void run(NodeContext& context) override;

private:
    enum class Failure { temperature, friction };
    Failure failure_ = Failure::temperature;
    double yield_stress_ = 0.0;          // Pa
    double critical_temperature_ = 0.0;  // K
    double friction_threshold_ = 0.25;
    std::vector<std::string> temperature_fields_;
    std::string output_field_;
    Grid grid_;
    Field temperature_;
};

ParameterSchema SevereAdhesiveWear::schema() {
    return ParameterSchema()
        .body("body", "body that loses the material")
        .number("yield_stress", "Pa", "tensile yield stress; 0 takes the yield stress of the body's material", 0.0,
                {0.0})
        .string("failure", "how a failed boundary layer is recognised", "temperature", {"temperature", "friction"})
        .number("critical_temperature", "K", "critical temperature of the boundary layer (failure = temperature)", 0.0,
                {0.0})
        .string("temperature_body", "whose surface temperature decides: \"both\" (the maximum) or a body name", "both")
        .number("friction_threshold", "1", "friction coefficient above which the layer failed (failure = friction)",
                0.25, {0.0, std::numeric_limits<double>::infinity(), true});
}

void SevereAdhesiveWear::configure(const Params& params, const Scene& scene) {
    int worn;
    try {
        worn = scene.body_index(params.string("body"));
    } catch (const std::out_of_range&) {
        throw ParameterError("body", "no body named '" + params.string("body") + "'");
    }
    yield_stress_ = params.number("yield_stress");
    if (yield_stress_ == 0.0) yield_stress_ = scene.bodies[worn].material.yield_stress;
    if (!(yield_stress_ > 0.0))
        throw ParameterError("yield_stress", "not given, and the material of body '" + scene.bodies[worn].name +
                                                 "' has no yield_stress");
    failure_ = params.string("failure") == "friction" ? Failure::friction : Failure::temperature;
    critical_temperature_ = params.number("critical_temperature");
    if (failure_ == Failure::temperature && !(critical_temperature_ > 0.0))
        throw ParameterError("critical_temperature", "must be given (> 0 K) with failure = temperature");
    friction_threshold_ = params.number("friction_threshold");
    temperature_fields_ =
        numerics::temperature_field_names(scene, params.string("temperature_body"), "temperature_body");
    output_field_ = "adhesive_wear_depth." + scene.bodies[worn].name;
    grid_ = scene.grid;
}

NodeIo SevereAdhesiveWear::io() const {
    NodeIo io{.reads = {"von_mises"}, .accumulates = {output_field_}};
    if (failure_ == Failure::temperature)
        io.reads.insert(io.reads.end(), temperature_fields_.begin(), temperature_fields_.end());
    else
        io.reads.push_back("friction_coefficient");
    return io;
}

void SevereAdhesiveWear::run(NodeContext& context) {
    const VolumeField& von_mises = context.volume("von_mises");
    for (const auto& layer : von_mises.layers)
        if (layer.rows() != grid_.nx || layer.cols() != grid_.ny)
            throw std::invalid_argument("von_mises: layers are not on the surface grid");
    if (von_mises.depths.size() != von_mises.layers.size())
        throw std::invalid_argument("von_mises: as many depths as layers expected");
    const std::vector<double> bottoms = numerics::layer_bottoms(von_mises.depths, "von_mises");

    const Field* failure_signal = nullptr;
    double failure_limit = 0.0;
    if (failure_ == Failure::temperature) {
        if (numerics::elementwise_max(context, temperature_fields_, temperature_) == 0)
            throw std::invalid_argument("no surface temperature to decide where the boundary layer failed");
        failure_signal = &temperature_;
        failure_limit = critical_temperature_;
    } else {
        failure_signal = &context.field("friction_coefficient");
        failure_limit = friction_threshold_;
    }

    Field& depth = context.output(output_field_);  // the depth at the start of the increment
    double removed_sum = 0.0;
    std::size_t removed_cells = 0;
    for (int i = 0; i < grid_.nx; ++i)
        for (int j = 0; j < grid_.ny; ++j) {
            if (!((*failure_signal)(i, j) > failure_limit)) continue;  // boundary layer intact
            // the run of above-yield layers that starts at the surface, down to the bottom of its last layer
            const int run_end = numerics::failed_run_end(
                0, von_mises.nz(), [&](int k) { return von_mises.layers[k](i, j) > yield_stress_; });
            const double removed = run_end > 0 ? bottoms[run_end - 1] : 0.0;
            if (removed <= 0.0) continue;
            depth(i, j) += removed;
            removed_sum += removed;
            ++removed_cells;
        }
    context.set_scalar("removed_volume",
                       context.scalar_at_increment_start("removed_volume") + removed_sum * grid_.cell_area());
    context.set_scalar("max_removed_depth", depth.maxCoeff());
    context.set_scalar("removed_area_fraction", static_cast<double>(removed_cells) / grid_.size());
}

}  // namespace

TRIBOSIM_PLUGIN(SevereAdhesiveWear, "severe_adhesive", "1.0.0",
                "removes the surface-connected volume above yield where the boundary layer failed (Paper D)")
