#pragma once
// Missing points and form of a measured topography (topography_formats.hpp): filling the
// points the instrument did not measure, and least-squares removal of a polynomial, cylinder or
// sphere form. Coordinates are x = i dx, y = j dy (m); every fit uses the measured points only.
#include <string>
#include <vector>

#include "tribosim/grid.hpp"
#include "tribosim/numerics/topography_formats.hpp"

namespace tribosim::numerics {

enum class FillMethod {
    harmonic,  // discrete Laplace equation over the missing points, measured points fixed
    nearest,   // the nearest measured point (Euclidean distance in metres)
    mean,      // the mean of the measured points
};

// Relative residual ||r|| / ||b|| at which the harmonic fill (conjugate gradients on the
// 5-point Laplacian, zero-flux at the edges of the field) stops.
inline constexpr double kHarmonicFillTolerance = 1e-12;

struct FillReport {
    std::size_t filled = 0;  // points filled
    int iterations = 0;      // conjugate-gradient iterations (harmonic)
    double residual = 0.0;   // relative residual reached (harmonic)
};

// Fills height(i, j) wherever missing(i, j). Throws InputError("", ...) if no point is measured
// and ConvergenceError if the harmonic fill does not reach kHarmonicFillTolerance.
FillReport fill_missing(Field& height, const MissingMask& missing, FillMethod method, double dx, double dy);

struct FormFit {
    double radius = 0.0;        // cylinder, sphere: fitted radius, m (0 for a polynomial)
    bool convex = true;         // cylinder, sphere: summit up (centre below the surface)
    double rms_residual = 0.0;  // rms of the measured heights after removal, m
    int iterations = 0;         // Gauss-Newton iterations (cylinder, sphere)
};

// Subtracts the least-squares polynomial of total degree `order` in x and y (Legendre products
// P_a(u) P_b(v), a + b <= order, on the field scaled to [-1, 1]^2, for conditioning).
// order 1 is the plane. Missing points are left as they are.
FormFit remove_polynomial(Field& height, const MissingMask& missing, int order, double dx, double dy);

// Subtracts the least-squares cylinder h = c + b s - sigma (t - t0)^2 / (R + sqrt(R^2 - (t - t0)^2))
// with its axis along `axis` ('x': s = x, t = y; 'y': s = y, t = x), i.e. the exact circular
// section written without cancellation; parameters t0, c, b (tilt along the axis) and R;
// sigma = +1 for a convex cylinder. Gauss-Newton from the parabola fit. Throws InputError("form",
// ...) if the measurement shows no curvature or is wider than the fitted diameter, and
// ConvergenceError if the iteration does not settle.
FormFit remove_cylinder(Field& height, const MissingMask& missing, char axis, double dx, double dy);

// Subtracts the least-squares sphere h = c - sigma rho^2 / (R + sqrt(R^2 - rho^2)),
// rho^2 = (x - x0)^2 + (y - y0)^2; parameters x0, y0, c, R. As remove_cylinder otherwise.
FormFit remove_sphere(Field& height, const MissingMask& missing, double dx, double dy);

}  // namespace tribosim::numerics
