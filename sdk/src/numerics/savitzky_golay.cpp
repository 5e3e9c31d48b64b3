#include "tribosim/numerics/savitzky_golay.hpp"

#include <Eigen/Dense>
#include <cmath>
#include <stdexcept>
#include <string>

namespace tribosim::numerics {

namespace {

// Mirror index without repeating the edge cell: -1 -> 1, n -> n - 2 (valid for |overhang| < n).
int mirror(int index, int n) {
    if (index < 0) return -index;
    if (index >= n) return 2 * (n - 1) - index;
    return index;
}

}  // namespace

SavitzkyGolay2d::SavitzkyGolay2d(int half_width, int order) : half_width_(half_width), order_(order) {
    if (half_width < 1)
        throw std::invalid_argument("Savitzky-Golay: half width must be >= 1, got " + std::to_string(half_width));
    if (order < 0) throw std::invalid_argument("Savitzky-Golay: order must be >= 0, got " + std::to_string(order));
    const int n = window();
    const long long terms = static_cast<long long>(order + 1) * (order + 2) / 2;
    if (terms > static_cast<long long>(n) * n)
        throw std::invalid_argument("Savitzky-Golay: order " + std::to_string(order) + " has " + std::to_string(terms) +
                                    " terms, more than the " + std::to_string(n * n) + " cells of the window");
    if (order > 2 * half_width)
        throw std::invalid_argument("Savitzky-Golay: order " + std::to_string(order) +
                                    " exceeds 2 w = " + std::to_string(2 * half_width) + " (singular fit)");

    // Design matrix on coordinates scaled by 1/w (the centre value does not depend on the scale;
    // the scaling keeps A well conditioned). Column 0 is the constant term, whose fitted value is
    // the value at the centre.
    Eigen::MatrixXd design(n * n, terms);
    for (int di = -half_width; di <= half_width; ++di)
        for (int dj = -half_width; dj <= half_width; ++dj) {
            const int row = (di + half_width) * n + dj + half_width;
            const double x = static_cast<double>(di) / half_width, y = static_cast<double>(dj) / half_width;
            int column = 0;
            for (int degree = 0; degree <= order; ++degree)
                for (int b = 0; b <= degree; ++b) {
                    const int a = degree - b;
                    design(row, column++) = std::pow(x, a) * std::pow(y, b);
                }
        }
    // c = A (A^T A)^-1 e0 = Q R^-T e0 with A = QR (Householder; no normal equations)
    const Eigen::HouseholderQR<Eigen::MatrixXd> qr(design);
    const Eigen::MatrixXd r = qr.matrixQR().topRows(terms).triangularView<Eigen::Upper>();
    Eigen::VectorXd unit = Eigen::VectorXd::Zero(terms);
    unit(0) = 1.0;
    const Eigen::VectorXd v = r.transpose().triangularView<Eigen::Lower>().solve(unit);
    Eigen::VectorXd padded = Eigen::VectorXd::Zero(n * n);
    padded.head(terms) = v;
    const Eigen::VectorXd weights = qr.householderQ() * padded;
    coefficients_.assign(weights.data(), weights.data() + weights.size());
}

void SavitzkyGolay2d::apply(const Field& in, Field& out) const {
    const int nx = static_cast<int>(in.rows()), ny = static_cast<int>(in.cols());
    if (window() > nx || window() > ny)
        throw std::invalid_argument("Savitzky-Golay: window of " + std::to_string(window()) +
                                    " cells is wider than the " + std::to_string(nx) + " x " + std::to_string(ny) +
                                    " grid");
    if (&in == &out) throw std::invalid_argument("Savitzky-Golay: output must not be the input");
    out.resize(nx, ny);
    const int w = half_width_, n = window();
    for (int i = 0; i < nx; ++i)
        for (int j = 0; j < ny; ++j) {
            const bool interior = i >= w && i < nx - w && j >= w && j < ny - w;
            double sum = 0.0;
            for (int di = -w; di <= w; ++di) {
                const double* weights = &coefficients_[static_cast<std::size_t>((di + w) * n)];
                const int row = interior ? i + di : mirror(i + di, nx);
                for (int dj = -w; dj <= w; ++dj) {
                    const int column = interior ? j + dj : mirror(j + dj, ny);
                    sum += weights[dj + w] * in(row, column);
                }
            }
            out(i, j) = sum;
        }
}

}  // namespace tribosim::numerics
