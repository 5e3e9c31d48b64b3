#include "tribosim/numerics/surface_processing.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <vector>

namespace tribosim::numerics {
namespace {

// Overlap weights of output cells of width `out` with input cells of width `in` (1-D):
// for each output cell the list of (input index, overlap / out).
struct Weight {
    int index;
    double weight;
};

std::vector<std::vector<Weight>> box_weights(int n_in, double in, double out) {
    const int n_out = static_cast<int>(std::floor(n_in * in / out * (1.0 + 1e-12)));
    std::vector<std::vector<Weight>> weights(n_out);
    for (int o = 0; o < n_out; ++o) {
        const double lower = o * out, upper = (o + 1) * out;
        const int first = std::max(0, static_cast<int>(std::floor(lower / in)));
        const int last = std::min(n_in - 1, static_cast<int>(std::ceil(upper / in)) - 1);
        for (int k = first; k <= last; ++k) {
            const double overlap = std::min(upper, (k + 1) * in) - std::max(lower, k * in);
            if (overlap > 1e-12 * in) weights[o].push_back({k, overlap / out});
        }
        // rounding of the cell edges: make the weights of a cell sum to one exactly
        double total = 0.0;
        for (const auto& w : weights[o]) total += w.weight;
        for (auto& w : weights[o]) w.weight /= total;
    }
    return weights;
}

}  // namespace

std::array<double, 3> remove_plane(Field& height, double dx, double dy) {
    const Eigen::Index nx = height.rows(), ny = height.cols();
    // Normal equations of the 3-parameter fit, accumulated about the field centre for
    // conditioning, then shifted back to cell (0, 0).
    const double cx = 0.5 * (nx - 1) * dx, cy = 0.5 * (ny - 1) * dy;
    Eigen::Matrix3d normal = Eigen::Matrix3d::Zero();
    Eigen::Vector3d rhs = Eigen::Vector3d::Zero();
    for (Eigen::Index i = 0; i < nx; ++i)
        for (Eigen::Index j = 0; j < ny; ++j) {
            const Eigen::Vector3d basis(1.0, i * dx - cx, j * dy - cy);
            normal += basis * basis.transpose();
            rhs += basis * height(i, j);
        }
    const Eigen::Vector3d coefficients = normal.ldlt().solve(rhs);
    for (Eigen::Index i = 0; i < nx; ++i)
        for (Eigen::Index j = 0; j < ny; ++j)
            height(i, j) -= coefficients(0) + coefficients(1) * (i * dx - cx) + coefficients(2) * (j * dy - cy);
    return {coefficients(0) - coefficients(1) * cx - coefficients(2) * cy, coefficients(1), coefficients(2)};
}

double remove_mean(Field& height) {
    const double mean = height.mean();
    height -= mean;
    return mean;
}

Field moving_average_resample(const Field& height, double dx_in, double dy_in, double dx_out, double dy_out) {
    if (dx_out < dx_in * (1.0 - 1e-9) || dy_out < dy_in * (1.0 - 1e-9))
        throw std::invalid_argument(
            "moving-average resampling needs an output pixel at least as large as the input pixel");
    const auto weights_x = box_weights(static_cast<int>(height.rows()), dx_in, dx_out);
    const auto weights_y = box_weights(static_cast<int>(height.cols()), dy_in, dy_out);
    // separable: first along y for every input row, then along x
    Field along_y = Field::Zero(height.rows(), static_cast<Eigen::Index>(weights_y.size()));
    for (Eigen::Index i = 0; i < height.rows(); ++i)
        for (std::size_t o = 0; o < weights_y.size(); ++o) {
            double sum = 0.0;
            for (const auto& w : weights_y[o]) sum += w.weight * height(i, w.index);
            along_y(i, static_cast<Eigen::Index>(o)) = sum;
        }
    Field result = Field::Zero(static_cast<Eigen::Index>(weights_x.size()), along_y.cols());
    for (std::size_t o = 0; o < weights_x.size(); ++o)
        for (const auto& w : weights_x[o]) result.row(static_cast<Eigen::Index>(o)) += w.weight * along_y.row(w.index);
    return result;
}

Field periodic_tile(const Field& source, int nx, int ny, int offset_i, int offset_j) {
    const auto mx = static_cast<int>(source.rows()), my = static_cast<int>(source.cols());
    if (mx == 0 || my == 0) throw std::invalid_argument("periodic_tile: empty source");
    Field result(nx, ny);
    for (int i = 0; i < nx; ++i) {
        const int si = ((i + offset_i) % mx + mx) % mx;
        for (int j = 0; j < ny; ++j) result(i, j) = source(si, ((j + offset_j) % my + my) % my);
    }
    return result;
}

}  // namespace tribosim::numerics
