#pragma once
// Adaptive Simpson quadrature for tests: an evaluation independent of the Gauss-Kronrod code
// under test, used as the reference of the heat-source integrals.
#include <cmath>
#include <functional>

namespace tribosim::testing {

inline double simpson(const std::function<double(double)>& f, double a, double b, double tolerance, int depth = 50) {
    std::function<double(double, double, double, double, double, double, int, double)> recurse =
        [&](double lo, double hi, double f_lo, double f_mid, double f_hi, double whole, int level, double tol) {
            const double mid = 0.5 * (lo + hi);
            const double left_mid = f(0.5 * (lo + mid)), right_mid = f(0.5 * (mid + hi));
            const double left = (mid - lo) / 6.0 * (f_lo + 4.0 * left_mid + f_mid);
            const double right = (hi - mid) / 6.0 * (f_mid + 4.0 * right_mid + f_hi);
            if (level <= 0 || std::abs(left + right - whole) <= 15.0 * tol)
                return left + right + (left + right - whole) / 15.0;
            return recurse(lo, mid, f_lo, left_mid, f_mid, left, level - 1, 0.5 * tol) +
                   recurse(mid, hi, f_mid, right_mid, f_hi, right, level - 1, 0.5 * tol);
        };
    const double f_a = f(a), f_b = f(b), f_m = f(0.5 * (a + b));
    return recurse(a, b, f_a, f_m, f_b, (b - a) / 6.0 * (f_a + 4.0 * f_m + f_b), depth, tolerance);
}

}  // namespace tribosim::testing
