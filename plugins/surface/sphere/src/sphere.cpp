// surface.sphere: h = -(r^2)/(2R) (parabolic, Hertz) or -(R - sqrt(R^2 - r^2)) (exact sphere).
#include <string>

#include "tribosim/numerics/surface_contribution.hpp"
#include "tribosim/sdk.hpp"

namespace {

class SphereSurface : public tribosim::SurfaceContribution {
public:
    static tribosim::ParameterSchema schema() {
        return tribosim::ParameterSchema()
            .body("body", "body whose height receives the sphere")
            .number("radius", "m", "radius of curvature R", std::nullopt, {0.0, INFINITY, true})
            .string("profile", "parabolic (Hertz, r^2/2R) or exact (circular section)", "parabolic",
                    {"parabolic", "exact"})
            .number_list("centre", "m", "apex position [x, y]", std::vector<double>{0.0, 0.0});
    }

    void configure(const tribosim::Params& params, const tribosim::Scene& scene) override {
        configure_body(params, scene);
        tribosim::numerics::QuadricProfile profile;
        profile.radius_x = profile.radius_y = params.number("radius");
        profile.exact = params.string("profile") == "exact";
        profile.placement = placement(params);
        if (profile.exact && tribosim::numerics::max_distance_from_apex(scene.grid, profile) > profile.radius_x)
            throw tribosim::ParameterError(
                "radius", "the grid reaches beyond the sphere (distance from the apex " +
                              std::to_string(tribosim::numerics::max_distance_from_apex(scene.grid, profile)) +
                              " m > R)");
        contribution_ = scene.grid.zeros();
        tribosim::numerics::add_quadric_profile(scene.grid, profile, contribution_);
    }
};

}  // namespace

TRIBOSIM_PLUGIN(SphereSurface, "sphere", "1.0.0", "sphere (point contact), parabolic or exact")
