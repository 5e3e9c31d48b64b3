#pragma once
// Reading a node's inputs with the checks most nodes need. Each failure is an InputError naming
// the field, so the run ends as bad input (exit code 2) with the field in the message.
#include <string>

#include "tribosim/grid.hpp"
#include "tribosim/node.hpp"

namespace tribosim {

// `field` itself when it is nx-by-ny on `grid`.
const Field& on_grid(const Field& field, const Grid& grid, const std::string& name);
// context.field(name) on the scene grid and finite everywhere.
const Field& finite_grid_field(const NodeContext& context, const std::string& name);
// The layer at depth 0 of the volume field `name` (a stress node with `depths` starting at 0),
// on the scene grid.
const Field& surface_layer(const NodeContext& context, const std::string& name);

}  // namespace tribosim
