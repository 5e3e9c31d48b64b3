#pragma once
// wear.severe_adhesive: where the boundary layer failed, remove the surface-connected volume
// above yield (Paper D).
#include <string>
#include <vector>

#include "tribosim/sdk.hpp"

namespace tribosim::wear {

class SevereAdhesiveWear : public WearLaw {
public:
    static ParameterSchema schema();
    void configure(const Params& params, const Scene& scene) override;
    NodeIo io() const override;
    void run(NodeContext& context) override;

    // Bottom of the run of above-yield layers that starts at the surface, for one column
    // (0 when the top layer is not above yield). `layer_bottoms` from layer_bottoms().
    static double surface_connected_depth(const VolumeField& von_mises, int i, int j, double yield_stress,
                                          const std::vector<double>& layer_bottoms);
    static std::vector<double> layer_bottoms(const std::vector<double>& depths);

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

}  // namespace tribosim::wear
