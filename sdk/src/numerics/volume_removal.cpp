#include "tribosim/numerics/volume_removal.hpp"

#include <algorithm>
#include <stdexcept>

namespace tribosim::numerics {

std::vector<double> layer_bottoms(const std::vector<double>& depths, const std::string& field) {
    std::vector<double> bottoms(depths.size());
    for (std::size_t k = 0; k < depths.size(); ++k) {
        if (depths[k] < 0.0 || (k > 0 && !(depths[k] > depths[k - 1])))
            throw std::invalid_argument(field + ": layer depths must be non-negative and increasing");
        if (k + 1 < depths.size())
            bottoms[k] = 0.5 * (depths[k] + depths[k + 1]);
        else if (k > 0)
            bottoms[k] = depths[k] + 0.5 * (depths[k] - depths[k - 1]);
        else
            bottoms[k] = 2.0 * depths[k];  // a single layer centred at depths[0]
    }
    return bottoms;
}

void SurfaceConnectedSet::find(int nx, int ny, int nz, const std::vector<unsigned char>& failed,
                               const std::vector<int>& surface_layer, const std::vector<unsigned char>& seed_allowed) {
    const std::size_t columns = static_cast<std::size_t>(nx) * ny;
    if (failed.size() < columns * nz || surface_layer.size() < columns || seed_allowed.size() < columns)
        throw std::invalid_argument("SurfaceConnectedSet: arrays smaller than the zone");
    nx_ = nx;
    ny_ = ny;
    const auto cuboid = [&](int i, int j, int k) { return (static_cast<std::size_t>(k) * nx + i) * ny + j; };
    member_.assign(columns * nz, 0);
    deepest_.assign(columns, -1);
    stack_.clear();
    for (int i = 0; i < nx; ++i)
        for (int j = 0; j < ny; ++j) {
            const std::size_t column = static_cast<std::size_t>(i) * ny + j;
            const int k = surface_layer[column];
            if (seed_allowed[column] == 0 || k < 0 || k >= nz || failed[cuboid(i, j, k)] == 0) continue;
            member_[cuboid(i, j, k)] = 1;
            stack_.push_back({i, j, k});
        }
    while (!stack_.empty()) {
        const auto [i, j, k] = stack_.back();
        stack_.pop_back();
        int& deepest = deepest_[static_cast<std::size_t>(i) * ny + j];
        deepest = std::max(deepest, k);
        const std::array<std::array<int, 3>, 6> neighbours = {
            {{i - 1, j, k}, {i + 1, j, k}, {i, j - 1, k}, {i, j + 1, k}, {i, j, k - 1}, {i, j, k + 1}}};
        for (const auto& [a, b, c] : neighbours) {
            if (a < 0 || a >= nx || b < 0 || b >= ny || c < 0 || c >= nz) continue;
            const std::size_t index = cuboid(a, b, c);
            if (member_[index] != 0 || failed[index] == 0) continue;
            member_[index] = 1;
            stack_.push_back({a, b, c});
        }
    }
}

}  // namespace tribosim::numerics
