// Checks of the surface statistics numerics (sdk numerics/surface_statistics) on fields whose
// statistics are known in closed form: a two-level field and a periodic sinusoid.
#include <catch2/catch.hpp>

#include <cmath>
#include <numbers>

#include "tribosim/numerics/surface_statistics.hpp"

using namespace tribosim;

TEST_CASE("statistics numerics on fields with known statistics") {
    // a two-level field +a / -a: Ra = Rq = a, skewness 0, kurtosis 1
    Field square_wave(8, 6);
    for (int i = 0; i < 8; ++i)
        for (int j = 0; j < 6; ++j) square_wave(i, j) = ((i + j) % 2 == 0 ? 1.0 : -1.0) * 3e-7 + 1e-6;
    auto stats = numerics::surface_statistics(square_wave, 1e-6, 1e-6, true);
    REQUIRE(stats.mean == Approx(1e-6));
    REQUIRE(stats.ra == Approx(3e-7));
    REQUIRE(stats.rq == Approx(3e-7));
    REQUIRE(stats.skewness == Approx(0.0).margin(1e-12));
    REQUIRE(stats.kurtosis == Approx(1.0));
    REQUIRE(stats.max_peak_height == Approx(3e-7));
    REQUIRE(stats.max_valley_depth == Approx(3e-7));
    // central differences of a checkerboard vanish
    REQUIRE(stats.rms_slope_x == Approx(0.0).margin(1e-12));

    // periodic sinusoid along x: h = A sin(2 pi x / L), rms slope = 2 pi A / (L sqrt 2) times
    // the central-difference factor sin(k dx)/(k dx); ACF = cos(2 pi tau / L) falls to 1/e at
    // tau = L acos(1/e) / (2 pi)
    const int n = 64;
    const double dx = 1e-6, amplitude = 1e-7, length = n * dx;
    Field sinusoid(n, 4);
    for (int i = 0; i < n; ++i) sinusoid.row(i).setConstant(amplitude * std::sin(2 * std::numbers::pi * i / n));
    stats = numerics::surface_statistics(sinusoid, dx, dx, true);
    const double k = 2 * std::numbers::pi / length;
    REQUIRE(stats.rq == Approx(amplitude / std::sqrt(2.0)).epsilon(1e-12));
    REQUIRE(stats.ra == Approx(2 * amplitude / std::numbers::pi).epsilon(1e-3));  // discrete mean |sin|
    REQUIRE(stats.rms_slope_x == Approx(amplitude * k / std::sqrt(2.0) * std::sin(k * dx) / (k * dx)).epsilon(1e-12));
    REQUIRE(stats.rms_slope_y == Approx(0.0).margin(1e-15));
    // linear interpolation between lags of a cosine: error below dx^2 k / 8 relative ~ 1e-2
    REQUIRE(stats.correlation_length_x ==
            Approx(length * std::acos(std::exp(-1.0)) / (2 * std::numbers::pi)).epsilon(0.01));
    REQUIRE(std::isnan(stats.correlation_length_y));  // a constant along y never decorrelates
}
