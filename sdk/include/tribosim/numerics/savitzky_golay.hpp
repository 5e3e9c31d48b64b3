#pragma once
// Two-dimensional Savitzky-Golay smoothing of a surface field: the value at each cell is replaced
// by the centre value of the least-squares polynomial of total degree p fitted over a
// (2w+1) x (2w+1) window (Savitzky & Golay 1964, extended to two variables). Used to smooth the
// removed depth of the running-in wear model (thesis l.2113, l.2661).
#include <vector>

#include "tribosim/grid.hpp"

namespace tribosim::numerics {

class SavitzkyGolay2d {
public:
    // Coefficients for half width w (window 2w+1 cells along x and y) and order p (all terms
    // x^a y^b with a + b <= p). Throws std::invalid_argument for w < 1, p < 0, more terms than
    // window cells ((p+1)(p+2)/2 > (2w+1)^2) or p > 2w (x^(2w+1) is a combination of lower
    // powers on 2w+1 points, so the fit would be singular).
    SavitzkyGolay2d(int half_width, int order);

    int half_width() const { return half_width_; }
    int order() const { return order_; }
    int window() const { return 2 * half_width_ + 1; }
    // Weight of the cell at offset (di, dj) from the centre, |di|, |dj| <= w: the centre row of
    // (A^T A)^-1 A^T for the design matrix A of the window.
    double coefficient(int di, int dj) const {
        return coefficients_[static_cast<std::size_t>((di + half_width_) * window() + dj + half_width_)];
    }

    // out(i, j) = sum c(di, dj) in(i + di, j + dj), mirror padding at the edges (index -1 reads
    // index 1, n reads n - 2). `out` is resized to the shape of `in` and must not be `in`.
    // Throws std::invalid_argument when the window is wider than the grid along x or y.
    void apply(const Field& in, Field& out) const;

private:
    int half_width_;
    int order_;
    std::vector<double> coefficients_;  // row-major (2w+1) x (2w+1), di major
};

}  // namespace tribosim::numerics
