// surface.cylinder: axis along y (the line-contact direction); h = -x^2/(2R) or the exact circle.
#include <cmath>
#include <string>

#include "tribosim/numerics/surface_contribution.hpp"
#include "tribosim/sdk.hpp"

namespace {

class CylinderSurface : public tribosim::SurfaceContribution {
public:
    static tribosim::ParameterSchema schema() {
        return tribosim::ParameterSchema()
            .body("body", "body whose height receives the cylinder")
            .number("radius", "m", "cylinder radius R (axis along y)", std::nullopt, {0.0, INFINITY, true})
            .string("profile", "parabolic (x^2/2R) or exact (circular section)", "parabolic", {"parabolic", "exact"})
            .number_list("centre", "m", "axis position [x, y]; y has no effect", std::vector<double>{0.0, 0.0});
    }

    void configure(const tribosim::Params& params, const tribosim::Scene& scene) override {
        configure_body(params, scene);
        tribosim::numerics::QuadricProfile profile;
        profile.radius_x = params.number("radius");
        profile.radius_y = INFINITY;
        profile.exact = params.string("profile") == "exact";
        profile.placement = placement(params);
        if (profile.exact && tribosim::numerics::max_distance_from_apex(scene.grid, profile) > profile.radius_x)
            throw tribosim::ParameterError(
                "radius", "the grid reaches beyond the cylinder (distance from the axis " +
                              std::to_string(tribosim::numerics::max_distance_from_apex(scene.grid, profile)) +
                              " m > R)");
        contribution_ = scene.grid.zeros();
        tribosim::numerics::add_quadric_profile(scene.grid, profile, contribution_);
    }
};

}  // namespace

TRIBOSIM_PLUGIN(CylinderSurface, "cylinder", "1.0.0",
                "cylinder with its axis along y (line contact), parabolic or exact")
