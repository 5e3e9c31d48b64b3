#include "tribosim/numerics/topography_form.hpp"

#include <Eigen/Dense>
#include <Eigen/IterativeLinearSolvers>
#include <Eigen/Sparse>
#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <sstream>

#include "tribosim/errors.hpp"

namespace tribosim::numerics {
namespace {

std::size_t measured_count(const MissingMask& missing) {
    return static_cast<std::size_t>(missing.size() - missing.count());
}

FillReport fill_harmonic(Field& height, const MissingMask& missing, double dx, double dy) {
    const Eigen::Index nx = height.rows(), ny = height.cols();
    // unknown number of each missing point
    Eigen::Array<int, Eigen::Dynamic, Eigen::Dynamic> unknown =
        Eigen::Array<int, Eigen::Dynamic, Eigen::Dynamic>::Constant(nx, ny, -1);
    int count = 0;
    for (Eigen::Index j = 0; j < ny; ++j)
        for (Eigen::Index i = 0; i < nx; ++i)
            if (missing(i, j)) unknown(i, j) = count++;
    // 5-point Laplacian sum_q w_pq (h_p - h_q) = 0 with w = 1/dx^2, 1/dy^2; a neighbour outside
    // the field contributes nothing (zero flux across the edge). Symmetric positive definite as
    // every connected set of missing points borders a measured one.
    std::vector<Eigen::Triplet<double>> entries;
    entries.reserve(static_cast<std::size_t>(count) * 5);
    Eigen::VectorXd rhs = Eigen::VectorXd::Zero(count);
    const double wx = 1.0 / (dx * dx), wy = 1.0 / (dy * dy);
    for (Eigen::Index j = 0; j < ny; ++j)
        for (Eigen::Index i = 0; i < nx; ++i) {
            const int p = unknown(i, j);
            if (p < 0) continue;
            double diagonal = 0.0;
            const auto neighbour = [&](Eigen::Index a, Eigen::Index b, double w) {
                if (a < 0 || b < 0 || a >= nx || b >= ny) return;
                diagonal += w;
                if (unknown(a, b) >= 0)
                    entries.emplace_back(p, unknown(a, b), -w);
                else
                    rhs(p) += w * height(a, b);
            };
            neighbour(i - 1, j, wx);
            neighbour(i + 1, j, wx);
            neighbour(i, j - 1, wy);
            neighbour(i, j + 1, wy);
            entries.emplace_back(p, p, diagonal);
        }
    Eigen::SparseMatrix<double> laplacian(count, count);
    laplacian.setFromTriplets(entries.begin(), entries.end());
    Eigen::ConjugateGradient<Eigen::SparseMatrix<double>, Eigen::Lower | Eigen::Upper,
                             Eigen::IncompleteCholesky<double>>
        solver;
    solver.setTolerance(kHarmonicFillTolerance);
    solver.setMaxIterations(std::max(1000, 4 * count));
    solver.compute(laplacian);
    if (solver.info() != Eigen::Success)
        throw ConvergenceError("harmonic fill: the preconditioner of the Laplacian failed", 0, INFINITY);
    // a start from the mean of the measured points
    double mean = 0.0;
    for (Eigen::Index j = 0; j < ny; ++j)
        for (Eigen::Index i = 0; i < nx; ++i)
            if (!missing(i, j)) mean += height(i, j);
    mean /= static_cast<double>(measured_count(missing));
    const Eigen::VectorXd solution = solver.solveWithGuess(rhs, Eigen::VectorXd::Constant(count, mean));
    if (solver.info() != Eigen::Success || !(solver.error() <= kHarmonicFillTolerance)) {
        std::ostringstream message;
        message << "harmonic fill of " << count << " points did not reach the relative residual "
                << kHarmonicFillTolerance << " (" << solver.error() << " after " << solver.iterations()
                << " conjugate-gradient iterations)";
        throw ConvergenceError(message.str(), static_cast<int>(solver.iterations()), solver.error());
    }
    for (Eigen::Index j = 0; j < ny; ++j)
        for (Eigen::Index i = 0; i < nx; ++i)
            if (unknown(i, j) >= 0) height(i, j) = solution(unknown(i, j));
    return {static_cast<std::size_t>(count), static_cast<int>(solver.iterations()), solver.error()};
}

FillReport fill_nearest(Field& height, const MissingMask& missing, double dx, double dy) {
    const Eigen::Index nx = height.rows(), ny = height.cols();
    const double step = std::min(dx, dy);
    FillReport report;
    const Field source = height;
    for (Eigen::Index j = 0; j < ny; ++j)
        for (Eigen::Index i = 0; i < nx; ++i) {
            if (!missing(i, j)) continue;
            double best = INFINITY, value = 0.0;
            // rings of Chebyshev index radius r; a point beyond ring r is at least (r + 1) step away
            for (Eigen::Index r = 1; r < std::max(nx, ny); ++r) {
                for (Eigen::Index b = std::max<Eigen::Index>(0, j - r); b <= std::min(ny - 1, j + r); ++b)
                    for (Eigen::Index a = std::max<Eigen::Index>(0, i - r); a <= std::min(nx - 1, i + r); ++a) {
                        if (std::max(std::abs(a - i), std::abs(b - j)) != r || missing(a, b)) continue;
                        const double distance = std::hypot((a - i) * dx, (b - j) * dy);
                        if (distance < best) {
                            best = distance;
                            value = source(a, b);
                        }
                    }
                if (best <= (r + 1) * step) break;
            }
            height(i, j) = value;
            ++report.filled;
        }
    return report;
}

}  // namespace

FillReport fill_missing(Field& height, const MissingMask& missing, FillMethod method, double dx, double dy) {
    if (missing.rows() != height.rows() || missing.cols() != height.cols())
        throw std::invalid_argument("fill_missing: mask and heights differ in shape");
    if (missing.count() == 0) return {};
    if (measured_count(missing) == 0) throw InputError("", "no point is measured; nothing to fill from");
    switch (method) {
        case FillMethod::harmonic: return fill_harmonic(height, missing, dx, dy);
        case FillMethod::nearest: return fill_nearest(height, missing, dx, dy);
        case FillMethod::mean: {
            double mean = 0.0;
            for (Eigen::Index k = 0; k < height.size(); ++k)
                if (!missing(k)) mean += height(k);
            mean /= static_cast<double>(measured_count(missing));
            for (Eigen::Index k = 0; k < height.size(); ++k)
                if (missing(k)) height(k) = mean;
            return {static_cast<std::size_t>(missing.count()), 0, 0.0};
        }
    }
    return {};
}

namespace {

// Legendre polynomials P_0..P_order at u (Bonnet's recursion).
void legendre(double u, int order, double* values) {
    values[0] = 1.0;
    if (order >= 1) values[1] = u;
    for (int n = 1; n < order; ++n) values[n + 1] = ((2 * n + 1) * u * values[n] - n * values[n - 1]) / (n + 1);
}

double rms_measured(const Field& height, const MissingMask& missing) {
    double sum = 0.0;
    for (Eigen::Index k = 0; k < height.size(); ++k)
        if (!missing(k)) sum += height(k) * height(k);
    return std::sqrt(sum / static_cast<double>(measured_count(missing)));
}

struct Point {
    Eigen::Index i, j;
    double s, t, h;  // s along the axis (cylinder) / x (sphere), t across / y
};

// The points used by a fit, coordinates about the field centre (conditioning).
std::vector<Point> measured_points(const Field& height, const MissingMask& missing, double dx, double dy, bool swap) {
    const Eigen::Index nx = height.rows(), ny = height.cols();
    std::vector<Point> points;
    points.reserve(measured_count(missing));
    for (Eigen::Index j = 0; j < ny; ++j)
        for (Eigen::Index i = 0; i < nx; ++i)
            if (!missing(i, j)) {
                const double x = (i - 0.5 * (nx - 1)) * dx, y = (j - 0.5 * (ny - 1)) * dy;
                points.push_back({i, j, swap ? y : x, swap ? x : y, height(i, j)});
            }
    return points;
}

// Model value and gradient at one point for parameters p (4 entries); false if outside the
// domain of the circular section.
using Model = std::function<bool(const Point&, const Eigen::Vector4d&, double&, Eigen::Vector4d&)>;

double squared_residual(const std::vector<Point>& points, const Model& model, const Eigen::Vector4d& p) {
    double sum = 0.0, value = 0.0;
    Eigen::Vector4d gradient;
    for (const auto& point : points) {
        if (!model(point, p, value, gradient)) return INFINITY;
        sum += (point.h - value) * (point.h - value);
    }
    return sum;
}

// Gauss-Newton with step halving; stops when no parameter step changes the model by more than
// 1e-9 of the height norm (column-norm scaling: |dp_k| ||J_k|| <= 1e-9 ||h||), or when no
// decrease is left and the step is below 1e-7 of it (the rounding floor of the residual sum).
int gauss_newton(const std::vector<Point>& points, const Model& model, Eigen::Vector4d& p, const char* what) {
    double height_norm = 0.0;
    for (const auto& point : points) height_norm += point.h * point.h;
    height_norm = std::sqrt(height_norm);
    double current = squared_residual(points, model, p);
    if (!std::isfinite(current))
        throw InputError("form", std::string("the measurement is wider than the diameter of the ") + what +
                                     " the parabola fit suggests; not a " + what + " form");
    constexpr int kMaxIterations = 200;
    for (int iteration = 1; iteration <= kMaxIterations; ++iteration) {
        Eigen::Matrix4d normal = Eigen::Matrix4d::Zero();
        Eigen::Vector4d rhs = Eigen::Vector4d::Zero();
        double value = 0.0;
        Eigen::Vector4d gradient;
        for (const auto& point : points) {
            model(point, p, value, gradient);
            normal.noalias() += gradient * gradient.transpose();
            rhs += gradient * (point.h - value);
        }
        const Eigen::Vector4d scale = normal.diagonal().cwiseSqrt().cwiseMax(1e-300);
        const Eigen::Matrix4d scaled = scale.cwiseInverse().asDiagonal() * normal * scale.cwiseInverse().asDiagonal();
        Eigen::Vector4d step =
            scale.cwiseInverse().cwiseProduct(scaled.ldlt().solve(scale.cwiseInverse().cwiseProduct(rhs)));
        if (!step.allFinite())
            throw ConvergenceError(std::string(what) + " fit: singular normal equations", iteration, INFINITY);
        const double change = (step.cwiseAbs().cwiseProduct(scale)).maxCoeff();
        double trial = squared_residual(points, model, p + step);
        for (int halving = 0; halving < 40 && !(trial <= current); ++halving) {
            step *= 0.5;
            trial = squared_residual(points, model, p + step);
        }
        if (trial < current) {
            p += step;
            current = trial;
        } else if (change <= 1e-7 * height_norm) {
            return iteration;  // no decrease left within the rounding of the residual sum
        }
        if (change <= 1e-9 * height_norm || current == 0.0) return iteration;
    }
    throw ConvergenceError(std::string(what) + " fit did not settle in 200 Gauss-Newton iterations", kMaxIterations,
                           std::sqrt(current / points.size()));
}

// Parabola h ~ a + b s + c t + d q over the points, q = t^2 (cylinder) or s^2 + t^2 (sphere).
Eigen::Vector4d parabola(const std::vector<Point>& points, bool sphere) {
    Eigen::Matrix4d normal = Eigen::Matrix4d::Zero();
    Eigen::Vector4d rhs = Eigen::Vector4d::Zero();
    for (const auto& point : points) {
        const Eigen::Vector4d basis(1.0, point.s, point.t, point.t * point.t + (sphere ? point.s * point.s : 0.0));
        normal.noalias() += basis * basis.transpose();
        rhs += basis * point.h;
    }
    return normal.ldlt().solve(rhs);
}

FormFit fit_circular(Field& height, const MissingMask& missing, double dx, double dy, bool sphere, bool swap) {
    const char* what = sphere ? "sphere" : "cylinder";
    if (measured_count(missing) < 8) throw InputError("form", std::string("too few measured points to fit a ") + what);
    const auto points = measured_points(height, missing, dx, dy, swap);
    const Eigen::Vector4d parabolic = parabola(points, sphere);
    const double d = parabolic(3);
    const double extent = std::hypot(height.rows() * dx, height.cols() * dy);
    if (!(std::abs(d) * extent * 1e6 > 1.0))
        throw InputError("form", std::string("the measurement shows no curvature to fit a ") + what +
                                     " (radius above 10^6 times the field diagonal)");
    const double sigma = d < 0.0 ? 1.0 : -1.0;  // convex: the height falls away from the summit
    // Parameters: sphere (x0, y0, c, R); cylinder (t0, c, b, R), b the tilt along the axis.
    Eigen::Vector4d p;
    const double radius = 1.0 / (2.0 * std::abs(d));
    const double s0 = sphere ? -parabolic(1) / (2.0 * d) : 0.0, t0 = -parabolic(2) / (2.0 * d);
    const double apex = parabolic(0) - d * (s0 * s0 + t0 * t0);
    if (sphere)
        p << s0, t0, apex, radius;
    else
        p << t0, apex, parabolic(1), radius;
    // h = c + [b s] - sigma q / (R + S), S = sqrt(R^2 - q): the circle without cancellation
    const Model model = [sphere, sigma](const Point& point, const Eigen::Vector4d& q_p, double& value,
                                        Eigen::Vector4d& gradient) {
        const double R = q_p(3);
        const double ds = sphere ? point.s - q_p(0) : 0.0, dt = point.t - (sphere ? q_p(1) : q_p(0));
        const double q = ds * ds + dt * dt;
        const double S2 = R * R - q;
        if (!(R > 0.0) || !(S2 > 0.0)) return false;
        const double S = std::sqrt(S2);
        const double c = sphere ? q_p(2) : q_p(1);
        value = c - sigma * q / (R + S) + (sphere ? 0.0 : q_p(2) * point.s);
        const double d_radius = sigma * q / (S * (R + S));
        if (sphere)
            gradient << sigma * ds / S, sigma * dt / S, 1.0, d_radius;
        else
            gradient << sigma * dt / S, 1.0, point.s, d_radius;
        return true;
    };
    FormFit fit;
    fit.iterations = gauss_newton(points, model, p, what);
    fit.radius = p(3);
    fit.convex = sigma > 0.0;
    double value = 0.0;
    Eigen::Vector4d gradient;
    for (const auto& point : points) {
        model(point, p, value, gradient);
        height(point.i, point.j) = point.h - value;
    }
    fit.rms_residual = rms_measured(height, missing);
    return fit;
}

}  // namespace

FormFit remove_polynomial(Field& height, const MissingMask& missing, int order, double dx, double dy) {
    (void)dx;
    (void)dy;  // Legendre products on the index range are a basis of the same polynomials in x, y
    if (order < 1 || order > 10) throw std::invalid_argument("remove_polynomial: order outside 1..10");
    const Eigen::Index nx = height.rows(), ny = height.cols();
    std::vector<std::pair<int, int>> terms;
    for (int total = 0; total <= order; ++total)
        for (int a = total; a >= 0; --a) terms.emplace_back(a, total - a);
    const auto m = static_cast<Eigen::Index>(terms.size());
    if (measured_count(missing) < static_cast<std::size_t>(m))
        throw InputError("form_order", "fewer measured points than polynomial terms (" + std::to_string(m) + ")");
    // P_a(u_i) and P_b(v_j) tabulated once per row and column
    // column i holds P_0..P_order at u_i (column-major: contiguous)
    Eigen::MatrixXd pu(order + 1, nx), pv(order + 1, ny);
    for (Eigen::Index i = 0; i < nx; ++i) legendre(nx > 1 ? 2.0 * i / (nx - 1) - 1.0 : 0.0, order, pu.col(i).data());
    for (Eigen::Index j = 0; j < ny; ++j) legendre(ny > 1 ? 2.0 * j / (ny - 1) - 1.0 : 0.0, order, pv.col(j).data());
    Eigen::MatrixXd normal = Eigen::MatrixXd::Zero(m, m);
    Eigen::VectorXd rhs = Eigen::VectorXd::Zero(m), basis(m);
    const auto fill_basis = [&](Eigen::Index i, Eigen::Index j) {
        for (Eigen::Index k = 0; k < m; ++k) basis(k) = pu(terms[k].first, i) * pv(terms[k].second, j);
    };
    for (Eigen::Index j = 0; j < ny; ++j)
        for (Eigen::Index i = 0; i < nx; ++i) {
            if (missing(i, j)) continue;
            fill_basis(i, j);
            normal.selfadjointView<Eigen::Lower>().rankUpdate(basis);
            rhs += basis * height(i, j);
        }
    const Eigen::VectorXd coefficients = normal.selfadjointView<Eigen::Lower>().ldlt().solve(rhs);
    for (Eigen::Index j = 0; j < ny; ++j)
        for (Eigen::Index i = 0; i < nx; ++i) {
            if (missing(i, j)) continue;
            fill_basis(i, j);
            height(i, j) -= basis.dot(coefficients);
        }
    FormFit fit;
    fit.rms_residual = rms_measured(height, missing);
    return fit;
}

FormFit remove_cylinder(Field& height, const MissingMask& missing, char axis, double dx, double dy) {
    if (axis != 'x' && axis != 'y') throw std::invalid_argument("remove_cylinder: axis must be 'x' or 'y'");
    return fit_circular(height, missing, dx, dy, false, axis == 'y');
}

FormFit remove_sphere(Field& height, const MissingMask& missing, double dx, double dy) {
    return fit_circular(height, missing, dx, dy, true, false);
}

}  // namespace tribosim::numerics
