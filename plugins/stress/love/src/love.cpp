#include "love.hpp"

TRIBOSIM_PLUGIN(tribosim::stress_love::LoveStress, "love", "1.0.0",
                "Subsurface stress from pressure and shear traction (Love / Cerruti patch coefficients, DC-FFT)")
