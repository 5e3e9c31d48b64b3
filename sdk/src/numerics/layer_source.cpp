#include "tribosim/numerics/layer_source.hpp"

#include "tribosim/errors.hpp"

namespace tribosim::numerics {

void LayerSource::configure(const Params& params) {
    material_ = params.has_node("layer_material") ? &params.node<LayerMaterial>("layer_material") : nullptr;
    if (material_ != nullptr) {
        for (const char* key : {"layer_youngs_modulus", "layer_yield_stress"})
            if (params.number(key) != 0.0)
                throw ParameterError(key, "give either `layer_material` or the layer_* constants, not both");
        return;
    }
    constant_.youngs_modulus = params.number("layer_youngs_modulus");
    constant_.yield_stress = params.number("layer_yield_stress");
    constant_.poisson_ratio = params.number("layer_poisson_ratio");
    if (!(constant_.youngs_modulus > 0.0))
        throw ParameterError("layer_youngs_modulus", "must be positive without a `layer_material` node");
    if (!(constant_.yield_stress > 0.0))
        throw ParameterError("layer_yield_stress", "must be positive without a `layer_material` node");
    if (!(constant_.poisson_ratio < 0.5))
        throw ParameterError("layer_poisson_ratio", "must be below 0.5 (an incompressible layer has no Lame lambda)");
}

}  // namespace tribosim::numerics
