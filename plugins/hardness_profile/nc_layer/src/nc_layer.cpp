#include "nc_layer.hpp"

TRIBOSIM_PLUGIN(tribosim::hardness_profiles::NcLayerHardness, "nc_layer", "1.0.0",
                "nano-crystalline layer hardness vs depth (thesis Fig. 4-4 curves) over a bulk")
