#include "tribosim/numerics/chebyshev.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>

namespace tribosim::numerics {

namespace {

// sum_j c_j T_j(t) by Clenshaw's recurrence
template <class Coefficients>
double clenshaw(const Coefficients& c, double t) {
    double next = 0.0, after = 0.0;
    for (Eigen::Index j = c.size() - 1; j >= 1; --j) {
        const double current = 2.0 * t * next - after + c[j];
        after = next;
        next = current;
    }
    return t * next - after + c[0];
}

}  // namespace

double ChebyshevInterpolant2D::node(int a, int n) {
    return std::cos(std::numbers::pi * (a + 0.5) / n);
}

Eigen::VectorXd ChebyshevInterpolant2D::nodes(double x0, double x1, int n) {
    Eigen::VectorXd x(n);
    for (int a = 0; a < n; ++a) x[a] = 0.5 * (x0 + x1) + 0.5 * (x1 - x0) * node(a, n);
    return x;
}

namespace {

void check_rectangle(double x0, double x1, double y0, double y1, Eigen::Index nodes_x, Eigen::Index nodes_y) {
    if (!(x1 > x0) || !(y1 > y0) || nodes_x < 1 || nodes_y < 1)
        throw std::invalid_argument("ChebyshevInterpolant2D needs x1 > x0, y1 > y0 and at least one node per axis");
}

Eigen::MatrixXd sampled(const std::function<double(double, double)>& f, double x0, double x1, double y0, double y1,
                        int nodes_x, int nodes_y) {
    check_rectangle(x0, x1, y0, y1, nodes_x, nodes_y);
    const Eigen::VectorXd x = ChebyshevInterpolant2D::nodes(x0, x1, nodes_x);
    const Eigen::VectorXd y = ChebyshevInterpolant2D::nodes(y0, y1, nodes_y);
    Eigen::MatrixXd values(nodes_x, nodes_y);
    for (int a = 0; a < nodes_x; ++a)
        for (int b = 0; b < nodes_y; ++b) values(a, b) = f(x[a], y[b]);
    return values;
}

}  // namespace

ChebyshevInterpolant2D::ChebyshevInterpolant2D(const std::function<double(double, double)>& f, double x0, double x1,
                                               double y0, double y1, int nodes_x, int nodes_y)
    : ChebyshevInterpolant2D(sampled(f, x0, x1, y0, y1, nodes_x, nodes_y), x0, x1, y0, y1) {
}

ChebyshevInterpolant2D::ChebyshevInterpolant2D(const Eigen::MatrixXd& values, double x0, double x1, double y0,
                                               double y1)
    : x0_(x0), x1_(x1), y0_(y0), y1_(y1) {
    check_rectangle(x0, x1, y0, y1, values.rows(), values.cols());
    // T_j(t_a) = cos(j pi (a + 1/2) / n): discrete orthogonality gives c_j = (2 - [j = 0]) / n sum_a f_a T_j(t_a)
    const auto cosine_matrix = [](Eigen::Index n) {
        Eigen::MatrixXd t(n, n);  // (j, a)
        for (Eigen::Index j = 0; j < n; ++j)
            for (Eigen::Index a = 0; a < n; ++a)
                t(j, a) = (j == 0 ? 1.0 : 2.0) / static_cast<double>(n) *
                          std::cos(std::numbers::pi * static_cast<double>(j) * (static_cast<double>(a) + 0.5) /
                                   static_cast<double>(n));
        return t;
    };
    coefficients_ = cosine_matrix(values.rows()) * values * cosine_matrix(values.cols()).transpose();
}

double ChebyshevInterpolant2D::operator()(double x, double y) const {
    const double tx = (2.0 * x - x0_ - x1_) / (x1_ - x0_);
    const double ty = (2.0 * y - y0_ - y1_) / (y1_ - y0_);
    // Clenshaw along y for each x degree (no allocation: a fixed-size buffer for the usual sizes)
    constexpr Eigen::Index kStack = 64;
    const Eigen::Index nx = coefficients_.rows();
    double stack[kStack];
    Eigen::VectorXd heap;
    double* along_x = stack;
    if (nx > kStack) {
        heap.resize(nx);
        along_x = heap.data();
    }
    for (Eigen::Index j = 0; j < nx; ++j) along_x[j] = clenshaw(coefficients_.row(j), ty);
    return clenshaw(Eigen::Map<const Eigen::VectorXd>(along_x, nx), tx);
}

}  // namespace tribosim::numerics
