// Subsurface stress of Hertz contacts from the analytic Hertz pressure (no contact solver):
// axis profiles against Johnson (1985) eq. 3.45 (point contact) and McEwen (1949) (line
// contact), the maximum principal shear, grid convergence, the FFT evaluation against a
// direct summation of the influence coefficients. (The FFT evaluation and friction are tested
// with the plugin: plugins/stress/love/tests/test_subsurface_fft.cpp.)
// Requirement: the stress.love plugin (plugins/stress/love/README.md) reproduces the Hertz
// subsurface field.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>

#include "tribosim/numerics/love_stress.hpp"

using namespace tribosim;
using namespace tribosim::numerics;

namespace {

constexpr double kNu = 0.3;
constexpr double kP0 = 1.0e9;  // Pa
constexpr double kA = 1.0e-4;  // m, contact radius or semi-width

// Cell-centre samples of p0 sqrt(1 - r^2/a^2) (point) or p0 sqrt(1 - x^2/b^2) (line).
Field hertz_pressure(const Grid& grid, bool line) {
    Field p = grid.zeros();
    for (int i = 0; i < grid.nx; ++i)
        for (int j = 0; j < grid.ny; ++j) {
            const double r2 = grid.x(i) * grid.x(i) + (line ? 0.0 : grid.y(j) * grid.y(j));
            p(i, j) = r2 < kA * kA ? kP0 * std::sqrt(1.0 - r2 / (kA * kA)) : 0.0;
        }
    return p;
}

// Johnson (1985) eq. 3.45, on the axis of a Hertz point contact.
struct AxisStress {
    double sigma_r, sigma_z;
};
AxisStress hertz_point_axis(double z) {
    const double zeta = z / kA;
    const double sigma_z = -kP0 / (1.0 + zeta * zeta);
    const double sigma_r = kP0 * (-(1.0 + kNu) * (1.0 - zeta * std::atan(1.0 / zeta)) + 0.5 / (1.0 + zeta * zeta));
    return {sigma_r, sigma_z};
}
// McEwen (1949), Johnson (1985) eq. 4.? / Fig. 4.6, under the centre of a Hertz line contact.
AxisStress hertz_line_axis(double z) {
    const double zeta = z / kA;
    const double root = std::sqrt(1.0 + zeta * zeta);
    return {-kP0 * ((1.0 + 2.0 * zeta * zeta) / root - 2.0 * zeta), -kP0 / root};
}

// Reference: direct summation of the influence coefficients at cell (i, j).
StressTensor direct_sum(const StressInfluence& pressure_influence, const StressInfluence* shear_influence,
                        const Grid& grid, const Field& pressure, const Field* shear, int i, int j) {
    double s[kStressComponents] = {};
    for (int k = 0; k < grid.nx; ++k)
        for (int l = 0; l < grid.ny; ++l)
            for (int c = 0; c < kStressComponents; ++c) {
                s[c] += pressure_influence(StressComponent(c), i - k, j - l) * pressure(k, l);
                if (shear) s[c] += (*shear_influence)(StressComponent(c), i - k, j - l) * (*shear)(k, l);
            }
    return {s[0], s[1], s[2], s[3], s[4], s[5]};
}

// Errors of the axis profile at z/a = 0.1 .. 2.0 relative to p0.
struct ProfileError {
    double sigma_z, sigma_r, tau1;
};
ProfileError point_axis_error(int n) {
    const Grid grid{n, n, 2.2 * kA / n, 2.2 * kA / n, Boundary::non_periodic};
    const Field p = hertz_pressure(grid, false);
    const int centre = (n - 1) / 2;  // n odd: a cell centre on the axis
    ProfileError e{0, 0, 0};
    for (int k = 1; k <= 20; ++k) {
        const double z = 0.1 * k * kA;
        const StressInfluence influence(grid, SurfaceLoad::pressure, z, kNu);
        const StressTensor s = direct_sum(influence, nullptr, grid, p, nullptr, centre, centre);
        const AxisStress ref = hertz_point_axis(z);
        e.sigma_z = std::max(e.sigma_z, std::abs(s.zz - ref.sigma_z) / kP0);
        e.sigma_r = std::max(e.sigma_r, std::abs(s.xx - ref.sigma_r) / kP0);
        e.tau1 =
            std::max(e.tau1, std::abs(principal_shear_stress(s) - 0.5 * std::abs(ref.sigma_z - ref.sigma_r)) / kP0);
    }
    return e;
}

}  // namespace

TEST_CASE("Hertz point contact: axis profile of sigma_z, sigma_r, tau1 (Johnson eq. 3.45)", "[subsurface][hertz]") {
    const ProfileError coarse = point_axis_error(33), medium = point_axis_error(65), fine = point_axis_error(129);
    std::printf(
        "Hertz point axis, max error / p0 for z/a = 0.1..2 (N = 33, 65, 129):\n"
        "  sigma_z %.2e %.2e %.2e\n  sigma_r %.2e %.2e %.2e\n  tau1    %.2e %.2e %.2e\n",
        coarse.sigma_z, medium.sigma_z, fine.sigma_z, coarse.sigma_r, medium.sigma_r, fine.sigma_r, coarse.tau1,
        medium.tau1, fine.tau1);
    // measured: 2.7e-5, 1.8e-5, 1.2e-5 at N = 129
    CHECK(fine.sigma_z < 1e-4);
    CHECK(fine.sigma_r < 1e-4);
    CHECK(fine.tau1 < 1e-4);
    // grid convergence: the error falls faster than N^-1.5 (measured about N^-2 ... N^-2.8)
    for (auto [c, f] : {std::pair{coarse.sigma_z, medium.sigma_z}, std::pair{medium.sigma_z, fine.sigma_z},
                        std::pair{coarse.sigma_r, medium.sigma_r}, std::pair{medium.sigma_r, fine.sigma_r},
                        std::pair{coarse.tau1, medium.tau1}, std::pair{medium.tau1, fine.tau1}})
        CHECK(f < c / std::pow(2.0, 1.5));
}

TEST_CASE("Hertz point contact: axis profile data for the validation figure", "[subsurface][hertz][figure]") {
    // Writes the profile for docs/figures/hertz_subsurface.py when TRIBOSIM_FIGURE_DATA names a file.
    const char* path = std::getenv("TRIBOSIM_FIGURE_DATA");
    if (path == nullptr) return;
    const int n = 65;
    const Grid grid{n, n, 2.2 * kA / n, 2.2 * kA / n, Boundary::non_periodic};
    const Field p = hertz_pressure(grid, false);
    std::ofstream out(path);
    out << "z_over_a,sigma_z,sigma_r,tau1,sigma_z_ref,sigma_r_ref,tau1_ref\n";
    for (int k = 1; k <= 60; ++k) {
        const double z = 0.05 * k * kA;
        const StressInfluence influence(grid, SurfaceLoad::pressure, z, kNu);
        const StressTensor s = direct_sum(influence, nullptr, grid, p, nullptr, 32, 32);
        const AxisStress ref = hertz_point_axis(z);
        out << z / kA << ',' << s.zz / kP0 << ',' << s.xx / kP0 << ',' << principal_shear_stress(s) / kP0 << ','
            << ref.sigma_z / kP0 << ',' << ref.sigma_r / kP0 << ',' << 0.5 * std::abs(ref.sigma_z - ref.sigma_r) / kP0
            << '\n';
    }
    REQUIRE(out.good());
}

TEST_CASE("Hertz point contact: maximum principal shear 0.31 p0 at 0.48 a (nu = 0.3)", "[subsurface][hertz]") {
    // analytic maximum of tau1 = |sigma_z - sigma_r| / 2 on the axis
    double best_ref = 0.0, depth_ref = 0.0;
    for (double zeta = 0.3; zeta < 0.7; zeta += 1e-4) {
        const AxisStress s = hertz_point_axis(zeta * kA);
        const double tau = 0.5 * std::abs(s.sigma_z - s.sigma_r);
        if (tau > best_ref) best_ref = tau, depth_ref = zeta * kA;
    }
    CHECK(best_ref / kP0 == Approx(0.31).margin(0.005));
    CHECK(depth_ref / kA == Approx(0.48).margin(0.01));
    const int n = 129;
    const Grid grid{n, n, 2.2 * kA / n, 2.2 * kA / n, Boundary::non_periodic};
    const Field p = hertz_pressure(grid, false);
    double best = 0.0, depth = 0.0;
    for (double zeta = 0.40; zeta <= 0.56 + 1e-9; zeta += 0.01) {
        const StressInfluence influence(grid, SurfaceLoad::pressure, zeta * kA, kNu);
        const double tau = principal_shear_stress(direct_sum(influence, nullptr, grid, p, nullptr, 64, 64));
        if (tau > best) best = tau, depth = zeta * kA;
    }
    std::printf("Hertz point: max tau1 = %.4f p0 at z = %.3f a (closed form %.4f p0 at %.4f a)\n", best / kP0,
                depth / kA, best_ref / kP0, depth_ref / kA);
    CHECK(best == Approx(best_ref).epsilon(2e-3));
    CHECK(std::abs(depth - depth_ref) <= 0.011 * kA);
}

TEST_CASE("Hertz line contact on a short periodic strip: McEwen profile, max tau1 = 0.30 p0 at 0.78 b",
          "[subsurface][hertz][line]") {
    const int n = 129;
    const double dx = 2.2 * kA / n;
    // 4 cells along the cylinder axis: a short strip of a long cylinder
    const Grid grid{n, 4, dx, dx, Boundary::line_contact};
    const Field p = hertz_pressure(grid, true);
    const int centre = (n - 1) / 2;
    double err_x = 0, err_z = 0, err_y = 0, best = 0, depth = 0;
    for (int k = 1; k <= 40; ++k) {
        const double z = 0.05 * k * kA;
        const StressInfluence influence(grid, SurfaceLoad::pressure, z, kNu);
        const StressTensor s = direct_sum(influence, nullptr, grid, p, nullptr, centre, 1);
        const AxisStress ref = hertz_line_axis(z);
        err_x = std::max(err_x, std::abs(s.xx - ref.sigma_r) / kP0);
        err_z = std::max(err_z, std::abs(s.zz - ref.sigma_z) / kP0);
        // plane strain: sigma_yy = nu (sigma_xx + sigma_zz)
        err_y = std::max(err_y, std::abs(s.yy - kNu * (ref.sigma_r + ref.sigma_z)) / kP0);
        const double tau = 0.5 * std::abs(s.xx - s.zz);
        if (tau > best) best = tau, depth = z;
    }
    std::printf(
        "Hertz line (N = %d, 4 cells along y): max error / p0 sigma_x %.2e sigma_y %.2e sigma_z %.2e; "
        "max tau1 = %.4f p0 at z = %.3f b\n",
        n, err_x, err_y, err_z, best / kP0, depth / kA);
    // measured: 1.0e-4, 2.6e-4, 3.0e-4
    CHECK(err_x < 1e-3);
    CHECK(err_y < 1e-3);
    CHECK(err_z < 1e-3);
    CHECK(best / kP0 == Approx(0.300).margin(0.003));
    CHECK(depth / kA == Approx(0.78).margin(0.03));
}
