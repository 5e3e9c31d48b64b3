#include "tribosim/inputs.hpp"

#include "tribosim/errors.hpp"

namespace tribosim {

const Field& on_grid(const Field& field, const Grid& grid, const std::string& name) {
    if (field.rows() != grid.nx || field.cols() != grid.ny) throw InputError(name, "field is not on the scene grid");
    return field;
}

const Field& finite_grid_field(const NodeContext& context, const std::string& name) {
    const Field& field = on_grid(context.field(name), context.scene().grid, name);
    if (!field.allFinite()) throw InputError(name, "field has non-finite values");
    return field;
}

const Field& surface_layer(const NodeContext& context, const std::string& name) {
    const VolumeField& volume = context.volume(name);
    for (std::size_t k = 0; k < volume.depths.size() && k < volume.layers.size(); ++k)
        if (volume.depths[k] == 0.0) return on_grid(volume.layers[k], context.scene().grid, name);
    throw InputError(name,
                     "the stress node has no layer at depth 0 (stress.love: give `depths` starting at 0, "
                     "or `surface_layer` true)");
}

std::array<const Field*, 6> surface_stress(const NodeContext& context) {
    std::array<const Field*, 6> stress{};
    for (std::size_t c = 0; c < kStressFieldNames.size(); ++c)
        stress[c] = &surface_layer(context, kStressFieldNames[c]);
    return stress;
}

}  // namespace tribosim
