// Requirements (plugins/surface/measured/README.md, "Missing points" and "Form"): a harmonic fill
// reproduces a discrete-harmonic surface over an interior hole; nearest takes the nearest
// measured point in metres (anisotropic pixels); mean the mean. Form removal: a sphere or
// cylinder of radius R plus a roughness orthogonal to the fit returns R to 1e-6 and leaves the
// roughness; a polynomial of the fitted order is removed to rounding; missing points are skipped.
#include <catch2/catch.hpp>

#include <cmath>
#include <numbers>

#include "tribosim/errors.hpp"
#include "tribosim/numerics/topography_form.hpp"

using namespace tribosim;
using namespace tribosim::numerics;

namespace {

constexpr int kN = 128;
constexpr double kPixel = 1e-6;

double centred(int index) {
    return (index - 0.5 * (kN - 1)) * kPixel;
}

// Odd in x and in y about the field centre, with whole periods: orthogonal to every even-even
// and odd-even function, hence to the Jacobian of a centred sphere or cylinder fit.
double roughness(int i, int j) {
    const double length = kN * kPixel, amplitude = 50e-9;
    return amplitude * std::sin(2 * std::numbers::pi * 5 * centred(i) / length) *
           std::sin(2 * std::numbers::pi * 7 * centred(j) / length);
}

MissingMask none(Eigen::Index nx = kN, Eigen::Index ny = kN) {
    return MissingMask::Constant(nx, ny, false);
}

double max_difference(const Field& a, const Field& b) {
    return (a - b).cwiseAbs().maxCoeff();
}

}  // namespace

TEST_CASE("sphere form: radius to 1e-6, the roughness left", "[topography_form]") {
    for (const double sign : {1.0, -1.0}) {  // convex ball, concave cup
        const double radius = 5e-3;
        Field height(kN, kN), expected(kN, kN);
        for (int i = 0; i < kN; ++i)
            for (int j = 0; j < kN; ++j) {
                const double rho2 = centred(i) * centred(i) + centred(j) * centred(j);
                height(i, j) = 3e-6 + sign * (std::sqrt(radius * radius - rho2) - radius) + roughness(i, j);
                expected(i, j) = roughness(i, j);
            }
        const FormFit fit = remove_sphere(height, none(), kPixel, kPixel);
        INFO("sign " << sign << " radius " << fit.radius << " iterations " << fit.iterations);
        CHECK(std::abs(fit.radius / radius - 1.0) < 1e-6);
        CHECK(fit.convex == (sign > 0));
        CHECK(max_difference(height, expected) < 1e-6 * 50e-9);  // the roughness, to 1e-6 of its amplitude
    }
}

TEST_CASE("sphere off the centre, without roughness and with missing points: removed to rounding",
          "[topography_form]") {
    const double radius = 2e-3, x0 = 20e-6, y0 = -35e-6;
    Field height(kN, kN);
    MissingMask missing = none();
    for (int i = 0; i < kN; ++i)
        for (int j = 0; j < kN; ++j) {
            const double dx = centred(i) - x0, dy = centred(j) - y0;
            height(i, j) = std::sqrt(radius * radius - dx * dx - dy * dy);
            missing(i, j) = (i * 7 + j * 13) % 17 == 0;
        }
    const Field before = height;
    const FormFit fit = remove_sphere(height, missing, kPixel, kPixel);
    CHECK(std::abs(fit.radius / radius - 1.0) < 1e-9);
    CHECK(fit.rms_residual < 1e-15);
    for (int i = 0; i < kN; ++i)
        for (int j = 0; j < kN; ++j)
            if (missing(i, j)) CHECK(height(i, j) == before(i, j));  // skipped, untouched
}

TEST_CASE("cylinder form along x and y, with a tilt along the axis", "[topography_form]") {
    const double radius = 1e-3, tilt = 2e-3;
    for (const char axis : {'x', 'y'}) {
        Field height(kN, kN), expected(kN, kN);
        for (int i = 0; i < kN; ++i)
            for (int j = 0; j < kN; ++j) {
                const double along = axis == 'x' ? centred(i) : centred(j);
                const double across = axis == 'x' ? centred(j) : centred(i);
                height(i, j) = std::sqrt(radius * radius - across * across) + tilt * along + roughness(i, j);
                expected(i, j) = roughness(i, j);
            }
        const FormFit fit = remove_cylinder(height, none(), axis, kPixel, kPixel);
        INFO("axis " << axis);
        CHECK(std::abs(fit.radius / radius - 1.0) < 1e-6);
        CHECK(max_difference(height, expected) < 1e-6 * 50e-9);
    }
}

TEST_CASE("flat measurement: no sphere to fit", "[topography_form]") {
    Field height(kN, kN);
    for (int i = 0; i < kN; ++i)
        for (int j = 0; j < kN; ++j) height(i, j) = 1e-9 * centred(i) / kPixel;
    CHECK_THROWS_AS(remove_sphere(height, none(), kPixel, kPixel), InputError);
}

TEST_CASE("polynomial form of the fitted order is removed; a lower order leaves the rest", "[topography_form]") {
    const auto cubic = [](int i, int j) {
        const double x = i * 0.5e-6, y = j * 0.8e-6;
        return 1e-6 + 3e-3 * x - 2e-3 * y + 40 * x * x - 25 * x * y + 10 * y * y + 2e7 * x * x * x - 1e7 * x * y * y;
    };
    const int nx = 60, ny = 40;
    Field height(nx, ny);
    MissingMask missing = none(nx, ny);
    for (int i = 0; i < nx; ++i)
        for (int j = 0; j < ny; ++j) {
            height(i, j) = cubic(i, j);
            missing(i, j) = (i + 3 * j) % 11 == 0;
        }
    Field third = height, second = height;
    CHECK(remove_polynomial(third, missing, 3, 0.5e-6, 0.8e-6).rms_residual < 1e-12 * 1e-6);
    CHECK(remove_polynomial(second, missing, 2, 0.5e-6, 0.8e-6).rms_residual > 1e-9);
    // order 1 is the least-squares plane: a plane is removed exactly
    Field plane(nx, ny);
    for (int i = 0; i < nx; ++i)
        for (int j = 0; j < ny; ++j) plane(i, j) = 2e-6 + 1e-3 * i * 0.5e-6 - 4e-3 * j * 0.8e-6;
    CHECK(remove_polynomial(plane, none(nx, ny), 1, 0.5e-6, 0.8e-6).rms_residual < 1e-12 * 2e-6);
}

TEST_CASE("harmonic fill reproduces a discrete-harmonic surface over an interior hole", "[topography_form]") {
    // x^2 - y^2 and x y have a zero 5-point Laplacian for any dx, dy (and so do planes)
    const double dx = 0.8e-6, dy = 1.3e-6;
    const int nx = 50, ny = 40;
    Field exact(nx, ny);
    MissingMask missing = none(nx, ny);
    for (int i = 0; i < nx; ++i)
        for (int j = 0; j < ny; ++j) {
            const double x = i * dx, y = j * dy;
            exact(i, j) = 1e-6 + 2e-3 * x - 1e-3 * y + 3e2 * (x * x - y * y) + 5e2 * x * y;
            missing(i, j) = (i - 20) * (i - 20) + (j - 18) * (j - 18) < 100 || (i > 35 && i < 45 && j > 5 && j < 9);
        }
    Field height = exact;
    for (Eigen::Index k = 0; k < height.size(); ++k)
        if (missing(k)) height(k) = std::nan("");
    const FillReport report = fill_missing(height, missing, FillMethod::harmonic, dx, dy);
    CHECK(report.filled == static_cast<std::size_t>(missing.count()));
    CHECK(report.residual <= kHarmonicFillTolerance);
    CHECK(max_difference(height, exact) < 1e-9 * exact.cwiseAbs().maxCoeff());
}

TEST_CASE("nearest fill measures distance in metres; mean fill takes the mean", "[topography_form]") {
    const int nx = 9, ny = 9;
    Field height(nx, ny);
    for (int i = 0; i < nx; ++i)
        for (int j = 0; j < ny; ++j) height(i, j) = 1e-6 * (10 * i + j);
    MissingMask missing = none(nx, ny);
    missing(4, 4) = missing(5, 4) = true;
    // dy = 3 dx: (3, 4) at dx is nearer to (4, 4) than (4, 3) at 3 dx; (6, 4) is nearest to (5, 4)
    Field nearest = height;
    fill_missing(nearest, missing, FillMethod::nearest, 1e-6, 3e-6);
    CHECK(nearest(4, 4) == height(3, 4));
    CHECK(nearest(5, 4) == height(6, 4));
    // with dx = 3 dy the neighbours along y win
    nearest = height;
    fill_missing(nearest, missing, FillMethod::nearest, 3e-6, 1e-6);
    CHECK((nearest(4, 4) == height(4, 3) || nearest(4, 4) == height(4, 5)));
    Field mean = height;
    fill_missing(mean, missing, FillMethod::mean, 1e-6, 1e-6);
    const double expected = (height.sum() - height(4, 4) - height(5, 4)) / (nx * ny - 2);
    CHECK(mean(4, 4) == Approx(expected).epsilon(1e-14));
    CHECK(mean(5, 4) == mean(4, 4));
    MissingMask all = MissingMask::Constant(nx, ny, true);
    CHECK_THROWS_AS(fill_missing(mean, all, FillMethod::mean, 1e-6, 1e-6), InputError);
}
