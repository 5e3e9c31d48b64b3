#pragma once
// Everything a plugin needs.
#include "tribosim/abi.hpp"
#include "tribosim/errors.hpp"
#include "tribosim/grid.hpp"
#include "tribosim/inputs.hpp"
#include "tribosim/kinds.hpp"
#include "tribosim/node.hpp"
#include "tribosim/params.hpp"
#include "tribosim/scene.hpp"
