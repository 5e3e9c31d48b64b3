#pragma once
// Where a layer model takes the reaction layer's properties from: a `layer_material` node
// (E(p, T), sigma_y(p, T), nu) or the constants `layer_youngs_modulus`, `layer_yield_stress`,
// `layer_poisson_ratio` of the node's own parameters (friction.layer_balance, wear.tribochemical).
#include "tribosim/kinds.hpp"
#include "tribosim/params.hpp"

namespace tribosim::numerics {

class LayerSource {
public:
    // Reads the node reference `layer_material` or the three constants; ParameterError naming the
    // key for both given, or for a constant out of range without the node.
    void configure(const Params& params);
    LayerProperties properties(double pressure, double temperature) const {
        return material_ != nullptr ? material_->properties(pressure, temperature) : constant_;
    }
    // the key to name when the properties are refused (E <= 0 or nu outside (-1, 0.5) from a material)
    const char* key() const { return material_ != nullptr ? "layer_material" : "layer_youngs_modulus"; }

private:
    const LayerMaterial* material_ = nullptr;
    LayerProperties constant_;
};

}  // namespace tribosim::numerics
