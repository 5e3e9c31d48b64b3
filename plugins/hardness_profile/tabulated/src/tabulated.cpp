#include "tabulated.hpp"

TRIBOSIM_PLUGIN(tribosim::hardness_profiles::TabulatedHardness, "tabulated", "1.0.0", "hardness vs depth from a two-column file, linear interpolation")
