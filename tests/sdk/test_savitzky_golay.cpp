// Checks of the 2-D Savitzky-Golay smoother (sdk numerics/savitzky_golay) against closed forms:
// exact reproduction of polynomials up to the order, unit DC gain, the 3x3 mean, the 5x5
// quadratic weights from orthogonal polynomials, the published 1-D 5-point quadratic weights
// (-3, 12, 17, 12, -3)/35, and conservation of the sum away from the edges.
#include <catch2/catch.hpp>

#include <cmath>
#include <stdexcept>

#include "tribosim/numerics/savitzky_golay.hpp"

using namespace tribosim;
using numerics::SavitzkyGolay2d;

namespace {

// sum over a, b with a + b <= degree of x^a y^b / (1 + a + 2 b): a full polynomial of that degree
double polynomial(double x, double y, int degree) {
    double value = 0.0;
    for (int a = 0; a <= degree; ++a)
        for (int b = 0; a + b <= degree; ++b) value += std::pow(x, a) * std::pow(y, b) / (1.0 + a + 2.0 * b);
    return value;
}

}  // namespace

TEST_CASE("Savitzky-Golay reproduces polynomials up to its order in the interior") {
    // coordinates scaled to O(1) so that 1e-12 is a meaningful absolute tolerance
    for (int w = 1; w <= 3; ++w)
        for (int p = 0; p <= 2 * w && (p + 1) * (p + 2) / 2 <= (2 * w + 1) * (2 * w + 1) && p <= 4; ++p) {
            const SavitzkyGolay2d filter(w, p);
            const int nx = 13, ny = 11;
            Field in(nx, ny), out;
            for (int i = 0; i < nx; ++i)
                for (int j = 0; j < ny; ++j) in(i, j) = polynomial(0.1 * (i - 6), 0.1 * (j - 5) + 0.05, p);
            filter.apply(in, out);
            double worst = 0.0;
            for (int i = w; i < nx - w; ++i)
                for (int j = w; j < ny - w; ++j) worst = std::max(worst, std::abs(out(i, j) - in(i, j)));
            INFO("w = " << w << ", p = " << p);
            CHECK(worst < 1e-12);
        }
}

TEST_CASE("Savitzky-Golay weights: unit DC gain, symmetry, 3x3 mean, 5x5 quadratic closed form") {
    for (int w = 1; w <= 4; ++w)
        for (int p = 0; p <= std::min(2 * w, 5); ++p) {
            const SavitzkyGolay2d filter(w, p);
            double sum = 0.0;
            for (int di = -w; di <= w; ++di)
                for (int dj = -w; dj <= w; ++dj) {
                    sum += filter.coefficient(di, dj);
                    // the window and the monomial set are symmetric under x -> -x, y -> -y, x <-> y
                    CHECK(filter.coefficient(-di, dj) == Approx(filter.coefficient(di, dj)).margin(1e-14));
                    CHECK(filter.coefficient(di, -dj) == Approx(filter.coefficient(di, dj)).margin(1e-14));
                    CHECK(filter.coefficient(dj, di) == Approx(filter.coefficient(di, dj)).margin(1e-14));
                }
            CHECK(sum == Approx(1.0).margin(1e-13));
        }
    // w = 1, p = 0 and p = 1: the linear terms vanish at the centre, so both are the 3x3 mean
    for (int p : {0, 1}) {
        const SavitzkyGolay2d filter(1, p);
        for (int di = -1; di <= 1; ++di)
            for (int dj = -1; dj <= 1; ++dj) CHECK(filter.coefficient(di, dj) == Approx(1.0 / 9.0).margin(1e-15));
    }
    // w = 2, p = 2: orthogonal basis 1, x, y, x^2 - 2, y^2 - 2, xy on {-2..2}^2 gives
    // c(x, y) = 1/25 - (x^2 + y^2 - 4)/35 (centre 27/175, corners -13/175)
    const SavitzkyGolay2d quadratic(2, 2);
    for (int di = -2; di <= 2; ++di)
        for (int dj = -2; dj <= 2; ++dj)
            CHECK(quadratic.coefficient(di, dj) == Approx(1.0 / 25.0 - (di * di + dj * dj - 4.0) / 35.0).margin(1e-15));
}

TEST_CASE("Savitzky-Golay on a field constant along y is the published 1-D filter") {
    // 1-D 5-point quadratic smoothing weights (-3, 12, 17, 12, -3)/35 (Savitzky & Golay 1964)
    const double one_d[5] = {-3.0 / 35.0, 12.0 / 35.0, 17.0 / 35.0, 12.0 / 35.0, -3.0 / 35.0};
    const SavitzkyGolay2d filter(2, 2);
    const int nx = 12, ny = 7;
    Field in(nx, ny), out;
    for (int i = 0; i < nx; ++i)
        for (int j = 0; j < ny; ++j) in(i, j) = std::sin(1.3 * i) + 0.1 * i * i * i;  // not a quadratic
    filter.apply(in, out);
    for (int i = 2; i < nx - 2; ++i) {
        double expected = 0.0;
        for (int d = -2; d <= 2; ++d) expected += one_d[d + 2] * in(i + d, 0);
        CHECK(std::abs(out(i, 0) - expected) < 1e-12);
        for (int j = 1; j < ny; ++j) CHECK(std::abs(out(i, j) - out(i, 0)) < 1e-12);  // still constant along y
    }
}

TEST_CASE("Savitzky-Golay conserves the sum of a field supported away from the edges") {
    // a spike and a patch: every cell the window carries them to lies inside the grid, so the
    // sum changes only by the rounding (DC gain 1); the mirror padding plays no part
    for (auto [w, p] : {std::pair{1, 1}, {2, 2}, {3, 2}, {3, 4}}) {
        const SavitzkyGolay2d filter(w, p);
        const int nx = 16, ny = 14;
        Field in = Field::Zero(nx, ny), out;
        in(w + 1, w + 1) = 2.0;  // w + 1 cells from the edges
        for (int i = 6; i < 10; ++i)
            for (int j = 5; j < 8; ++j) in(i, j) = 1.0 + 0.25 * i + 0.1 * j * j;
        filter.apply(in, out);
        INFO("w = " << w << ", p = " << p);
        CHECK(std::abs(out.sum() - in.sum()) < 1e-12 * in.sum());
        if (p >= 2) CHECK(out.minCoeff() < 0.0);   // negative outer weights undershoot next to a spike
        if (p <= 1) CHECK(out.minCoeff() >= 0.0);  // p <= 1 is the plain window mean
    }
}

TEST_CASE("Savitzky-Golay mirror padding reflects about the edge cell") {
    // mirroring a ramp about the edge cell makes it even there: the edge value of a p = 1 fit is
    // the mean of the reflected window, which differs from the ramp; interior cells are exact
    const SavitzkyGolay2d filter(1, 1);
    Field in(5, 5), out;
    for (int i = 0; i < 5; ++i)
        for (int j = 0; j < 5; ++j) in(i, j) = static_cast<double>(i);
    filter.apply(in, out);
    CHECK(out(0, 2) == Approx((1.0 + 0.0 + 1.0) / 3.0));  // rows -1, 0, 1 read 1, 0, 1
    CHECK(out(4, 2) == Approx((3.0 + 4.0 + 3.0) / 3.0));
    CHECK(out(2, 0) == Approx(2.0));  // along y the field is constant: mirroring changes nothing
}

TEST_CASE("Savitzky-Golay rejects impossible windows and orders") {
    CHECK_THROWS_AS(SavitzkyGolay2d(0, 0), std::invalid_argument);
    CHECK_THROWS_AS(SavitzkyGolay2d(2, -1), std::invalid_argument);
    CHECK_THROWS_AS(SavitzkyGolay2d(1, 3), std::invalid_argument);  // 10 terms > 9 cells
    CHECK_THROWS_AS(SavitzkyGolay2d(2, 5), std::invalid_argument);  // 21 terms <= 25 cells, but p > 2w
    CHECK_NOTHROW(SavitzkyGolay2d(2, 4));
    const SavitzkyGolay2d filter(2, 2);
    Field narrow = Field::Ones(4, 9), out;
    CHECK_THROWS_AS(filter.apply(narrow, out), std::invalid_argument);  // 5 cells wider than 4
    Field square = Field::Ones(5, 5);
    CHECK_THROWS_AS(filter.apply(square, square), std::invalid_argument);
    filter.apply(square, out);
    CHECK((out - 1.0).abs().maxCoeff() < 1e-14);  // DC gain 1, edges included
}
