#include "archard.hpp"

#include <algorithm>

namespace tribosim::wear {

ParameterSchema ArchardWear::schema() {
    return ParameterSchema()
        .number("coefficient", "m^2/N", "specific wear rate k, m^3 per N of load and m of sliding", std::nullopt, {0.0})
        .body("body", "body that receives the fraction `split` of the wear")
        .number("split", "1", "fraction of the worn volume given to `body`; the rest goes to the other body", 1.0,
                {0.0, 1.0})
        .number("track_length", "m", "track length over which a moving body's wear is spread (0: grid length)", 0.0,
                {0.0});
}

void ArchardWear::configure(const Params& params, const Scene& scene) {
    coefficient_ = params.number("coefficient");
    track_length_ = params.number("track_length");
    grid_ = scene.grid;
    if (track_length_ == 0.0) track_length_ = grid_.length_x();
    if (track_length_ < grid_.length_x())
        throw ParameterError("track_length", "must not be shorter than the grid along x");
    int worn;
    try {
        worn = scene.body_index(params.string("body"));
    } catch (const std::out_of_range&) {
        throw ParameterError("body", "no body named '" + params.string("body") + "'");
    }
    const double split = params.number("split");
    shares_.clear();
    for (int index : {worn, 1 - worn}) {
        const double fraction = index == worn ? split : 1.0 - split;
        if (fraction <= 0.0) continue;
        BodyShare share;
        share.field = "wear_depth." + scene.bodies[index].name;
        share.fraction = fraction;
        share.moving = scene.bodies[index].speed != 0.0;
        share.depth_at_start = grid_.zeros();
        shares_.push_back(std::move(share));
    }
    current_increment_ = -1;
    volume_at_start_ = 0.0;
    last_volume_increment_ = 0.0;
}

NodeIo ArchardWear::io() const {
    NodeIo io;
    io.reads = {"pressure"};
    for (const auto& share : shares_) io.writes.push_back(share.field);
    return io;
}

void ArchardWear::run(NodeContext& context) {
    const Field& pressure = context.field("pressure");
    const double sliding = context.sliding_increment();
    const int increment = context.increment();
    if (increment != current_increment_) {
        // A new increment starts from the depth worn so far; increment 0 (a new run) from none.
        for (auto& share : shares_) {
            if (increment == 0)
                share.depth_at_start.setZero();
            else
                share.depth_at_start = context.output(share.field);
        }
        volume_at_start_ = increment == 0 ? 0.0 : volume_at_start_ + last_volume_increment_;
        current_increment_ = increment;
    }

    const double volume_increment = coefficient_ * sliding * pressure.sum() * grid_.cell_area();
    line_load_ = pressure.colwise().sum() * grid_.dx;  // per grid line y_j: sum_i p dx
    double max_depth = 0.0;
    for (auto& share : shares_) {
        Field& depth = context.output(share.field);
        const double scale = share.fraction * coefficient_ * sliding;
        if (share.moving) {
            // Spread along the track: uniform in x, conserving the volume of each grid line.
            for (int i = 0; i < grid_.nx; ++i)
                depth.row(i) = share.depth_at_start.row(i) + scale / track_length_ * line_load_;
        } else {
            depth = share.depth_at_start + scale * pressure;
        }
        max_depth = std::max(max_depth, depth.maxCoeff());
    }
    last_volume_increment_ = volume_increment;

    context.set_scalar("wear_volume", volume_at_start_ + volume_increment);
    context.set_scalar("max_wear_depth", max_depth);
    context.set_scalar("wear_rate", coefficient_ * pressure.sum() * grid_.cell_area());  // dW/dS = k F
}

}  // namespace tribosim::wear

TRIBOSIM_PLUGIN(tribosim::wear::ArchardWear, "archard", "1.0.0",
                "local Archard wear dh = k p dS, given to one body or split between the two")
