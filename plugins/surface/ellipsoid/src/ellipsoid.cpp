// surface.ellipsoid: elliptic paraboloid h = -(x^2/(2 Rx) + y^2/(2 Ry)) (barrel, crowned roller).
#include <cmath>

#include "tribosim/numerics/surface_contribution.hpp"
#include "tribosim/sdk.hpp"

namespace {

class EllipsoidSurface : public tribosim::SurfaceContribution {
public:
    static tribosim::ParameterSchema schema() {
        return tribosim::ParameterSchema()
            .body("body", "body whose height receives the profile")
            .number("radius_x", "m", "radius of curvature Rx in the x-z plane", std::nullopt, {0.0, INFINITY, true})
            .number("radius_y", "m", "radius of curvature Ry in the y-z plane", std::nullopt, {0.0, INFINITY, true})
            .number_list("centre", "m", "apex position [x, y]", std::vector<double>{0.0, 0.0});
    }

    void configure(const tribosim::Params& params, const tribosim::Scene& scene) override {
        configure_body(params, scene);
        tribosim::numerics::QuadricProfile profile;
        profile.radius_x = params.number("radius_x");
        profile.radius_y = params.number("radius_y");
        profile.placement = placement(params);
        contribution_ = scene.grid.zeros();
        tribosim::numerics::add_quadric_profile(scene.grid, profile, contribution_);
    }
};

}  // namespace

TRIBOSIM_PLUGIN(EllipsoidSurface, "ellipsoid", "1.0.0",
                "elliptic paraboloid with radii Rx, Ry (barrel / crowned roller)")
