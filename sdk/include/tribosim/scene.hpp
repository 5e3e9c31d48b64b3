#pragma once
// The scene every node sees: grid, the two bodies and their materials. SI units.
#include <array>
#include <string>

#include "tribosim/grid.hpp"

namespace tribosim {

struct Material {
    std::string name;
    double youngs_modulus = 0.0;  // Pa
    double poisson_ratio = 0.0;   // -
    double hardness = 0.0;        // Pa (0: not given)
    double yield_stress = 0.0;    // Pa (0: not given)
    double conductivity = 0.0;    // W/(m K) (0: not given)
    double density = 0.0;         // kg/m^3
    double specific_heat = 0.0;   // J/(kg K)

    double thermal_diffusivity() const { return conductivity / (density * specific_heat); }  // m^2/s
    double plane_strain_modulus() const {                                                    // E / (1 - nu^2), Pa
        return youngs_modulus / (1.0 - poisson_ratio * poisson_ratio);
    }
};

struct Body {
    std::string name;
    Material material;
    double speed = 0.0;                // m/s, velocity of the surface along x in the contact frame
    double bulk_temperature = 293.15;  // K
};

struct Scene {
    Grid grid;
    std::array<Body, 2> bodies;  // bodies[0] is "body 1" (upper), bodies[1] "body 2" (lower)

    // 1/E* = (1 - nu1^2)/E1 + (1 - nu2^2)/E2  (Johnson 1985, eq. 4.22), Pa
    double composite_modulus() const;
    double sliding_speed() const { return bodies[0].speed - bodies[1].speed; }  // m/s (signed)
    // index (0 or 1) of the body of that name; throws std::out_of_range
    int body_index(const std::string& name) const;
};

}  // namespace tribosim
