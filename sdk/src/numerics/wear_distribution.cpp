#include "tribosim/numerics/wear_distribution.hpp"

#include <stdexcept>

#include "tribosim/errors.hpp"

namespace tribosim::numerics {

std::vector<WearShare> wear_shares(const Scene& scene, const std::string& worn, double split, const std::string& prefix,
                                   const std::string& parameter) {
    int index;
    try {
        index = scene.body_index(worn);
    } catch (const std::out_of_range&) {
        throw ParameterError(parameter, "no body named '" + worn + "'");
    }
    std::vector<WearShare> shares;
    for (int body : {index, 1 - index}) {
        const double fraction = body == index ? split : 1.0 - split;
        if (fraction <= 0.0) continue;
        shares.push_back({.field = prefix + scene.bodies[body].name,
                          .fraction = fraction,
                          .moving = scene.bodies[body].speed != 0.0});
    }
    return shares;
}

void add_wear(Field& depth, const Field& local, double scale, const WearShare& share, double track_length,
              const Grid& grid, Field& line_buffer) {
    if (share.moving) {
        line_buffer = local.colwise().sum() * grid.dx;  // sum_i local(x_i, y_j) dx per grid line y_j
        for (int i = 0; i < grid.nx; ++i) depth.row(i) += scale / track_length * line_buffer;
    } else {
        depth += scale * local;
    }
}

}  // namespace tribosim::numerics
