// surface.flat: a plane h = offset + slope_x (x - xc) + slope_y (y - yc), added to height.<body>.
#include "tribosim/numerics/surface_contribution.hpp"
#include "tribosim/sdk.hpp"

namespace {

class FlatSurface : public tribosim::SurfaceContribution {
public:
    static tribosim::ParameterSchema schema() {
        return tribosim::ParameterSchema()
            .body("body", "body whose height receives the plane")
            .number("offset", "m", "height of the plane at the centre (towards the counter body)", 0.0)
            .number("slope_x", "1", "tilt dh/dx (tangent of the tilt angle about the y axis)", 0.0, {-1.0, 1.0})
            .number("slope_y", "1", "tilt dh/dy (tangent of the tilt angle about the x axis)", 0.0, {-1.0, 1.0})
            .number_list("centre", "m", "point [x, y] about which the plane is tilted", std::vector<double>{0.0, 0.0});
    }

    void configure(const tribosim::Params& params, const tribosim::Scene& scene) override {
        configure_body(params, scene);
        tribosim::numerics::PlaneProfile plane;
        plane.offset = params.number("offset");
        plane.slope_x = params.number("slope_x");
        plane.slope_y = params.number("slope_y");
        plane.placement = placement(params);
        contribution_ = scene.grid.zeros();
        tribosim::numerics::add_plane(scene.grid, plane, contribution_);
    }
};

}  // namespace

TRIBOSIM_PLUGIN(FlatSurface, "flat", "1.0.0", "flat surface with optional tilt and offset")
