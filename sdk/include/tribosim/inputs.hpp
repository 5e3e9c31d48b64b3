#pragma once
// Reading a node's inputs with the checks most nodes need. Each failure is an InputError naming
// the field, so the run ends as bad input (exit code 2) with the field in the message.
#include <array>
#include <string>

#include "tribosim/grid.hpp"
#include "tribosim/node.hpp"

namespace tribosim {

// The stress tensor as volume fields (stress.love, contact.sam), tension positive, in the order
// xx, yy, zz, xy, xz, yz of numerics::StressTensor.
inline constexpr std::array<const char*, 6> kStressFieldNames = {"stress.xx", "stress.yy", "stress.zz",
                                                                 "stress.xy", "stress.xz", "stress.yz"};

// `field` itself when it is nx-by-ny on `grid`.
const Field& on_grid(const Field& field, const Grid& grid, const std::string& name);
// context.field(name) on the scene grid and finite everywhere.
const Field& finite_grid_field(const NodeContext& context, const std::string& name);
// The layer at depth 0 of the volume field `name` (a stress node with `depths` starting at 0),
// on the scene grid.
const Field& surface_layer(const NodeContext& context, const std::string& name);
// surface_layer of each of kStressFieldNames: the stress tensor at the surface.
std::array<const Field*, 6> surface_stress(const NodeContext& context);

}  // namespace tribosim
