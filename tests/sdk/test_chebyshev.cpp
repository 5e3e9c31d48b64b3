// numerics/chebyshev: the tensor-product interpolant reproduces polynomials of degree < n exactly,
// interpolates at its nodes, and converges geometrically for an analytic function.
#include <catch2/catch.hpp>

#include <cmath>
#include <stdexcept>

#include "tribosim/numerics/chebyshev.hpp"

using tribosim::numerics::ChebyshevInterpolant2D;

TEST_CASE("a Chebyshev interpolant reproduces polynomials of lower degree", "[chebyshev]") {
    const auto f = [](double x, double y) { return 1.0 - 2.0 * x + 3.0 * x * x * x * y * y - 0.5 * std::pow(y, 4); };
    const ChebyshevInterpolant2D p(f, -1.5, 2.0, 0.5, 3.0, 4, 5);  // degrees 3 in x, 4 in y
    double largest = 0.0;
    for (double x = -1.5; x <= 2.0; x += 0.17)
        for (double y = 0.5; y <= 3.0; y += 0.13) largest = std::max(largest, std::abs(p(x, y) - f(x, y)));
    CHECK(largest < 1e-12);
    CHECK(p.contains(2.0, 3.0));
    CHECK_FALSE(p.contains(2.01, 1.0));
    // one degree short in x: no longer exact
    const ChebyshevInterpolant2D q(f, -1.5, 2.0, 0.5, 3.0, 3, 5);
    CHECK(std::abs(q(0.3, 1.0) - f(0.3, 1.0)) > 1e-3);
}

TEST_CASE("a Chebyshev interpolant converges geometrically for an analytic function", "[chebyshev]") {
    const auto f = [](double x, double y) { return std::exp(x) * std::cos(2.0 * y) / (3.0 + x * y); };
    double previous = 1.0;
    for (const int n : {4, 8, 12, 16}) {
        const ChebyshevInterpolant2D p(f, -1.0, 1.0, 0.0, 1.0, n, n);
        double largest = 0.0;
        for (int a = 0; a < n; ++a)  // at the nodes it interpolates
            for (int b = 0; b < n; ++b) {
                const double x = ChebyshevInterpolant2D::node(a, n);
                const double y = 0.5 + 0.5 * ChebyshevInterpolant2D::node(b, n);
                CHECK(p(x, y) == Approx(f(x, y)).epsilon(1e-13));
            }
        for (double x = -1.0; x <= 1.0; x += 0.037)
            for (double y = 0.0; y <= 1.0; y += 0.041) largest = std::max(largest, std::abs(p(x, y) - f(x, y)));
        INFO("n = " << n << ": largest error " << largest);
        CHECK(largest < 0.05 * previous);  // at least a factor 20 per 4 nodes
        previous = largest;
    }
    CHECK(previous < 1e-11);
}

TEST_CASE("a Chebyshev interpolant rejects an empty rectangle", "[chebyshev]") {
    const auto f = [](double x, double y) { return x + y; };
    CHECK_THROWS_AS(ChebyshevInterpolant2D(f, 1.0, 1.0, 0.0, 1.0, 4, 4), std::invalid_argument);
    CHECK_THROWS_AS(ChebyshevInterpolant2D(f, 0.0, 1.0, 0.0, 1.0, 0, 4), std::invalid_argument);
}
