#pragma once
// Removal of failed material from a zone of depth layers below the surface (wear laws that take
// out the volume that fails and reaches the surface: wear.severe_adhesive, wear.plastic_strain).
#include <array>
#include <cstddef>
#include <string>
#include <vector>

namespace tribosim::numerics {

// Bottoms of the depth layers centred at `depths` (non-negative, increasing): the midpoints
// between centres, the last layer as deep below its centre as its upper half (a single layer:
// twice its centre depth). Throws std::invalid_argument("<field>: ...") for other depths.
std::vector<double> layer_bottoms(const std::vector<double>& depths, const std::string& field);

// One past the last layer of the run first, first + 1, ... < nz of layers for which failed(k)
// holds (first when failed(first) does not hold): the run of failed layers that starts at the
// surface layer `first` of a column.
template <class Failed>
int failed_run_end(int first, int nz, Failed&& failed) {
    while (first < nz && failed(first)) ++first;
    return first;
}

// The 6-connected set of failed cuboids that contains a failed surface cuboid: the particle
// that breaks the surface. Cuboid (i, j, k) is stored at (k nx + i) ny + j; columns at i ny + j.
// The work arrays are kept between calls (no allocation once the sizes are reached).
class SurfaceConnectedSet {
public:
    // failed: per cuboid, nonzero where the cuboid failed (and is still material);
    // surface_layer: per column, the first cuboid below the current surface (nz: none);
    // seed_allowed: per column, nonzero where the set may start at the surface.
    // Connectivity does not wrap around the grid edges.
    void find(int nx, int ny, int nz, const std::vector<unsigned char>& failed, const std::vector<int>& surface_layer,
              const std::vector<unsigned char>& seed_allowed);
    // per column: the deepest cuboid of the set, -1 where the set does not reach the column
    const std::vector<int>& deepest() const { return deepest_; }
    bool contains(int i, int j, int k) const { return member_[(static_cast<std::size_t>(k) * nx_ + i) * ny_ + j] != 0; }

private:
    int nx_ = 0, ny_ = 0;
    std::vector<unsigned char> member_;
    std::vector<int> deepest_;
    std::vector<std::array<int, 3>> stack_;
};

}  // namespace tribosim::numerics
