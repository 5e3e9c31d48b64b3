#include "constant.hpp"

TRIBOSIM_PLUGIN(tribosim::hardness_profiles::ConstantHardness, "constant", "1.0.0",
                "depth-independent hardness and yield stress (H = c sigma_y)")
