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

TEST_CASE("1-D power spectra and gradient statistics of a sinusoid (closed forms)") {
    // h = A sin(2 pi m i / nx) along x, constant along y, periodic
    const int nx = 64, ny = 12, m = 4;
    const double amplitude = 0.3e-6, dx = 1.5e-6, dy = 2e-6;
    Field height(nx, ny);
    for (int i = 0; i < nx; ++i)
        for (int j = 0; j < ny; ++j) height(i, j) = amplitude * std::sin(2.0 * std::numbers::pi * m * i / nx);

    const numerics::PowerSpectrum along_x = numerics::axis_power_spectrum(height, dx, dy, 0);
    REQUIRE(along_x.wavenumber.size() == nx / 2);
    const double dq = 2.0 * std::numbers::pi / (nx * dx);
    CHECK(along_x.wavenumber[m - 1] == Approx(m * dq).epsilon(1e-14));
    double power = 0.0;
    for (double c : along_x.density) power += c * dq;
    CHECK(power == Approx(amplitude * amplitude / 2.0).epsilon(1e-12));                        // Parseval: the variance
    CHECK(along_x.density[m - 1] * dq == Approx(amplitude * amplitude / 2.0).epsilon(1e-12));  // all in one line
    // every line along y is constant: no power
    const numerics::PowerSpectrum along_y = numerics::axis_power_spectrum(height, dx, dy, 1);
    for (double c : along_y.density) CHECK(std::abs(c) < 1e-40);
    CHECK_THROWS(numerics::axis_power_spectrum(height, dx, dy, 2));

    // central differences of the sinusoid: hx = a cos(phase) with a = A sin(k dx) / dx
    const double k = 2.0 * std::numbers::pi * m / (nx * dx);
    const double a = amplitude * std::sin(k * dx) / dx;
    const numerics::GradientStatistics gradient = numerics::gradient_statistics(height, dx, dy, true);
    CHECK(gradient.rms_gradient == Approx(a / std::sqrt(2.0)).epsilon(1e-12));
    // Sdr = mean sqrt(1 + a^2 cos^2) - 1 = (2 / pi) sqrt(1 + a^2) E(a / sqrt(1 + a^2)) - 1
    const double sdr =
        2.0 / std::numbers::pi * std::sqrt(1.0 + a * a) * std::comp_ellint_2(a / std::sqrt(1.0 + a * a)) - 1.0;
    CHECK(gradient.developed_area_ratio == Approx(sdr).epsilon(1e-9));
    CHECK(gradient.developed_area_ratio == Approx(a * a / 4.0).epsilon(0.01));  // small slopes
    // a non-periodic field uses the interior cells only: a plane has its exact gradient
    Field plane(nx, ny);
    for (int i = 0; i < nx; ++i)
        for (int j = 0; j < ny; ++j) plane(i, j) = 0.01 * i * dx + 0.02 * j * dy;
    const numerics::GradientStatistics tilted = numerics::gradient_statistics(plane, dx, dy, false);
    CHECK(tilted.rms_gradient == Approx(std::hypot(0.01, 0.02)).epsilon(1e-12));
    CHECK(tilted.developed_area_ratio == Approx(std::sqrt(1.0 + 0.01 * 0.01 + 0.02 * 0.02) - 1.0).epsilon(1e-10));
}
