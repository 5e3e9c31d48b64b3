#include "tribosim/numerics/surface_contribution.hpp"

#include <cmath>
#include <stdexcept>

#include "tribosim/errors.hpp"
#include "tribosim/numerics/surface_statistics.hpp"

namespace tribosim {

SurfaceContribution::~SurfaceContribution() = default;

NodeIo SurfaceContribution::io() const {
    NodeIo io;
    io.adds = {"height." + body_};
    return io;
}

void SurfaceContribution::run(NodeContext& context) {
    Field& height = context.output("height." + body_);
    if (height.rows() != contribution_.rows() || height.cols() != contribution_.cols())
        throw std::logic_error("surface contribution does not match the grid (configure not called?)");
    height += contribution_;
    if (!statistics_) return;
    const Grid& grid = context.scene().grid;
    const auto stats = numerics::surface_statistics(contribution_, grid.dx, grid.dy, statistics_periodic_);
    context.set_scalar("ra", stats.ra);
    context.set_scalar("rq", stats.rq);
    context.set_scalar("skewness", stats.skewness);
    context.set_scalar("kurtosis", stats.kurtosis);
    context.set_scalar("rms_slope_x", stats.rms_slope_x);
    context.set_scalar("rms_slope_y", stats.rms_slope_y);
    if (std::isfinite(stats.correlation_length_x))
        context.set_scalar("correlation_length_x", stats.correlation_length_x);
    if (std::isfinite(stats.correlation_length_y))
        context.set_scalar("correlation_length_y", stats.correlation_length_y);
    context.set_scalar("max_peak_height", stats.max_peak_height);
    context.set_scalar("max_valley_depth", stats.max_valley_depth);
}

void SurfaceContribution::configure_body(const Params& params, const Scene& scene, const std::string& name) {
    body_ = params.string(name);
    try {
        scene.body_index(body_);
    } catch (const std::out_of_range&) {
        throw ParameterError(name, "no body named '" + body_ + "' in the scene (bodies: '" + scene.bodies[0].name +
                                       "', '" + scene.bodies[1].name + "')");
    }
}

numerics::Placement SurfaceContribution::placement(const Params& params, const std::string& name) {
    const auto& values = params.number_list(name);
    if (values.size() != 2) throw ParameterError(name, "needs two values [x, y] (m)");
    return {values[0], values[1]};
}

}  // namespace tribosim
