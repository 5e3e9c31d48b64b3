// SubsurfaceStress (sdk numerics) evaluated by FFT: equal to the direct summation of the
// influence coefficients, and the effect of friction q = mu p on the Hertz subsurface field
// (Hamilton 1983: the von Mises maximum moves up and reaches the surface for mu > ~0.3).
// Requirement: plugins/stress/love/README.md, validation table.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdio>
#include <random>
#include <tuple>

#include "tribosim/numerics/love_stress.hpp"

using namespace tribosim;
using namespace tribosim::numerics;

namespace {

constexpr double kNu = 0.3;
constexpr double kP0 = 1.0e9;  // Pa
constexpr double kA = 1.0e-4;  // m

Field hertz_pressure(const Grid& grid) {
    Field p = grid.zeros();
    for (int i = 0; i < grid.nx; ++i)
        for (int j = 0; j < grid.ny; ++j) {
            const double r2 = grid.x(i) * grid.x(i) + grid.y(j) * grid.y(j);
            p(i, j) = r2 < kA * kA ? kP0 * std::sqrt(1.0 - r2 / (kA * kA)) : 0.0;
        }
    return p;
}

StressTensor direct_sum(const StressInfluence& pressure_influence, const StressInfluence& shear_influence,
                        const Grid& grid, const Field& pressure, const Field& shear, int i, int j) {
    double s[kStressComponents] = {};
    for (int k = 0; k < grid.nx; ++k)
        for (int l = 0; l < grid.ny; ++l)
            for (int c = 0; c < kStressComponents; ++c)
                s[c] += pressure_influence(StressComponent(c), i - k, j - l) * pressure(k, l) +
                        shear_influence(StressComponent(c), i - k, j - l) * shear(k, l);
    return {s[0], s[1], s[2], s[3], s[4], s[5]};
}

}  // namespace

TEST_CASE("FFT evaluation equals the direct summation of the influence coefficients", "[subsurface]") {
    std::mt19937 random(7);
    std::uniform_real_distribution<double> uniform(0.0, 1.0);
    for (Boundary boundary : {Boundary::non_periodic, Boundary::line_contact}) {
        const Grid grid{12, 10, 1e-6, 1.5e-6, boundary};
        Field p = grid.zeros(), q = grid.zeros();
        for (int i = 0; i < grid.nx; ++i)
            for (int j = 0; j < grid.ny; ++j) p(i, j) = 1e9 * uniform(random), q(i, j) = 3e8 * uniform(random);
        const std::vector<double> depths{0.0, 0.7e-6, 3e-6};
        SubsurfaceStress stress(grid, depths, kNu);
        std::array<VolumeField, kStressComponents> volumes;
        stress.compute(p, &q, volumes);
        for (std::size_t k = 0; k < depths.size(); ++k) {
            const StressInfluence pi(grid, SurfaceLoad::pressure, depths[k], kNu);
            const StressInfluence qi(grid, SurfaceLoad::shear_x, depths[k], kNu);
            for (auto [i, j] : {std::pair{0, 0}, std::pair{5, 7}, std::pair{11, 9}, std::pair{3, 2}}) {
                const StressTensor ref = direct_sum(pi, qi, grid, p, q, i, j);
                for (int c = 0; c < kStressComponents; ++c) {
                    INFO(to_string(boundary) << " depth " << depths[k] << " component " << c);
                    CHECK(volumes[c].layers[k](i, j) == Approx(ref[c]).margin(1e-6 * 1e9));
                }
            }
        }
    }
}

TEST_CASE("friction moves the maximum von Mises stress towards the surface", "[subsurface][friction]") {
    const int n = 64;
    const Grid grid{n, n, 2.2 * kA / n, 2.2 * kA / n, Boundary::non_periodic};
    const Field p = hertz_pressure(grid);
    std::vector<double> depths;
    for (int k = 0; k <= 30; ++k) depths.push_back(0.025 * k * kA);
    SubsurfaceStress stress(grid, depths, kNu);
    std::array<VolumeField, kStressComponents> volumes;
    auto max_von_mises = [&](double mu) {
        const Field q = mu * p;
        stress.compute(p, &q, volumes);
        double best = 0.0, depth = 0.0, x = 0.0;
        for (std::size_t k = 0; k < depths.size(); ++k)
            for (int i = 0; i < n; ++i)
                for (int j = 0; j < n; ++j) {
                    StressTensor s;
                    s.xx = volumes[0].layers[k](i, j), s.yy = volumes[1].layers[k](i, j);
                    s.zz = volumes[2].layers[k](i, j), s.xy = volumes[3].layers[k](i, j);
                    s.xz = volumes[4].layers[k](i, j), s.yz = volumes[5].layers[k](i, j);
                    const double v = von_mises_stress(s);
                    if (v > best) best = v, depth = depths[k], x = grid.x(i);
                }
        std::printf("mu = %.1f: max von Mises %.4f p0 at z = %.3f a, x = %.3f a\n", mu, best / kP0, depth / kA, x / kA);
        return std::tuple{best, depth, x};
    };
    const auto [vm0, z0, x0] = max_von_mises(0.0);
    const auto [vm2, z2, x2] = max_von_mises(0.2);
    const auto [vm4, z4, x4] = max_von_mises(0.4);
    // frictionless: von Mises maximum 0.62 p0 at 0.48 a (Johnson 1985, Fig. 3.9 / Hamilton 1983)
    CHECK(vm0 / kP0 == Approx(0.62).margin(0.01));
    CHECK(z0 / kA == Approx(0.48).margin(0.05));
    CHECK(std::abs(x0) < 0.05 * kA);
    CHECK(vm2 > vm0);
    CHECK(z2 < z0);
    CHECK(z2 > 0.0);  // mu = 0.2: still below the surface
    CHECK(vm4 > vm2);
    CHECK(z4 == 0.0);  // mu = 0.4: at the surface
    CHECK(x4 < 0.0);   // behind the centre, where the traction adds tension to sigma_xx
}
