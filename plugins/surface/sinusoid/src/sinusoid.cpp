#include "sinusoid_surface.hpp"

#include "tribosim/abi.hpp"

TRIBOSIM_PLUGIN(tribosim::surface::SinusoidSurface, "sinusoid", "1.0.0",
                "Harmonic waviness (1-D or 2-D), the Westergaard contact geometry")
