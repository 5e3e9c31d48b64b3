#pragma once
// Tensor-product Chebyshev interpolation of a smooth function of two variables on a rectangle
// (Trefethen, Approximation Theory and Approximation Practice, 2013, ch. 3-4): f is sampled at
// the n_x x n_y Chebyshev points of the first kind, x_a = cos(pi (a + 1/2) / n_x) mapped onto
// [x0, x1]; the coefficients of p(x, y) = sum_jk c_jk T_j(x) T_k(y) follow from the discrete
// cosine sums, and p is evaluated by Clenshaw's recurrence in each variable. p interpolates f at
// the nodes and reproduces polynomials of degree < n_x in x and < n_y in y exactly; for a function
// analytic on the rectangle the error falls geometrically with n.
#include <Eigen/Core>
#include <functional>

namespace tribosim::numerics {

class ChebyshevInterpolant2D {
public:
    // Throws std::invalid_argument for an empty or inverted rectangle or fewer than one node.
    ChebyshevInterpolant2D(const std::function<double(double x, double y)>& f, double x0, double x1, double y0,
                           double y1, int nodes_x, int nodes_y);
    // from the values at the nodes, values(a, b) = f(x_a, y_b) (nodes_x x nodes_y), e.g. stored ones
    ChebyshevInterpolant2D(const Eigen::MatrixXd& values, double x0, double x1, double y0, double y1);
    // the nodes x_a (a = 0 .. n - 1) of n first-kind points on [x0, x1]
    static Eigen::VectorXd nodes(double x0, double x1, int n);

    // p(x, y); outside the rectangle the polynomial is extrapolated (see contains)
    double operator()(double x, double y) const;
    bool contains(double x, double y) const { return x >= x0_ && x <= x1_ && y >= y0_ && y <= y1_; }
    // the node t_a in [-1, 1] of n first-kind points, a = 0 .. n - 1
    static double node(int a, int n);
    const Eigen::MatrixXd& coefficients() const { return coefficients_; }

private:
    double x0_, x1_, y0_, y1_;
    Eigen::MatrixXd coefficients_;  // c_jk, j along x
};

}  // namespace tribosim::numerics
