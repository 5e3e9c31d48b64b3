// Checks of the eigenstrain influence numerics (sdk numerics/eigenstrain) against independent
// closed forms: potential theory identities, Gauss quadrature of the point kernels, the Kelvin
// nucleus of strain, the laterally unbounded layer, force balance and Betti reciprocity with the
// Boussinesq point load.
#include <catch2/catch.hpp>

#include <cmath>
#include <numbers>

#include "tribosim/numerics/convolution.hpp"
#include "tribosim/numerics/eigenstrain.hpp"
#include "tribosim/numerics/love_stress.hpp"

using namespace tribosim;
using namespace tribosim::numerics;

namespace {

constexpr double pi = std::numbers::pi;

// d^2 (1/r) / dx_k dx_l and d^4 r / dx_i dx_j dx_k dx_l of a point, written out independently.
double point_phi(const double x[3], int k, int l) {
    const double r2 = x[0] * x[0] + x[1] * x[1] + x[2] * x[2];
    const double r = std::sqrt(r2);
    return (3.0 * x[k] * x[l] - (k == l ? r2 : 0.0)) / (r2 * r2 * r);
}
double point_psi(const double x[3], int i, int j, int k, int l) {
    const double r = std::sqrt(x[0] * x[0] + x[1] * x[1] + x[2] * x[2]);
    const double n[3] = {x[0] / r, x[1] / r, x[2] / r};
    auto d = [](int a, int b) { return a == b ? 1.0 : 0.0; };
    const double deltas = d(i, j) * d(k, l) + d(i, k) * d(j, l) + d(i, l) * d(j, k);
    const double mixed = d(i, j) * n[k] * n[l] + d(i, k) * n[j] * n[l] + d(i, l) * n[j] * n[k] + d(j, k) * n[i] * n[l] +
                         d(j, l) * n[i] * n[k] + d(k, l) * n[i] * n[j];
    return (-deltas + 3.0 * mixed - 15.0 * n[i] * n[j] * n[k] * n[l]) / (r * r * r);
}

// 6-point Gauss-Legendre on [-1, 1]
const double gauss_x[6] = {-0.9324695142031521, -0.6612093864662645, -0.2386191860831969,
                           0.2386191860831969,  0.6612093864662645,  0.9324695142031521};
const double gauss_w[6] = {0.1713244923791704, 0.3607615730398486, 0.4679139345726910,
                           0.4679139345726910, 0.3607615730398486, 0.1713244923791704};

// Surface displacement (into the body) at (x, y) of unit pressure on the cell 2a x 2b centred at 0
// (Love 1929; antiderivative x ln(y + rho) + y ln(x + rho) of 1/rho).
double patch_displacement(double x, double y, double a, double b, double youngs, double nu) {
    auto log_plus = [](double v, double rho) {  // ln(v + rho) without cancellation for v < 0
        return v >= 0 ? std::log(v + rho) : std::log((rho * rho - v * v) / (rho - v));
    };
    auto g = [&](double u, double v) {
        const double rho = std::hypot(u, v);
        return u * log_plus(v, rho) + v * log_plus(u, rho);
    };
    const double integral = g(x + a, y + b) - g(x - a, y + b) - g(x + a, y - b) + g(x - a, y - b);
    return (1.0 - nu * nu) / (pi * youngs) * integral;
}

// Boussinesq: unit normal point force into the body at the origin (Johnson 1985, eq. 3.21 in
// Cartesian form; tensile positive), stress per N.
SymmetricTensor point_force_stress(double x, double y, double z, double nu) {
    const double r2 = x * x + y * y, r = std::sqrt(r2);
    const double big_r = std::sqrt(r2 + z * z), big_r3 = big_r * big_r * big_r, big_r5 = big_r3 * big_r * big_r;
    const double c = 1.0 / (2 * pi);
    const double a = (1 - z / big_r) / (r2 * r2);  // (1 - z/R) / r^4
    (void)r;
    return {c * ((1 - 2 * nu) * ((x * x - y * y) * a + y * y * z / (r2 * big_r3)) - 3 * z * x * x / big_r5),
            c * ((1 - 2 * nu) * ((y * y - x * x) * a + x * x * z / (r2 * big_r3)) - 3 * z * y * y / big_r5),
            -3 * c * z * z * z / big_r5,
            c * ((1 - 2 * nu) * (2 * x * y * a - x * y * z / (r2 * big_r3)) - 3 * x * y * z / big_r5),
            -3 * c * x * z * z / big_r5,
            -3 * c * y * z * z / big_r5};
}

// Unit pressure on the cell 2a x 2b: the point-force stress integrated by 6 x 6 Gauss points
// (adequate at depths z >~ a / 2; used for reference only).
PatchStressFunction gauss_patch_stress(double a, double b, double nu) {
    return [=](double x, double y, double z) {
        SymmetricTensor total{};
        for (int i = 0; i < 6; ++i)
            for (int j = 0; j < 6; ++j) {
                const auto s = point_force_stress(x - a * gauss_x[i], y - b * gauss_x[j], z, nu);
                for (std::size_t c = 0; c < 6; ++c) total[c] += gauss_w[i] * gauss_w[j] * a * b * s[c];
            }
        return total;
    };
}

}  // namespace

TEST_CASE("cuboid potentials: Poisson equation and cube centre") {
    const double hx = 1.0, hy = 0.7, hz = 0.4;
    const double inside[3] = {0.3, -0.2, 0.1};
    const double outside[3] = {1.6, 0.9, -0.8};
    for (const double* point : {inside, outside}) {
        const auto p = cuboid_potentials(point[0], point[1], point[2], hx, hy, hz);
        const double laplacian = p.phi_derivative(0, 0) + p.phi_derivative(1, 1) + p.phi_derivative(2, 2);
        CHECK(laplacian == Approx(point == inside ? -4.0 * pi : 0.0).margin(1e-12));
    }
    const auto cube = cuboid_potentials(0.0 + 1e-13, 1e-13, 1e-13, 1.0, 1.0, 1.0);
    CHECK(cube.phi_derivative(0, 0) == Approx(-4.0 * pi / 3.0).epsilon(1e-10));
    CHECK(cube.phi_derivative(0, 1) == Approx(0.0).margin(1e-10));
}

TEST_CASE("cuboid potentials agree with Gauss quadrature of the point kernels") {
    const double hx = 0.5, hy = 0.8, hz = 0.3;
    const double point[3] = {1.3, -1.7, 1.1};
    const auto closed = cuboid_potentials(point[0], point[1], point[2], hx, hy, hz);
    int checked = 0;
    for (int i = 0; i < 3; ++i)
        for (int j = i; j < 3; ++j)
            for (int k = j; k < 3; ++k)
                for (int l = k; l < 3; ++l) {
                    double quadrature = 0.0;
                    for (int a = 0; a < 6; ++a)
                        for (int b = 0; b < 6; ++b)
                            for (int c = 0; c < 6; ++c) {
                                const double x[3] = {point[0] - hx * gauss_x[a], point[1] - hy * gauss_x[b],
                                                     point[2] - hz * gauss_x[c]};
                                quadrature +=
                                    gauss_w[a] * gauss_w[b] * gauss_w[c] * hx * hy * hz * point_psi(x, i, j, k, l);
                            }
                    INFO("Psi," << i << j << k << l);
                    CHECK(closed.psi_derivative(i, j, k, l) == Approx(quadrature).epsilon(1e-6).margin(1e-9));
                    ++checked;
                }
    CHECK(checked == 15);
    for (int k = 0; k < 3; ++k)
        for (int l = 0; l < 3; ++l) {
            double quadrature = 0.0;
            for (int a = 0; a < 6; ++a)
                for (int b = 0; b < 6; ++b)
                    for (int c = 0; c < 6; ++c) {
                        const double x[3] = {point[0] - hx * gauss_x[a], point[1] - hy * gauss_x[b],
                                             point[2] - hz * gauss_x[c]};
                        quadrature += gauss_w[a] * gauss_w[b] * gauss_w[c] * hx * hy * hz * point_phi(x, k, l);
                    }
            CHECK(closed.phi_derivative(k, l) == Approx(quadrature).epsilon(1e-6).margin(1e-9));
        }
}

TEST_CASE("infinite space: dilatation inside any cuboid and the far field of the nucleus of strain") {
    const double nu = 0.3, youngs = 210e9;
    const double e = 1e-3;
    const SymmetricTensor dilatation{e, e, e, 0, 0, 0};
    // inside: trace of the total strain e (1 + nu) / (1 - nu) for any shape (Eshelby)
    const auto inside = infinite_space_strain(dilatation, 0.2, -0.1, 0.05, 1.0, 0.6, 0.3, nu);
    CHECK(inside[0] + inside[1] + inside[2] == Approx(e * (1 + nu) / (1 - nu)).epsilon(1e-10));
    // far field of a centre of dilatation: sigma = 2 mu A (delta / r^3 - 3 x x / r^5), A = (1+nu) e V / (4 pi (1-nu))
    const double h = 0.1, volume = 8 * h * h * h;
    const double x[3] = {3.0, -2.0, 4.0};
    const double r = std::sqrt(x[0] * x[0] + x[1] * x[1] + x[2] * x[2]);
    const auto stress = infinite_space_stress(dilatation, x[0], x[1], x[2], h, h, h, youngs, nu);
    const double amplitude = (1 + nu) * e * volume / (4 * pi * (1 - nu));
    const double two_mu = youngs / (1 + nu);
    const int pairs[6][2] = {{0, 0}, {1, 1}, {2, 2}, {0, 1}, {0, 2}, {1, 2}};
    for (int c = 0; c < 6; ++c) {
        const int i = pairs[c][0], j = pairs[c][1];
        const double nucleus =
            two_mu * amplitude * ((i == j ? 1.0 : 0.0) / (r * r * r) - 3 * x[i] * x[j] / std::pow(r, 5));
        CHECK(stress[static_cast<std::size_t>(c)] ==
              Approx(nucleus).epsilon(2e-3).margin(1e-6 * two_mu * amplitude / (r * r * r)));
    }
}

TEST_CASE("infinite space: equilibrium of the stress of a shear eigenstrain outside and inside") {
    const double nu = 0.3, youngs = 1.0;
    const SymmetricTensor shear{0.2e-3, -0.5e-3, 0.1e-3, 0.7e-3, -0.4e-3, 0.3e-3};
    for (const auto& point : {std::array<double, 3>{0.9, 0.4, -0.7}, std::array<double, 3>{0.1, -0.2, 0.05}}) {
        const double step = 1e-4;
        double divergence[3] = {0, 0, 0};
        for (int axis = 0; axis < 3; ++axis) {
            auto shifted = point;
            shifted[static_cast<std::size_t>(axis)] += step;
            const auto plus =
                infinite_space_stress(shear, shifted[0], shifted[1], shifted[2], 0.5, 0.5, 0.3, youngs, nu);
            shifted[static_cast<std::size_t>(axis)] -= 2 * step;
            const auto minus =
                infinite_space_stress(shear, shifted[0], shifted[1], shifted[2], 0.5, 0.5, 0.3, youngs, nu);
            for (int i = 0; i < 3; ++i)
                divergence[i] += (plus[static_cast<std::size_t>(tensor_component(i, axis))] -
                                  minus[static_cast<std::size_t>(tensor_component(i, axis))]) /
                                 (2 * step);
        }
        for (double d : divergence) CHECK(d == Approx(0.0).margin(1e-8));
    }
}

namespace {
Grid small_grid(int n, double spacing) {
    return Grid{n, n, spacing, spacing, Boundary::non_periodic};
}
}  // namespace

TEST_CASE("half-space engine equals the direct sum of cuboid and mirror fields") {
    const double youngs = 210e9, nu = 0.3;
    const Grid grid{6, 5, 1e-6, 1.3e-6, Boundary::non_periodic};
    const int layers = 4;
    const double dz = 0.8e-6;
    EigenstrainHalfSpace engine(grid, layers, dz, youngs, nu, gauss_patch_stress(0.5 * grid.dx, 0.5 * grid.dy, nu));
    TensorLayers eigenstrain = zero_tensor_layers(grid, layers);
    // a few cells with arbitrary tensors
    struct Source {
        int i, j, k;
        SymmetricTensor e;
    };
    const Source sources[] = {{2, 2, 0, {1e-3, -2e-3, 0.5e-3, 0.3e-3, -0.7e-3, 0.2e-3}},
                              {4, 1, 2, {-0.4e-3, 0.1e-3, 0.9e-3, -0.2e-3, 0.6e-3, -0.5e-3}}};
    for (const auto& s : sources)
        for (int c = 0; c < 6; ++c)
            eigenstrain[static_cast<std::size_t>(c)][static_cast<std::size_t>(s.k)](s.i, s.j) =
                s.e[static_cast<std::size_t>(c)];
    TensorLayers stress;
    Field surface_pressure;
    engine.apply(eigenstrain, stress, surface_pressure);
    double scale = 0.0;
    for (int t = 0; t < layers; ++t)
        for (int i = 0; i < grid.nx; ++i)
            for (int j = 0; j < grid.ny; ++j) {
                SymmetricTensor direct{};
                double traction = 0.0;
                for (const auto& s : sources) {
                    const double x = (i - s.i) * grid.dx, y = (j - s.j) * grid.dy;
                    const auto part = image_pair_stress(s.e, x, y, (t + 0.5) * dz, (s.k + 0.5) * dz, 0.5 * grid.dx,
                                                        0.5 * grid.dy, 0.5 * dz, youngs, nu);
                    for (int c = 0; c < 6; ++c)
                        direct[static_cast<std::size_t>(c)] += part[static_cast<std::size_t>(c)];
                    if (t == 0)
                        traction += image_pair_surface_traction(s.e, x, y, (s.k + 0.5) * dz, 0.5 * grid.dx,
                                                                0.5 * grid.dy, 0.5 * dz, youngs, nu);
                }
                for (int c = 0; c < 6; ++c) {
                    scale = std::max(scale, std::abs(direct[static_cast<std::size_t>(c)]));
                    CHECK(stress[static_cast<std::size_t>(c)][static_cast<std::size_t>(t)](i, j) ==
                          Approx(direct[static_cast<std::size_t>(c)]).margin(1e-9 * youngs * 1e-3));
                }
                // the engine averages the traction over the receiving cell; point values differ
                // little away from the sources
                if (t == 0 && std::abs(i - 2) + std::abs(j - 2) > 2 && std::abs(i - 4) + std::abs(j - 1) > 2)
                    CHECK(surface_pressure(i, j) == Approx(traction).epsilon(0.05).margin(2e-3 * youngs * 1e-3));
            }
    CHECK(scale > 1e5);
}

TEST_CASE("half-space: laterally wide layer reproduces the 1D constrained solution") {
    // A thin layer of eigenstrain 24 x 24 cells wide in the middle of a 56 x 56 grid: at its centre
    // the field is the one of a laterally unbounded layer up to O(h / L) edge effects.
    const double youngs = 200e9, nu = 0.3, e = 1e-3;
    const int n = 56;
    const double dx = 1e-6, dz = 0.05e-6;
    const int layers = 6;
    EigenstrainHalfSpace engine(small_grid(n, dx), layers, dz, youngs, nu, gauss_patch_stress(0.5 * dx, 0.5 * dx, nu));
    const int k = 2;
    Field surface_pressure;
    TensorLayers stress;
    for (int component : {0, 2}) {
        TensorLayers eigenstrain = zero_tensor_layers(small_grid(n, dx), layers);
        eigenstrain[static_cast<std::size_t>(component)][k].block(16, 16, 24, 24).setConstant(e);
        engine.apply(eigenstrain, stress, surface_pressure);
        const int c = n / 2;
        const double unit = youngs * e;
        if (component == 0) {
            // e*_xx, laterally constrained: sigma_xx = -E e / (1 - nu^2), sigma_yy = nu sigma_xx, sigma_zz = 0
            CHECK(stress[0][k](c, c) == Approx(-youngs * e / (1 - nu * nu)).epsilon(0.01));
            CHECK(stress[1][k](c, c) == Approx(-nu * youngs * e / (1 - nu * nu)).epsilon(0.01));
            CHECK(stress[2][k](c, c) == Approx(0.0).margin(0.005 * unit));
        } else {
            for (int cc = 0; cc < 6; ++cc)
                CHECK(stress[static_cast<std::size_t>(cc)][k](c, c) == Approx(0.0).margin(0.005 * unit));
        }
        // outside the layer, at the centre column: no stress
        for (int cc = 0; cc < 6; ++cc) {
            CHECK(stress[static_cast<std::size_t>(cc)][0](c, c) == Approx(0.0).margin(0.005 * unit));
            CHECK(stress[static_cast<std::size_t>(cc)][layers - 1](c, c) == Approx(0.0).margin(0.005 * unit));
        }
        // the surface pressure vanishes over the middle of the layer
        CHECK(std::abs(surface_pressure(c, c)) < 0.005 * unit);
    }
}

TEST_CASE("half-space: a wide layer of e*_zz lifts the surface by e h") {
    // e*_zz pushes on nothing laterally (sigma = 0 in the 1D solution), so the surface over the
    // middle of a wide layer rises by e h. (An in-plane e*_xx also loads the layer edges
    // horizontally, and that ring of Cerruti-like forces adds an uplift independent of the
    // layer width: the absolute uplift is then no longer the 1D value e h nu / (1 - nu).)
    const double youngs = 200e9, nu = 0.3, e = 1e-3;
    const int n = 56, layers = 6, k = 2;
    const double dx = 1e-6, dz = 0.25e-6;
    EigenstrainHalfSpace engine(small_grid(n, dx), layers, dz, youngs, nu, gauss_patch_stress(0.5 * dx, 0.5 * dx, nu));
    TensorLayers eigenstrain = zero_tensor_layers(small_grid(n, dx), layers);
    eigenstrain[2][k].block(16, 16, 24, 24).setConstant(e);
    Field surface_displacement;
    engine.surface_displacement(eigenstrain, surface_displacement);
    CHECK(-surface_displacement(n / 2, n / 2) == Approx(e * dz).epsilon(0.03));
    // outside the layer's footprint the surface hardly moves
    CHECK(std::abs(surface_displacement(2, 2)) < 0.05 * e * dz);
}

TEST_CASE("half-space: the surface pressure of a cuboid is self-equilibrated") {
    // int sigma_zz dA over the plane z = 0 vanishes (no force on the region above); the plane is
    // truncated at 100 half-widths, leaving an O(depth / L) remainder.
    for (int c = 0; c < 6; ++c) {
        SymmetricTensor e{};
        e[static_cast<std::size_t>(c)] = 1e-3;
        double sum = 0.0, magnitude = 0.0;
        const int cells = 400;
        const double half = 100.0, step = 2 * half / cells;
        for (int i = 0; i < cells; ++i)
            for (int j = 0; j < cells; ++j) {
                const double t = image_pair_surface_traction(e, -half + (i + 0.5) * step, -half + (j + 0.5) * step,
                                                             1.25, 0.5, 0.5, 0.25, 200e9, 0.3);
                sum += t;
                magnitude += std::abs(t);
            }
        CHECK(std::abs(sum) < 0.02 * magnitude);
    }
}

TEST_CASE("half-space: Betti reciprocity of the surface displacement with the Boussinesq point load") {
    // u_z(A) per unit force at A equals int sigma^F : e* dV with the Boussinesq point-load stress
    // sigma_zz = -3 F z^3 / (2 pi R^5), sigma_xz = -3 F x z^2 / (2 pi R^5),
    // trace = -(1 + nu) F z / (pi R^3)  (Johnson 1985, eq. 3.20; x from the load to the point).
    const double youngs = 210e9, nu = 0.3, e = 1e-3;
    // the surface pressure decays as R^-3 and is truncated at the grid edge: the source sits in
    // the middle of the grid, the points A close to it.
    const int n = 48;
    const double dx = 1e-6, dz = 1e-6;
    const int layers = 6;
    const Grid grid = small_grid(n, dx);
    EigenstrainHalfSpace engine(grid, layers, dz, youngs, nu, gauss_patch_stress(0.5 * grid.dx, 0.5 * grid.dy, nu));
    const int si = 22, sj = 24, sk = 3;
    const double depth = (sk + 0.5) * dz;
    auto boussinesq = [&](int component, double x, double y, double z) {
        const double r2 = x * x + y * y + z * z, r = std::sqrt(r2);
        if (component == 2) return -3.0 * z * z * z / (2 * pi * r2 * r2 * r);
        if (component == 4) return -3.0 * x * z * z / (2 * pi * r2 * r2 * r);
        return -(1 + nu) * z / (pi * r2 * r);  // trace
    };
    for (int component : {0, 2, 4}) {
        TensorLayers eigenstrain = zero_tensor_layers(grid, layers);
        if (component == 0)
            for (int c = 0; c < 3; ++c) eigenstrain[static_cast<std::size_t>(c)][sk](si, sj) = e;
        else
            eigenstrain[static_cast<std::size_t>(component)][sk](si, sj) = e;
        Field surface_displacement;
        engine.surface_displacement(eigenstrain, surface_displacement);
        for (int ai : {24, 26, 29, 36}) {
            const int aj = 24;
            double displacement = surface_displacement(ai, aj);
            double work = 0.0;  // Gauss over the cuboid
            for (int a = 0; a < 6; ++a)
                for (int b = 0; b < 6; ++b)
                    for (int c = 0; c < 6; ++c) {
                        const double x = (si - ai) * dx + 0.5 * dx * gauss_x[a];
                        const double y = (sj - aj) * dx + 0.5 * dx * gauss_x[b];
                        const double z = depth + 0.5 * dz * gauss_x[c];
                        const double w = gauss_w[a] * gauss_w[b] * gauss_w[c] * 0.125 * dx * dx * dz;
                        const double factor = component == 4 ? 2.0 : 1.0;  // e_xz and e_zx
                        work += w * factor * e * boussinesq(component, x, y, z);
                    }
            INFO("component " << component << " at offset " << ai - si << ": " << displacement << " vs " << work);
            // displacement into the body = -uplift; Betti: F u(A) = int sigma^F : e* dV with u along F
            CHECK(displacement == Approx(work).epsilon(0.03).margin(0.01 * std::abs(work) + 1e-17));
        }
    }
}

TEST_CASE("reference Boussinesq point stress is in equilibrium and has the known trace") {
    const double nu = 0.3;
    const double p[3] = {0.7, -0.4, 0.9};
    const auto s = point_force_stress(p[0], p[1], p[2], nu);
    const double big_r = std::sqrt(p[0] * p[0] + p[1] * p[1] + p[2] * p[2]);
    CHECK(s[0] + s[1] + s[2] == Approx(-(1 + nu) * p[2] / (pi * big_r * big_r * big_r)));
    const double step = 1e-5;
    for (int i = 0; i < 3; ++i) {
        double divergence = 0.0;
        for (int axis = 0; axis < 3; ++axis) {
            double plus[3] = {p[0], p[1], p[2]}, minus[3] = {p[0], p[1], p[2]};
            plus[axis] += step;
            minus[axis] -= step;
            const auto sp = point_force_stress(plus[0], plus[1], plus[2], nu);
            const auto sm = point_force_stress(minus[0], minus[1], minus[2], nu);
            const auto c = static_cast<std::size_t>(tensor_component(i, axis));
            divergence += (sp[c] - sm[c]) / (2 * step);
        }
        CHECK(divergence == Approx(0.0).margin(1e-6));
    }
}

namespace {
// full half-space residual stress: terms (1) + (2) plus the Boussinesq field of p_s (Love)
TensorLayers half_space_stress(EigenstrainHalfSpace& engine, SubsurfaceStress& love, const TensorLayers& eigenstrain) {
    TensorLayers stress;
    Field surface_pressure;
    engine.apply(eigenstrain, stress, surface_pressure);
    std::array<VolumeField, 6> correction;
    love.compute(surface_pressure, nullptr, correction);
    for (int c = 0; c < 6; ++c)
        for (int k = 0; k < engine.layers(); ++k)
            stress[static_cast<std::size_t>(c)][static_cast<std::size_t>(k)] +=
                correction[static_cast<std::size_t>(c)].layers[static_cast<std::size_t>(k)];
    return stress;
}
PatchStressFunction love_patch(double a, double b, double nu) {
    return [=](double x, double y, double z) {
        const StressTensor s = patch_stress(SurfaceLoad::pressure, x, y, z, a, b, nu);
        return SymmetricTensor{s.xx, s.yy, s.zz, s.xy, s.xz, s.yz};
    };
}
}  // namespace

TEST_CASE("half-space: reciprocity of the residual stress between two cuboids") {
    // Betti for two eigenstrain states in equal cuboids: e1 : sigma(at 1 due to e2) = e2 : sigma(at 2 due to e1)
    const double youngs = 210e9, nu = 0.3;
    const int n = 32, layers = 8;
    const double dx = 1e-6, dz = 0.6e-6;
    const Grid grid = small_grid(n, dx);
    EigenstrainHalfSpace engine(grid, layers, dz, youngs, nu, love_patch(0.5 * dx, 0.5 * dx, nu));
    std::vector<double> depths;
    for (int k = 0; k < layers; ++k) depths.push_back(engine.depth(k));
    SubsurfaceStress love(grid, depths, nu, false);
    const SymmetricTensor e1{1e-3, -0.4e-3, -0.6e-3, 0.5e-3, 0.8e-3, -0.3e-3};
    const SymmetricTensor e2{-0.2e-3, 0.9e-3, -0.7e-3, -0.6e-3, 0.4e-3, 0.7e-3};
    struct Cell {
        int i, j, k;
    };
    const Cell c1{14, 15, 1}, c2{17, 16, 3};
    auto stress_at = [&](const SymmetricTensor& e, Cell source, Cell target, bool with_boussinesq = true) {
        TensorLayers eigenstrain = zero_tensor_layers(grid, layers);
        for (int c = 0; c < 6; ++c)
            eigenstrain[static_cast<std::size_t>(c)][source.k](source.i, source.j) = e[static_cast<std::size_t>(c)];
        TensorLayers s;
        Field surface_pressure;
        if (with_boussinesq)
            s = half_space_stress(engine, love, eigenstrain);
        else
            engine.apply(eigenstrain, s, surface_pressure);
        SymmetricTensor out{};
        for (int c = 0; c < 6; ++c)
            out[static_cast<std::size_t>(c)] = s[static_cast<std::size_t>(c)][target.k](target.i, target.j);
        return out;
    };
    auto contract = [](const SymmetricTensor& e, const SymmetricTensor& s) {
        double sum = 0.0;
        for (std::size_t c = 0; c < 6; ++c) sum += (c < 3 ? 1.0 : 2.0) * e[c] * s[c];
        return sum;
    };
    const double w12 = contract(e1, stress_at(e2, c2, c1));
    const double w21 = contract(e2, stress_at(e1, c1, c2));
    INFO(w12 << " vs " << w21);
    // the cell-centre (patch) discretisation of the Boussinesq part leaves a few %
    CHECK(w12 == Approx(w21).epsilon(0.05));
    CHECK(std::abs(w12) > 10.0);
    // terms (1) + (2) alone (infinite space and mirror) are exactly reciprocal
    const double p12 = contract(e1, stress_at(e2, c2, c1, false));
    const double p21 = contract(e2, stress_at(e1, c1, c2, false));
    CHECK(p12 == Approx(p21).epsilon(1e-9));
}

TEST_CASE("half-space: the Boussinesq part removes the normal traction at the surface") {
    const double youngs = 210e9, nu = 0.3;
    const int n = 32, layers = 12;
    const double dx = 1e-6, dz = 0.25e-6;
    const Grid grid = small_grid(n, dx);
    EigenstrainHalfSpace engine(grid, layers, dz, youngs, nu, love_patch(0.5 * dx, 0.5 * dx, nu));
    std::vector<double> depths;
    for (int k = 0; k < layers; ++k) depths.push_back(engine.depth(k));
    SubsurfaceStress love(grid, depths, nu, false);
    TensorLayers eigenstrain = zero_tensor_layers(grid, layers);
    for (int i = 13; i < 19; ++i)
        for (int j = 13; j < 19; ++j) eigenstrain[2][8](i, j) = -1e-3;  // a compressed block at 2.1 um
    TensorLayers partial;
    Field surface_pressure;
    engine.apply(eigenstrain, partial, surface_pressure);
    const TensorLayers full = half_space_stress(engine, love, eigenstrain);
    // top layer (z = dz / 2) above the block: terms (1) + (2) leave sigma_zz ~ p_s there, the full
    // field nearly none
    const double before = std::abs(partial[2][0](16, 16));
    const double after = std::abs(full[2][0](16, 16));
    CHECK(before > 1e6);
    CHECK(after < 0.15 * before);
    // shear tractions vanish by the mirror symmetry already
    CHECK(std::abs(full[4][0](16, 16)) < 0.15 * before);
}

TEST_CASE("half-space engine: two threads give the result of one, and the surface terms follow the state") {
    // the row-wise transforms, the threaded quarter-spectrum combination and the cache of the
    // surface terms must not change any result
    const double youngs = 210e9, nu = 0.3;
    const Grid grid{9, 7, 1e-6, 1.1e-6, Boundary::non_periodic};
    const int layers = 5;
    const double dz = 0.9e-6;
    const PatchStressFunction patch = gauss_patch_stress(0.5 * grid.dx, 0.5 * grid.dy, nu);
    TensorLayers eigenstrain = zero_tensor_layers(grid, layers);
    // sources in rows 1, 3 and 6 only (the other rows are skipped by the forward transform)
    const int rows[] = {1, 3, 6};
    for (int k = 0; k < layers; ++k)
        for (int r : rows)
            for (int j = 0; j < grid.ny; ++j)
                for (int c = 0; c < 6; ++c)
                    eigenstrain[static_cast<std::size_t>(c)][static_cast<std::size_t>(k)](r, j) =
                        1e-3 * std::sin(1.0 + c + 2.0 * k + 3.0 * r + 5.0 * j);

    TensorLayers stress_one, stress_two;
    Field pressure_one, pressure_two, displacement_one, displacement_two;
    set_transform_threads(1);
    {
        EigenstrainHalfSpace engine(grid, layers, dz, youngs, nu, patch);
        engine.apply(eigenstrain, stress_one, pressure_one);
        engine.surface_displacement(eigenstrain, displacement_one);
    }
    set_transform_threads(2);
    EigenstrainHalfSpace engine(grid, layers, dz, youngs, nu, patch);
    engine.surface_displacement(eigenstrain, displacement_two);
    engine.apply(eigenstrain, stress_two, pressure_two);
    set_transform_threads(1);

    double scale = 0.0, difference = 0.0;
    for (int c = 0; c < 6; ++c)
        for (int k = 0; k < layers; ++k) {
            const Field& one = stress_one[static_cast<std::size_t>(c)][static_cast<std::size_t>(k)];
            const Field& two = stress_two[static_cast<std::size_t>(c)][static_cast<std::size_t>(k)];
            scale = std::max(scale, one.abs().maxCoeff());
            difference = std::max(difference, (one - two).abs().maxCoeff());
        }
    CHECK(scale > 1e6);
    CHECK(difference <= 1e-12 * scale);
    CHECK((pressure_one - pressure_two).abs().maxCoeff() <= 1e-12 * pressure_one.abs().maxCoeff());
    CHECK((displacement_one - displacement_two).abs().maxCoeff() <= 1e-12 * displacement_one.abs().maxCoeff());

    // a changed state gives new surface terms (not the kept ones), equal to a fresh engine's
    eigenstrain[2][1](3, 2) += 2e-3;
    Field pressure_changed, displacement_changed;
    TensorLayers stress_changed;
    engine.apply(eigenstrain, stress_changed, pressure_changed);
    engine.surface_displacement(eigenstrain, displacement_changed);
    CHECK((pressure_changed - pressure_two).abs().maxCoeff() > 1e-3 * pressure_two.abs().maxCoeff());
    CHECK((displacement_changed - displacement_two).abs().maxCoeff() > 1e-3 * displacement_two.abs().maxCoeff());
    EigenstrainHalfSpace fresh(grid, layers, dz, youngs, nu, patch);
    Field pressure_fresh, displacement_fresh;
    TensorLayers stress_fresh;
    fresh.surface_displacement(eigenstrain, displacement_fresh);
    fresh.apply(eigenstrain, stress_fresh, pressure_fresh);
    CHECK((pressure_changed - pressure_fresh).abs().maxCoeff() <= 1e-12 * pressure_fresh.abs().maxCoeff());
    CHECK((displacement_changed - displacement_fresh).abs().maxCoeff() <= 1e-12 * displacement_fresh.abs().maxCoeff());
}
