#include "tribosim/numerics/eigenstrain.hpp"
#include "tribosim/numerics/convolution.hpp"
#include "tribosim/numerics/fftw_planner.hpp"

#include <fftw3.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <cstdint>
#include <cstring>
#include <mutex>
#include <numbers>
#include <stdexcept>
#include <string>
#include <thread>

namespace tribosim::numerics {

int tensor_component(int i, int j) {
    static constexpr int table[3][3] = {{0, 3, 4}, {3, 1, 5}, {4, 5, 2}};
    return table[i][j];
}

int potential_index(int count_x, int count_y, int count_z) {
    // The 15 multisets of four indices from {x, y, z}, ordered by (count_x, count_y).
    // index = position in the list (4,0,0),(3,1,0),(3,0,1),(2,2,0),(2,1,1),(2,0,2),(1,3,0),...
    int index = 0;
    for (int a = 4; a >= 0; --a)
        for (int b = 4 - a; b >= 0; --b) {
            if (a == count_x && b == count_y) return (count_z == 4 - a - b) ? index : -1;
            ++index;
        }
    return -1;
}

namespace {
// potential_index of every index quadruple (i, j, k, l), flattened as ((i 3 + j) 3 + k) 3 + l
struct QuadrupleTable {
    int index[81];
    QuadrupleTable() {
        for (int q = 0; q < 81; ++q) {
            int count[3] = {0, 0, 0};
            for (int digit = 0, rest = q; digit < 4; ++digit, rest /= 3) ++count[rest % 3];
            index[q] = potential_index(count[0], count[1], count[2]);
        }
    }
};
const QuadrupleTable quadruple_table;
}  // namespace

double CuboidPotentials::psi_derivative(int i, int j, int k, int l) const {
    return psi[static_cast<std::size_t>(quadruple_table.index[((i * 3 + j) * 3 + k) * 3 + l])];
}

double CuboidPotentials::phi_derivative(int i, int j) const {
    // Laplacian of |x - x'| is 2 / |x - x'|: Phi,ij = Psi,ijmm / 2.
    return 0.5 * (psi_derivative(i, j, 0, 0) + psi_derivative(i, j, 1, 1) + psi_derivative(i, j, 2, 2));
}

namespace {

// Elementary functions of one corner, zeta = x - x'_corner, r = |zeta| (thesis eq. C-8, C-9):
//   L_m = ln(r + zeta_m),  V_m = 1 / (r (r + zeta_m)),  U_m = arctan(zeta_l zeta_n / (zeta_m r)).
// r + zeta_m is evaluated without cancellation for zeta_m < 0 as rho_m^2 / (r - zeta_m).
struct Corner {
    double zeta[3];
    double r;
    double log_plus[3];
    double v[3];
    double u[3];
};

Corner corner_functions(double z0, double z1, double z2) {
    Corner c{{z0, z1, z2}, 0.0, {}, {}, {}};
    const double squares[3] = {z0 * z0, z1 * z1, z2 * z2};
    const double r2 = squares[0] + squares[1] + squares[2];
    c.r = std::sqrt(r2);
    for (int m = 0; m < 3; ++m) {
        const int l = (m + 1) % 3;
        const int n = (m + 2) % 3;
        const double rho2 = squares[l] + squares[n];
        const double plus = c.zeta[m] >= 0.0 ? c.r + c.zeta[m] : rho2 / (c.r - c.zeta[m]);
        c.log_plus[m] = std::log(plus);
        c.v[m] = 1.0 / (c.r * plus);
        c.u[m] = std::atan(c.zeta[l] * c.zeta[n] / (c.zeta[m] * c.r));
    }
    return c;
}

// A,ijkl of the triple antiderivative A of r (A,xyz = r) for index counts (cx, cy, cz):
//   (4,0,0):  -2 U_k - zeta_k zeta_l V_n - zeta_k zeta_n V_l
//   (3,1,0):  L_n + zeta_k^2 V_n            (k thrice, l once, n absent)
//   (2,2,0):  zeta_k zeta_l V_n
//   (2,1,1):  zeta_k / r                     (k twice)
double corner_psi(const Corner& c, const int count[3]) {
    int order[3] = {0, 1, 2};
    std::sort(order, order + 3, [&](int a, int b) { return count[a] > count[b]; });
    const int k = order[0];
    const int l = order[1];
    const int n = order[2];
    const double* zeta = c.zeta;
    if (count[k] == 4) return -2.0 * c.u[k] - zeta[k] * zeta[l] * c.v[n] - zeta[k] * zeta[n] * c.v[l];
    if (count[k] == 3) return c.log_plus[n] + zeta[k] * zeta[k] * c.v[n];
    if (count[k] == 2 && count[l] == 2) return zeta[k] * zeta[l] * c.v[n];
    return zeta[k] / c.r;  // (2, 1, 1)
}

struct PotentialTable {
    int counts[15][3];
    PotentialTable() {
        for (int a = 4; a >= 0; --a)
            for (int b = 4 - a; b >= 0; --b) {
                const int index = potential_index(a, b, 4 - a - b);
                counts[index][0] = a;
                counts[index][1] = b;
                counts[index][2] = 4 - a - b;
            }
    }
};
const PotentialTable& potential_table() {
    static const PotentialTable table;
    return table;
}

using Matrix3 = std::array<std::array<double, 3>, 3>;

Matrix3 to_matrix(const SymmetricTensor& t) {
    Matrix3 m{};
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) m[i][j] = t[static_cast<std::size_t>(tensor_component(i, j))];
    return m;
}

// s = e* + nu / (1 - 2 nu) tr(e*) I  (C e* = 2 mu s)
SymmetricTensor eigenstress_over_2mu(const SymmetricTensor& e, double nu) {
    SymmetricTensor s = e;
    const double trace_term = nu / (1.0 - 2.0 * nu) * (e[0] + e[1] + e[2]);
    for (int c = 0; c < 3; ++c) s[static_cast<std::size_t>(c)] += trace_term;
    return s;
}

SymmetricTensor strain_from_potentials(const CuboidPotentials& p, const SymmetricTensor& eigenstrain, double nu) {
    const Matrix3 s = to_matrix(eigenstress_over_2mu(eigenstrain, nu));
    Matrix3 phi{};
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) phi[i][j] = p.phi_derivative(i, j);
    SymmetricTensor strain{};
    const double factor = -1.0 / (8.0 * std::numbers::pi * (1.0 - nu));
    for (int i = 0; i < 3; ++i)
        for (int k = i; k < 3; ++k) {
            double phi_term = 0.0;
            double psi_term = 0.0;
            for (int l = 0; l < 3; ++l) phi_term += s[i][l] * phi[l][k] + s[k][l] * phi[l][i];
            for (int j = 0; j < 3; ++j)
                for (int l = 0; l < 3; ++l) psi_term += s[j][l] * p.psi_derivative(i, j, l, k);
            strain[static_cast<std::size_t>(tensor_component(i, k))] =
                factor * (2.0 * (1.0 - nu) * phi_term - psi_term);
        }
    return strain;
}

SymmetricTensor hooke(const SymmetricTensor& strain, double youngs_modulus, double nu) {
    const double two_mu = youngs_modulus / (1.0 + nu);
    const double trace_term = nu / (1.0 - 2.0 * nu) * (strain[0] + strain[1] + strain[2]);
    SymmetricTensor stress{};
    for (std::size_t c = 0; c < 6; ++c) stress[c] = two_mu * (strain[c] + (c < 3 ? trace_term : 0.0));
    return stress;
}

SymmetricTensor reflected(const SymmetricTensor& e) {
    SymmetricTensor r = e;
    r[4] = -r[4];
    r[5] = -r[5];
    return r;
}

}  // namespace

CuboidPotentials cuboid_potentials(double x, double y, double z, double hx, double hy, double hz) {
    CuboidPotentials result;
    const auto& table = potential_table();
    // int_{a}^{b} f(x - x') dx' = F(x - a) - F(x - b): the lower face counts +, the upper -.
    for (int corner = 0; corner < 8; ++corner) {
        const bool upper_x = corner & 1;
        const bool upper_y = corner & 2;
        const bool upper_z = corner & 4;
        const double sign = ((upper_x ? 1 : 0) + (upper_y ? 1 : 0) + (upper_z ? 1 : 0)) % 2 == 0 ? 1.0 : -1.0;
        const Corner c =
            corner_functions(upper_x ? x - hx : x + hx, upper_y ? y - hy : y + hy, upper_z ? z - hz : z + hz);
        for (std::size_t n = 0; n < 15; ++n) result.psi[n] += sign * corner_psi(c, table.counts[n]);
    }
    return result;
}

SymmetricTensor infinite_space_strain(const SymmetricTensor& eigenstrain, double x, double y, double z, double hx,
                                      double hy, double hz, double poisson_ratio) {
    return strain_from_potentials(cuboid_potentials(x, y, z, hx, hy, hz), eigenstrain, poisson_ratio);
}

SymmetricTensor infinite_space_stress(const SymmetricTensor& eigenstrain, double x, double y, double z, double hx,
                                      double hy, double hz, double youngs_modulus, double poisson_ratio) {
    SymmetricTensor strain = infinite_space_strain(eigenstrain, x, y, z, hx, hy, hz, poisson_ratio);
    const bool inside = std::abs(x) < hx && std::abs(y) < hy && std::abs(z) < hz;
    if (inside)
        for (std::size_t c = 0; c < 6; ++c) strain[c] -= eigenstrain[c];
    return hooke(strain, youngs_modulus, poisson_ratio);
}

SymmetricTensor image_pair_stress(const SymmetricTensor& eigenstrain, double x, double y, double z, double depth,
                                  double hx, double hy, double hz, double youngs_modulus, double poisson_ratio) {
    SymmetricTensor direct =
        infinite_space_stress(eigenstrain, x, y, z - depth, hx, hy, hz, youngs_modulus, poisson_ratio);
    const SymmetricTensor image =
        infinite_space_stress(reflected(eigenstrain), x, y, z + depth, hx, hy, hz, youngs_modulus, poisson_ratio);
    for (std::size_t c = 0; c < 6; ++c) direct[c] += image[c];
    return direct;
}

namespace {
// The mirror configuration is the reflection of the source, and sigma_zz is even under the
// reflection, so on z = 0 both contribute the same: 2 sigma_zz of the source. sigma_zz is
// continuous across the face of a cuboid touching the surface; it is evaluated just outside.
double surface_traction_from_potentials_point(const SymmetricTensor& eigenstrain, double x, double y, double depth,
                                              double hx, double hy, double hz, double youngs_modulus, double nu) {
    const double z = -depth - 1e-9 * hz;
    const SymmetricTensor strain = infinite_space_strain(eigenstrain, x, y, z, hx, hy, hz, nu);
    return 2.0 * hooke(strain, youngs_modulus, nu)[2];
}
}  // namespace

double image_pair_surface_traction(const SymmetricTensor& eigenstrain, double x, double y, double depth, double hx,
                                   double hy, double hz, double youngs_modulus, double poisson_ratio) {
    if (depth < hz * (1.0 - 1e-12)) throw std::invalid_argument("cuboid crosses the surface");
    return surface_traction_from_potentials_point(eigenstrain, x, y, depth, hx, hy, hz, youngs_modulus, poisson_ratio);
}

TensorLayers zero_tensor_layers(const Grid& grid, int layers) {
    TensorLayers result;
    for (auto& component : result) component.assign(static_cast<std::size_t>(layers), grid.zeros());
    return result;
}

// ------------------------------------------------------------------------------------------
// FFT engine

namespace {

struct FftwFree {
    void operator()(void* pointer) const { fftw_free(pointer); }
};
template <class T>
using FftwArray = std::unique_ptr<T[], FftwFree>;

template <class T>
FftwArray<T> fftw_array(std::size_t count) {
    FftwArray<T> array(static_cast<T*>(fftw_malloc(sizeof(T) * count)));
    if (!array) throw std::bad_alloc();
    return array;
}

// Gauss-Legendre points and weights on [-1/2, 1/2] (cell averages: weights sum to 1).
struct GaussRule {
    std::vector<double> points;
    std::vector<double> weights;
};
GaussRule gauss_rule(int order) {
    if (order == 2) {
        const double a = 0.5 / std::sqrt(3.0);
        return {{-a, a}, {0.5, 0.5}};
    }
    // order 4
    const double a = 0.5 * std::sqrt(3.0 / 7.0 - 2.0 / 7.0 * std::sqrt(6.0 / 5.0));
    const double b = 0.5 * std::sqrt(3.0 / 7.0 + 2.0 / 7.0 * std::sqrt(6.0 / 5.0));
    const double wa = 0.5 * (18.0 + std::sqrt(30.0)) / 36.0;
    const double wb = 0.5 * (18.0 - std::sqrt(30.0)) / 36.0;
    return {{-b, -a, a, b}, {wb, wa, wa, wb}};
}

int parity_count(int component, int axis) {
    // number of indices equal to `axis` in the tensor component
    static constexpr int pairs[6][2] = {{0, 0}, {1, 1}, {2, 2}, {0, 1}, {0, 2}, {1, 2}};
    return (pairs[component][0] == axis ? 1 : 0) + (pairs[component][1] == axis ? 1 : 0);
}

// Runs body(i) for i in [0, count) on `threads` threads (contiguous blocks).
template <class Body>
void parallel_for(int count, int threads, const Body& body) {
    threads = std::max(1, std::min(threads, count));
    if (threads == 1) {
        for (int i = 0; i < count; ++i) body(i);
        return;
    }
    std::vector<std::thread> workers;
    for (int t = 0; t < threads; ++t)
        workers.emplace_back([&, t] {
            for (int i = t; i < count; i += threads) body(i);  // interleaved: balanced
        });
    for (auto& w : workers) w.join();
}

// The per-frequency operator strain_c = sum_d M[c][d] s_d of terms (1) + (2):
//   M[c][d] = -1/(8 pi (1 - nu)) [2 (1 - nu) sum A[c][d][p] Phi_p - w_d Psi_{c u d}],
// A counting the products s_il Phi_lk + s_kl Phi_li of c = (i, k) that use s_d, w_d = 1 for a
// normal and 2 for a shear component (s_jl and s_lj), Phi_p = (Psi_p00 + Psi_p11 + Psi_p22) / 2.
// Every term of M[c][d] has the x (y) parity of the index multiset of c and d together, so at the
// mirrored frequency -kx (-ky) M[c][d] changes sign with the parity of c times that of d.
struct OperatorTables {
    int psi_index[6][6];
    int phi_psi[6][3];
    int phi_terms[6][6];  // 0, 1 or 2 distinct Phi components in M[c][d]
    int phi_component[6][6][2];
    double phi_multiplicity[6][6][2];
    bool odd_x[6], odd_y[6];  // component has an odd number of x (y) indices
    OperatorTables() {
        static constexpr int pairs[6][2] = {{0, 0}, {1, 1}, {2, 2}, {0, 1}, {0, 2}, {1, 2}};
        auto psi_of = [](int i, int j, int k, int l) {
            int count[3] = {0, 0, 0};
            ++count[i];
            ++count[j];
            ++count[k];
            ++count[l];
            return potential_index(count[0], count[1], count[2]);
        };
        for (int c = 0; c < 6; ++c) {
            odd_x[c] = parity_count(c, 0) % 2 == 1;
            odd_y[c] = parity_count(c, 1) % 2 == 1;
            const int i = pairs[c][0], k = pairs[c][1];
            for (int d = 0; d < 6; ++d) {
                psi_index[c][d] = psi_of(i, k, pairs[d][0], pairs[d][1]);
                phi_terms[c][d] = 0;
            }
            for (int m = 0; m < 3; ++m) phi_psi[c][m] = psi_of(i, k, m, m);
            auto add = [&](int d, int p) {
                for (int t = 0; t < phi_terms[c][d]; ++t)
                    if (phi_component[c][d][t] == p) {
                        phi_multiplicity[c][d][t] += 1.0;
                        return;
                    }
                const int t = phi_terms[c][d]++;
                phi_component[c][d][t] = p;
                phi_multiplicity[c][d][t] = 1.0;
            };
            for (int l = 0; l < 3; ++l) {
                add(tensor_component(i, l), tensor_component(l, k));
                add(tensor_component(k, l), tensor_component(l, i));
            }
        }
    }
};
const OperatorTables& operator_tables() {
    static const OperatorTables tables;
    return tables;
}

// 64-bit fingerprint of the eigenstrain (FNV-1a over the words): a change of any single value
// always changes it.
std::uint64_t fingerprint(const TensorLayers& eigenstrain) {
    std::uint64_t hash = 14695981039346656037ull;
    auto mix = [&](std::uint64_t word) { hash = (hash ^ word) * 1099511628211ull; };
    for (const auto& component : eigenstrain) {
        mix(component.size());
        for (const auto& layer : component) {
            mix(static_cast<std::uint64_t>(layer.size()));
            const double* data = layer.data();
            for (Eigen::Index n = 0; n < layer.size(); ++n) {
                std::uint64_t bits;
                std::memcpy(&bits, data + n, sizeof bits);
                mix(bits);
            }
        }
    }
    return hash;
}

}  // namespace

// Layout. Source and result spectra use FFTW's r2c layout of the padded grid
// (padded_x, padded_y, spectrum_z), z fastest. The sources occupy nx x ny columns only, so the
// 3D transform is done one axis at a time and skips the zero parts: forward, r2c along z of the
// nx x ny source columns, y of the x rows that hold a source, x of everything; backward, x of
// everything, y of the nx target rows, c2r along z of the nx x ny target columns (about 0.6 of
// the work of the full transforms). The real buffer holds the nx x ny columns only.
// The Psi kernels are even or odd in x and y, so their spectra are too: only the quarter
// kx <= nx, ky <= ny is stored, interleaved (15 values per frequency) for the combination.
struct EigenstrainHalfSpace::Impl {
    Grid grid;
    int nz = 0;
    double dz = 0.0;
    double youngs_modulus = 0.0;
    double nu = 0.0;
    int padded_x = 0, padded_y = 0, padded_z = 0, spectrum_z = 0;
    int quarter_x = 0, quarter_y = 0;
    std::size_t complex_count = 0;  // padded_x * padded_y * spectrum_z
    std::size_t row_complex = 0;    // padded_y * spectrum_z
    std::size_t row_real = 0;       // ny * padded_z, rounded up to 32-byte blocks
    std::size_t real_count = 0;     // padded_x * padded_y * padded_z (FFTW normalisation)
    std::size_t surface_real = 0, surface_complex = 0;
    fftw_plan z_forward = nullptr, y_forward = nullptr, x_forward = nullptr;
    fftw_plan x_backward = nullptr, y_backward = nullptr, z_backward = nullptr;
    fftw_plan surface_forward = nullptr, surface_backward = nullptr;
    FftwArray<fftw_complex> psi_quarter;                  // [((qx quarter_y + qy) spectrum_z + kz) 15 + n]
    std::vector<FftwArray<fftw_complex>> source_spectra;  // 6 (s, then strain, in place)
    FftwArray<double> real_buffer;                        // nx rows of row_real
    std::vector<char> row_used;
    std::vector<FftwArray<fftw_complex>> traction_spectra;      // [layer * 6 + component]
    std::vector<FftwArray<fftw_complex>> displacement_spectra;  // [layer * 6 + component]
    FftwArray<double> surface_real_buffer;
    FftwArray<fftw_complex> surface_spectrum;
    FftwArray<fftw_complex> traction_accumulator, displacement_accumulator;
    // p_s and the surface displacement of the last eigenstrain (the plasticity loop asks for both
    // of the same state: they share the layer transforms)
    bool surface_cached = false;
    std::uint64_t surface_key = 0;
    Field cached_pressure, cached_displacement;
    std::vector<std::vector<double>> combine_scratch;  // per thread, for combine()

    std::size_t quarter_index(int qx, int qy, int kz) const {
        return ((static_cast<std::size_t>(qx) * static_cast<std::size_t>(quarter_y) + static_cast<std::size_t>(qy)) *
                    static_cast<std::size_t>(spectrum_z) +
                static_cast<std::size_t>(kz)) *
               15;
    }

    void make_plans();
    void build_psi_spectra();
    using LayerSample = std::function<std::array<double, 6>(int di, int dj, double depth, const GaussRule& rule)>;
    void build_layer_spectra(std::vector<FftwArray<fftw_complex>>& spectra, const LayerSample& sample);
    void build_traction_spectra();
    void build_displacement_spectra(const PatchStressFunction& unit_pressure_stress);
    void surface_terms(const TensorLayers& eigenstrain);
    void forward(int component, const TensorLayers& eigenstrain);
    void combine();
    void backward(int component, TensorLayers& strain);
    // stores the quadrant sample (di, dj >= 0) with the x/y parity of `component` into `samples`
    void store_quadrant(double* samples, int di, int dj, int component, double value) const;
};

EigenstrainHalfSpace::EigenstrainHalfSpace(const Grid& grid, int layers, double layer_thickness, double youngs_modulus,
                                           double poisson_ratio, const PatchStressFunction& unit_pressure_stress)
    : impl_(std::make_unique<Impl>()) {
    if (grid.boundary != Boundary::non_periodic)
        throw std::invalid_argument("eigenstrain influence: only non-periodic grids are supported");
    if (layers < 1 || !(layer_thickness > 0.0) || grid.nx < 1 || grid.ny < 1)
        throw std::invalid_argument("eigenstrain influence: bad grid");
    if (!(poisson_ratio > -1.0 && poisson_ratio < 0.5) || !(youngs_modulus > 0.0))
        throw std::invalid_argument("eigenstrain influence: bad elastic constants");
    Impl& m = *impl_;
    m.grid = grid;
    m.nz = layers;
    m.dz = layer_thickness;
    m.youngs_modulus = youngs_modulus;
    m.nu = poisson_ratio;
    m.padded_x = 2 * grid.nx;
    m.padded_y = 2 * grid.ny;
    // 2 nz sources (cuboids and mirrors) and nz targets: offsets -(nz-1) .. 2 nz - 1 (3 nz - 1 values)
    m.padded_z = 3 * layers;
    m.spectrum_z = m.padded_z / 2 + 1;
    m.quarter_x = grid.nx + 1;
    m.quarter_y = grid.ny + 1;
    m.row_complex = static_cast<std::size_t>(m.padded_y) * static_cast<std::size_t>(m.spectrum_z);
    m.complex_count = static_cast<std::size_t>(m.padded_x) * m.row_complex;
    m.row_real = (static_cast<std::size_t>(grid.ny) * static_cast<std::size_t>(m.padded_z) + 3) / 4 * 4;
    m.real_count = static_cast<std::size_t>(m.padded_x) * static_cast<std::size_t>(m.padded_y) *
                   static_cast<std::size_t>(m.padded_z);
    m.surface_real = static_cast<std::size_t>(m.padded_x) * static_cast<std::size_t>(m.padded_y);
    m.surface_complex = static_cast<std::size_t>(m.padded_x) * static_cast<std::size_t>(m.padded_y / 2 + 1);
    m.row_used.assign(static_cast<std::size_t>(grid.nx), 0);

    // kernels first (their temporary full-size arrays are freed before the work arrays exist)
    m.surface_real_buffer = fftw_array<double>(m.surface_real);
    m.surface_spectrum = fftw_array<fftw_complex>(m.surface_complex);
    m.traction_accumulator = fftw_array<fftw_complex>(m.surface_complex);
    m.displacement_accumulator = fftw_array<fftw_complex>(m.surface_complex);
    {
        std::lock_guard<std::mutex> lock(fftw_planner_mutex());
        m.surface_forward = fftw_plan_dft_r2c_2d(m.padded_x, m.padded_y, m.surface_real_buffer.get(),
                                                 m.surface_spectrum.get(), FFTW_ESTIMATE);
        m.surface_backward = fftw_plan_dft_c2r_2d(m.padded_x, m.padded_y, m.surface_spectrum.get(),
                                                  m.surface_real_buffer.get(), FFTW_ESTIMATE);
    }
    if (!m.surface_forward || !m.surface_backward)
        throw std::runtime_error("eigenstrain influence: FFTW could not plan");
    m.build_psi_spectra();
    m.build_traction_spectra();
    m.build_displacement_spectra(unit_pressure_stress);

    m.real_buffer = fftw_array<double>(static_cast<std::size_t>(grid.nx) * m.row_real);
    for (int c = 0; c < 6; ++c) m.source_spectra.push_back(fftw_array<fftw_complex>(m.complex_count));
    m.make_plans();
}

EigenstrainHalfSpace::~EigenstrainHalfSpace() {
    if (!impl_) return;
    std::lock_guard<std::mutex> lock(fftw_planner_mutex());
    for (fftw_plan plan : {impl_->z_forward, impl_->y_forward, impl_->x_forward, impl_->x_backward, impl_->y_backward,
                           impl_->z_backward, impl_->surface_forward, impl_->surface_backward})
        if (plan) fftw_destroy_plan(plan);
}

void EigenstrainHalfSpace::Impl::make_plans() {
    // Row plans run on one thread each (rows are shared out between threads); the x transforms
    // of the whole spectrum use FFTW's threads.
    const int threads = std::max(1, transform_thread_count());
    const auto row_complex_stride = static_cast<std::ptrdiff_t>(row_complex);
    fftw_complex* spectrum = source_spectra[0].get();
    double* real = real_buffer.get();
    std::lock_guard<std::mutex> lock(fftw_planner_mutex());
    const fftw_iodim64 z_dim{padded_z, 1, 1};
    const fftw_iodim64 z_columns_forward{grid.ny, padded_z, spectrum_z};
    const fftw_iodim64 z_columns_backward{grid.ny, spectrum_z, padded_z};
    const fftw_iodim64 y_dim{padded_y, spectrum_z, spectrum_z};
    const fftw_iodim64 y_lines{spectrum_z, 1, 1};
    const fftw_iodim64 x_dim{padded_x, row_complex_stride, row_complex_stride};
    const fftw_iodim64 x_lines{row_complex_stride, 1, 1};
    z_forward = fftw_plan_guru64_dft_r2c(1, &z_dim, 1, &z_columns_forward, real, spectrum, FFTW_MEASURE);
    y_forward = fftw_plan_guru64_dft(1, &y_dim, 1, &y_lines, spectrum, spectrum, FFTW_FORWARD, FFTW_MEASURE);
    y_backward = fftw_plan_guru64_dft(1, &y_dim, 1, &y_lines, spectrum, spectrum, FFTW_BACKWARD, FFTW_MEASURE);
    z_backward = fftw_plan_guru64_dft_c2r(1, &z_dim, 1, &z_columns_backward, spectrum, real, FFTW_MEASURE);
    if (threads > 1) fftw_plan_with_nthreads(threads);
    x_forward = fftw_plan_guru64_dft(1, &x_dim, 1, &x_lines, spectrum, spectrum, FFTW_FORWARD, FFTW_MEASURE);
    x_backward = fftw_plan_guru64_dft(1, &x_dim, 1, &x_lines, spectrum, spectrum, FFTW_BACKWARD, FFTW_MEASURE);
    if (threads > 1) fftw_plan_with_nthreads(1);
    if (!z_forward || !y_forward || !x_forward || !x_backward || !y_backward || !z_backward)
        throw std::runtime_error("eigenstrain influence: FFTW could not plan");
    // Row plans are executed on row offsets of the arrays they were planned on: these must keep
    // the SIMD alignment of row 0.
    if (grid.nx > 1 && (fftw_alignment_of(real + row_real) != fftw_alignment_of(real) ||
                        fftw_alignment_of(reinterpret_cast<double*>(spectrum + row_complex)) !=
                            fftw_alignment_of(reinterpret_cast<double*>(spectrum))))
        throw std::logic_error("eigenstrain influence: row strides break the FFT alignment");
}

void EigenstrainHalfSpace::Impl::build_psi_spectra() {
    const int nx = grid.nx;
    const int ny = grid.ny;
    const double hx = 0.5 * grid.dx, hy = 0.5 * grid.dy, hz = 0.5 * dz;
    const auto& table = potential_table();
    // Sample every kernel on the quadrant di, dj >= 0 in one pass (the corner functions are
    // shared); the x and y parity of Psi,ijkl is (-1)^count.
    const std::size_t quadrant =
        static_cast<std::size_t>(nx) * static_cast<std::size_t>(ny) * static_cast<std::size_t>(padded_z);
    auto quadrant_index = [&](int di, int dj, int iz) {
        return (static_cast<std::size_t>(di) * static_cast<std::size_t>(ny) + static_cast<std::size_t>(dj)) *
                   static_cast<std::size_t>(padded_z) +
               static_cast<std::size_t>(iz);
    };
    std::vector<FftwArray<double>> samples;
    for (int n = 0; n < 15; ++n) {
        samples.push_back(fftw_array<double>(quadrant));
        std::fill(samples.back().get(), samples.back().get() + quadrant, 0.0);
    }
    parallel_for(nx, transform_thread_count(), [&](int di) {
        for (int dj = 0; dj < ny; ++dj)
            for (int offset = -(nz - 1); offset <= 2 * nz - 1; ++offset) {
                const CuboidPotentials p = cuboid_potentials(di * grid.dx, dj * grid.dy, offset * dz, hx, hy, hz);
                const int iz = (offset + padded_z) % padded_z;
                for (int n = 0; n < 15; ++n)
                    samples[static_cast<std::size_t>(n)][quadrant_index(di, dj, iz)] =
                        p.psi[static_cast<std::size_t>(n)];
            }
    });
    // Each kernel: mirrored into the full padded grid, transformed (one-off: estimated plan),
    // and its quarter kept.
    psi_quarter = fftw_array<fftw_complex>(static_cast<std::size_t>(quarter_x) * static_cast<std::size_t>(quarter_y) *
                                           static_cast<std::size_t>(spectrum_z) * 15);
    FftwArray<double> full = fftw_array<double>(real_count);
    FftwArray<fftw_complex> spectrum = fftw_array<fftw_complex>(complex_count);
    fftw_plan plan = nullptr;
    {
        const int threads = std::max(1, transform_thread_count());  // takes the planner lock itself
        std::lock_guard<std::mutex> lock(fftw_planner_mutex());
        if (threads > 1) fftw_plan_with_nthreads(threads);
        plan = fftw_plan_dft_r2c_3d(padded_x, padded_y, padded_z, full.get(), spectrum.get(), FFTW_ESTIMATE);
        if (threads > 1) fftw_plan_with_nthreads(1);
    }
    if (!plan) throw std::runtime_error("eigenstrain influence: FFTW could not plan");
    const auto full_index = [&](int ix, int iy, int iz) {
        return (static_cast<std::size_t>(ix) * static_cast<std::size_t>(padded_y) + static_cast<std::size_t>(iy)) *
                   static_cast<std::size_t>(padded_z) +
               static_cast<std::size_t>(iz);
    };
    for (int n = 0; n < 15; ++n) {
        std::fill(full.get(), full.get() + real_count, 0.0);
        const double* sample = samples[static_cast<std::size_t>(n)].get();
        const bool odd_x = table.counts[n][0] % 2 == 1, odd_y = table.counts[n][1] % 2 == 1;
        for (int di = 0; di < nx; ++di)
            for (int dj = 0; dj < ny; ++dj)
                for (int sx = 0; sx < 2; ++sx) {
                    if (sx == 1 && di == 0) continue;
                    for (int sy = 0; sy < 2; ++sy) {
                        if (sy == 1 && dj == 0) continue;
                        const double sign = ((sx == 1 && odd_x) != (sy == 1 && odd_y)) ? -1.0 : 1.0;
                        const int ix = sx == 0 ? di : padded_x - di;
                        const int iy = sy == 0 ? dj : padded_y - dj;
                        for (int iz = 0; iz < padded_z; ++iz)
                            full[full_index(ix, iy, iz)] = sign * sample[quadrant_index(di, dj, iz)];
                    }
                }
        samples[static_cast<std::size_t>(n)].reset();
        fftw_execute_dft_r2c(plan, full.get(), spectrum.get());
        for (int qx = 0; qx < quarter_x; ++qx)
            for (int qy = 0; qy < quarter_y; ++qy)
                for (int kz = 0; kz < spectrum_z; ++kz) {
                    const std::size_t source = (static_cast<std::size_t>(qx) * static_cast<std::size_t>(padded_y) +
                                                static_cast<std::size_t>(qy)) *
                                                   static_cast<std::size_t>(spectrum_z) +
                                               static_cast<std::size_t>(kz);
                    fftw_complex& target = psi_quarter[quarter_index(qx, qy, kz) + static_cast<std::size_t>(n)];
                    target[0] = spectrum[source][0];
                    target[1] = spectrum[source][1];
                }
    }
    std::lock_guard<std::mutex> lock(fftw_planner_mutex());
    fftw_destroy_plan(plan);
}

void EigenstrainHalfSpace::Impl::build_layer_spectra(std::vector<FftwArray<fftw_complex>>& spectra,
                                                     const LayerSample& sample) {
    // Per layer: sample the six component kernels on the quadrant of surface offsets (with the
    // component's x/y parity), Gauss rule 4 near the source, 2 elsewhere, and transform them.
    const GaussRule fine = gauss_rule(4);
    const GaussRule coarse = gauss_rule(2);
    std::vector<FftwArray<double>> samples;
    for (int c = 0; c < 6; ++c) samples.push_back(fftw_array<double>(surface_real));
    for (int layer = 0; layer < nz; ++layer) {
        const double depth = (layer + 0.5) * dz;
        for (auto& s : samples) std::fill(s.get(), s.get() + surface_real, 0.0);
        parallel_for(grid.nx, transform_thread_count(), [&](int di) {
            for (int dj = 0; dj < grid.ny; ++dj) {
                const double distance = std::hypot(std::max(0, di - 1) * grid.dx, std::max(0, dj - 1) * grid.dy);
                const double cell = std::max(grid.dx, grid.dy);
                const GaussRule& rule = std::hypot(distance, depth) < 3.0 * cell ? fine : coarse;
                const std::array<double, 6> value = sample(di, dj, depth, rule);
                for (int c = 0; c < 6; ++c)
                    store_quadrant(samples[static_cast<std::size_t>(c)].get(), di, dj, c,
                                   value[static_cast<std::size_t>(c)]);
            }
        });
        for (int c = 0; c < 6; ++c) {
            spectra.push_back(fftw_array<fftw_complex>(surface_complex));
            fftw_execute_dft_r2c(surface_forward, samples[static_cast<std::size_t>(c)].get(), spectra.back().get());
        }
    }
}

void EigenstrainHalfSpace::Impl::build_traction_spectra() {
    // cell average of 2 sigma_zz over the receiving surface cell, per unit eigenstrain component
    const double hx = 0.5 * grid.dx, hy = 0.5 * grid.dy, hz = 0.5 * dz;
    build_layer_spectra(traction_spectra, [&](int di, int dj, double depth, const GaussRule& rule) {
        std::array<double, 6> average{};
        for (std::size_t a = 0; a < rule.points.size(); ++a)
            for (std::size_t b = 0; b < rule.points.size(); ++b) {
                const double x = (di + rule.points[a]) * grid.dx;
                const double y = (dj + rule.points[b]) * grid.dy;
                const CuboidPotentials p = cuboid_potentials(x, y, -depth - 1e-9 * hz, hx, hy, hz);
                for (int c = 0; c < 6; ++c) {
                    SymmetricTensor unit{};
                    unit[static_cast<std::size_t>(c)] = 1.0;
                    const double szz = 2.0 * hooke(strain_from_potentials(p, unit, nu), youngs_modulus, nu)[2];
                    average[static_cast<std::size_t>(c)] += rule.weights[a] * rule.weights[b] * szz;
                }
            }
        return average;
    });
}

void EigenstrainHalfSpace::Impl::store_quadrant(double* samples, int di, int dj, int component, double value) const {
    // the kernels of component c are even or odd in x and y as the count of x (y) indices of c
    for (int sx = 0; sx < 2; ++sx) {
        if (sx == 1 && di == 0) continue;
        for (int sy = 0; sy < 2; ++sy) {
            if (sy == 1 && dj == 0) continue;
            const int ix = sx == 0 ? di : padded_x - di;
            const int iy = sy == 0 ? dj : padded_y - dj;
            const bool flip = ((sx == 1) && (parity_count(component, 0) % 2 == 1)) !=
                              ((sy == 1) && (parity_count(component, 1) % 2 == 1));
            samples[static_cast<std::size_t>(ix) * static_cast<std::size_t>(padded_y) + static_cast<std::size_t>(iy)] =
                flip ? -value : value;
        }
    }
}

void EigenstrainHalfSpace::Impl::build_displacement_spectra(const PatchStressFunction& unit_pressure_stress) {
    // K(di, dj) = (1 / (dx dy)) int_cuboid w_c sigma_c(x, y, z) dV, cuboid at (-di dx, -dj dy, z_k)
    // relative to the loaded cell, w = 1 (normal) or 2 (shear: e_ij and e_ji).
    build_layer_spectra(displacement_spectra, [&](int di, int dj, double depth, const GaussRule& rule) {
        std::array<double, 6> integral{};
        for (std::size_t a = 0; a < rule.points.size(); ++a)
            for (std::size_t b = 0; b < rule.points.size(); ++b)
                for (std::size_t g = 0; g < rule.points.size(); ++g) {
                    const double x = -(di + rule.points[a]) * grid.dx;
                    const double y = -(dj + rule.points[b]) * grid.dy;
                    const double z = depth + rule.points[g] * dz;
                    const SymmetricTensor stress = unit_pressure_stress(x, y, z);
                    const double w = rule.weights[a] * rule.weights[b] * rule.weights[g] * dz;
                    for (std::size_t c = 0; c < 6; ++c) integral[c] += w * (c < 3 ? 1.0 : 2.0) * stress[c];
                }
        return integral;
    });
}

void EigenstrainHalfSpace::Impl::surface_terms(const TensorLayers& eigenstrain) {
    const std::uint64_t key = fingerprint(eigenstrain);
    if (surface_cached && key == surface_key) return;
    const int nx = grid.nx, ny = grid.ny;
    for (fftw_complex* accumulator : {traction_accumulator.get(), displacement_accumulator.get()})
        std::fill(reinterpret_cast<double*>(accumulator), reinterpret_cast<double*>(accumulator) + 2 * surface_complex,
                  0.0);
    for (int k = 0; k < nz; ++k)
        for (int c = 0; c < 6; ++c) {
            const auto& layer = eigenstrain[static_cast<std::size_t>(c)][static_cast<std::size_t>(k)];
            if (layer.isZero(0.0)) continue;
            double* real = surface_real_buffer.get();
            std::fill(real, real + surface_real, 0.0);
            for (int i = 0; i < nx; ++i)
                for (int j = 0; j < ny; ++j)
                    real[static_cast<std::size_t>(i) * static_cast<std::size_t>(padded_y) +
                         static_cast<std::size_t>(j)] = layer(i, j);
            fftw_execute_dft_r2c(surface_forward, real, surface_spectrum.get());
            const std::size_t kernel_index = static_cast<std::size_t>(k * 6 + c);
            const fftw_complex* traction = traction_spectra[kernel_index].get();
            const fftw_complex* displacement = displacement_spectra[kernel_index].get();
            for (std::size_t q = 0; q < surface_complex; ++q) {
                const double sr = surface_spectrum[q][0], si = surface_spectrum[q][1];
                traction_accumulator[q][0] += traction[q][0] * sr - traction[q][1] * si;
                traction_accumulator[q][1] += traction[q][0] * si + traction[q][1] * sr;
                displacement_accumulator[q][0] += displacement[q][0] * sr - displacement[q][1] * si;
                displacement_accumulator[q][1] += displacement[q][0] * si + displacement[q][1] * sr;
            }
        }
    const double normalisation = 1.0 / static_cast<double>(surface_real);
    auto inverse = [&](fftw_complex* accumulator, Field& out) {
        fftw_execute_dft_c2r(surface_backward, accumulator, surface_real_buffer.get());
        out.resize(nx, ny);
        for (int i = 0; i < nx; ++i)
            for (int j = 0; j < ny; ++j)
                out(i, j) = normalisation *
                            surface_real_buffer[static_cast<std::size_t>(i) * static_cast<std::size_t>(padded_y) +
                                                static_cast<std::size_t>(j)];
    };
    inverse(traction_accumulator.get(), cached_pressure);
    inverse(displacement_accumulator.get(), cached_displacement);
    surface_key = key;
    surface_cached = true;
}

void EigenstrainHalfSpace::surface_displacement(const TensorLayers& eigenstrain, Field& displacement) {
    impl_->surface_terms(eigenstrain);
    displacement = impl_->cached_displacement;
}

void EigenstrainHalfSpace::Impl::forward(int component, const TensorLayers& eigenstrain) {
    // s of the cuboids at z-index k + nz, of the mirrors at nz - 1 - k (e_xz, e_yz reflected)
    const int nx = grid.nx, ny = grid.ny;
    const double trace_factor = nu / (1.0 - 2.0 * nu);
    const double mirror_sign = (component == 4 || component == 5) ? -1.0 : 1.0;
    fftw_complex* spectrum = source_spectra[static_cast<std::size_t>(component)].get();
    const auto& layers = eigenstrain[static_cast<std::size_t>(component)];
    parallel_for(static_cast<int>(padded_x), std::max(1, transform_thread_count()), [&](int ix) {
        fftw_complex* row = spectrum + static_cast<std::size_t>(ix) * row_complex;
        if (ix >= nx || !row_used[static_cast<std::size_t>(ix)]) {
            std::fill(reinterpret_cast<double*>(row), reinterpret_cast<double*>(row + row_complex), 0.0);
            return;
        }
        double* real = real_buffer.get() + static_cast<std::size_t>(ix) * row_real;
        for (int iy = 0; iy < ny; ++iy) {
            double* column = real + static_cast<std::size_t>(iy) * static_cast<std::size_t>(padded_z);
            for (int k = 0; k < nz; ++k) {
                double s = layers[static_cast<std::size_t>(k)](ix, iy);
                if (component < 3)
                    s += trace_factor * (eigenstrain[0][static_cast<std::size_t>(k)](ix, iy) +
                                         eigenstrain[1][static_cast<std::size_t>(k)](ix, iy) +
                                         eigenstrain[2][static_cast<std::size_t>(k)](ix, iy));
                column[k + nz] = s;
                column[nz - 1 - k] = mirror_sign * s;
            }
            std::fill(column + 2 * nz, column + padded_z, 0.0);
        }
        fftw_execute_dft_r2c(z_forward, real, row);
        std::fill(reinterpret_cast<double*>(row + static_cast<std::size_t>(ny) * static_cast<std::size_t>(spectrum_z)),
                  reinterpret_cast<double*>(row + row_complex), 0.0);
        fftw_execute_dft(y_forward, row, row);
    });
    fftw_execute_dft(x_forward, spectrum, spectrum);
}

void EigenstrainHalfSpace::Impl::combine() {
    // strain = M s per frequency. For each stored quarter (qx, qy), M is built for all kz at once
    // and applied to the (up to four) mirrored z lines; the loops over kz run over contiguous,
    // split real/imaginary scratch so that they vectorise. A line is read completely before it is
    // overwritten (in place).
    const double factor = -1.0 / (8.0 * std::numbers::pi * (1.0 - nu)) / static_cast<double>(real_count);
    const double phi_weight = 2.0 * (1.0 - nu);
    const OperatorTables& tables = operator_tables();
    const std::size_t lines = static_cast<std::size_t>(spectrum_z);
    fftw_complex* s_spectra[6];
    for (int c = 0; c < 6; ++c) s_spectra[c] = source_spectra[static_cast<std::size_t>(c)].get();
    const int threads = std::max(1, std::min(transform_thread_count(), quarter_x));
    std::vector<std::thread> workers;
    // per-thread scratch (M, Phi, s; real and imaginary parts), kept between calls
    const std::size_t scratch_size = 2 * (36 + 6 + 6) * lines;
    if (combine_scratch.size() < static_cast<std::size_t>(threads))
        combine_scratch.resize(static_cast<std::size_t>(threads));
    for (auto& scratch : combine_scratch) scratch.resize(scratch_size);
    auto work = [&](int first) {
        double* scratch = combine_scratch[static_cast<std::size_t>(first)].data();
        double* const m_real_data = scratch;
        double* const m_imag_data = m_real_data + 36 * lines;
        double* const phi_real_data = m_imag_data + 36 * lines;
        double* const phi_imag_data = phi_real_data + 6 * lines;
        double* const s_real_data = phi_imag_data + 6 * lines;
        double* const s_imag_data = s_real_data + 6 * lines;
        for (int qx = first; qx < quarter_x; qx += threads) {
            const int mirrors_x[2] = {qx, padded_x - qx};
            const int count_x = (qx == 0 || qx == grid.nx) ? 1 : 2;
            for (int qy = 0; qy < quarter_y; ++qy) {
                const fftw_complex* psi = psi_quarter.get() + quarter_index(qx, qy, 0);
                for (int p = 0; p < 6; ++p) {
                    const int* t = tables.phi_psi[p];
                    double* pr = phi_real_data + static_cast<std::size_t>(p) * lines;
                    double* pi = phi_imag_data + static_cast<std::size_t>(p) * lines;
                    for (std::size_t kz = 0; kz < lines; ++kz) {
                        const fftw_complex* v = psi + 15 * kz;
                        pr[kz] = 0.5 * (v[t[0]][0] + v[t[1]][0] + v[t[2]][0]);
                        pi[kz] = 0.5 * (v[t[0]][1] + v[t[1]][1] + v[t[2]][1]);
                    }
                }
                for (int c = 0; c < 6; ++c)
                    for (int d = 0; d < 6; ++d) {
                        const double w = d < 3 ? 1.0 : 2.0;
                        const int n = tables.psi_index[c][d];
                        double* mr = m_real_data + static_cast<std::size_t>(c * 6 + d) * lines;
                        double* mi = m_imag_data + static_cast<std::size_t>(c * 6 + d) * lines;
                        for (std::size_t kz = 0; kz < lines; ++kz) {
                            mr[kz] = -w * psi[15 * kz + static_cast<std::size_t>(n)][0];
                            mi[kz] = -w * psi[15 * kz + static_cast<std::size_t>(n)][1];
                        }
                        for (int t = 0; t < tables.phi_terms[c][d]; ++t) {
                            const std::size_t p = static_cast<std::size_t>(tables.phi_component[c][d][t]);
                            const double weight = phi_weight * tables.phi_multiplicity[c][d][t];
                            const double* pr = phi_real_data + p * lines;
                            const double* pi = phi_imag_data + p * lines;
                            for (std::size_t kz = 0; kz < lines; ++kz) {
                                mr[kz] += weight * pr[kz];
                                mi[kz] += weight * pi[kz];
                            }
                        }
                        for (std::size_t kz = 0; kz < lines; ++kz) {
                            mr[kz] *= factor;
                            mi[kz] *= factor;
                        }
                    }
                const int mirrors_y[2] = {qy, padded_y - qy};
                const int count_y = (qy == 0 || qy == grid.ny) ? 1 : 2;
                for (int a = 0; a < count_x; ++a)
                    for (int b = 0; b < count_y; ++b) {
                        const std::size_t base =
                            (static_cast<std::size_t>(mirrors_x[a]) * static_cast<std::size_t>(padded_y) +
                             static_cast<std::size_t>(mirrors_y[b])) *
                            lines;
                        double sign[6];
                        for (int d = 0; d < 6; ++d) {
                            sign[d] = ((a == 1 && tables.odd_x[d]) != (b == 1 && tables.odd_y[d])) ? -1.0 : 1.0;
                            const fftw_complex* line = s_spectra[d] + base;
                            double* sr = s_real_data + static_cast<std::size_t>(d) * lines;
                            double* si = s_imag_data + static_cast<std::size_t>(d) * lines;
                            for (std::size_t kz = 0; kz < lines; ++kz) {
                                sr[kz] = sign[d] * line[kz][0];
                                si[kz] = sign[d] * line[kz][1];
                            }
                        }
                        for (int c = 0; c < 6; ++c) {
                            fftw_complex* line = s_spectra[c] + base;
                            for (std::size_t kz = 0; kz < lines; ++kz) {
                                line[kz][0] = 0.0;
                                line[kz][1] = 0.0;
                            }
                            for (int d = 0; d < 6; ++d) {
                                const double* mr = m_real_data + static_cast<std::size_t>(c * 6 + d) * lines;
                                const double* mi = m_imag_data + static_cast<std::size_t>(c * 6 + d) * lines;
                                const double* sr = s_real_data + static_cast<std::size_t>(d) * lines;
                                const double* si = s_imag_data + static_cast<std::size_t>(d) * lines;
                                for (std::size_t kz = 0; kz < lines; ++kz) {
                                    line[kz][0] += mr[kz] * sr[kz] - mi[kz] * si[kz];
                                    line[kz][1] += mr[kz] * si[kz] + mi[kz] * sr[kz];
                                }
                            }
                            if (sign[c] < 0.0)
                                for (std::size_t kz = 0; kz < lines; ++kz) {
                                    line[kz][0] = -line[kz][0];
                                    line[kz][1] = -line[kz][1];
                                }
                        }
                    }
            }
        }
    };
    for (int t = 1; t < threads; ++t) workers.emplace_back(work, t);
    work(0);
    for (auto& w : workers) w.join();
}

void EigenstrainHalfSpace::Impl::backward(int component, TensorLayers& strain) {
    const int nx = grid.nx, ny = grid.ny;
    fftw_complex* spectrum = source_spectra[static_cast<std::size_t>(component)].get();
    fftw_execute_dft(x_backward, spectrum, spectrum);
    auto& out = strain[static_cast<std::size_t>(component)];
    parallel_for(nx, std::max(1, transform_thread_count()), [&](int ix) {
        fftw_complex* row = spectrum + static_cast<std::size_t>(ix) * row_complex;
        double* real = real_buffer.get() + static_cast<std::size_t>(ix) * row_real;
        fftw_execute_dft(y_backward, row, row);
        fftw_execute_dft_c2r(z_backward, row, real);
        for (int t = 0; t < nz; ++t) {
            Field& layer = out[static_cast<std::size_t>(t)];
            for (int iy = 0; iy < ny; ++iy)
                layer(ix, iy) = real[static_cast<std::size_t>(iy) * static_cast<std::size_t>(padded_z) +
                                     static_cast<std::size_t>(t + nz)];
        }
    });
}

void EigenstrainHalfSpace::apply(const TensorLayers& eigenstrain, TensorLayers& stress, Field& surface_pressure) {
    Impl& m = *impl_;
    const int nx = m.grid.nx, ny = m.grid.ny, nz = m.nz;
    const double nu = m.nu;
    for (int c = 0; c < 6; ++c) {
        const auto& component = eigenstrain[static_cast<std::size_t>(c)];
        if (component.size() != static_cast<std::size_t>(nz))
            throw std::invalid_argument("eigenstrain layers do not match the influence grid");
        for (const auto& layer : component)
            if (layer.rows() != nx || layer.cols() != ny)
                throw std::invalid_argument("eigenstrain layers do not match the influence grid");
    }
    // rows of the grid that hold any eigenstrain (a plastic zone is usually a small part of it)
    std::fill(m.row_used.begin(), m.row_used.end(), 0);
    for (const auto& component : eigenstrain)
        for (const auto& layer : component)
            for (int i = 0; i < nx; ++i)
                if (!m.row_used[static_cast<std::size_t>(i)] && !layer.row(i).isZero(0.0))
                    m.row_used[static_cast<std::size_t>(i)] = 1;

    for (int c = 0; c < 6; ++c) {
        auto& out = stress[static_cast<std::size_t>(c)];
        out.resize(static_cast<std::size_t>(nz));
        for (auto& layer : out) layer.resize(nx, ny);
    }
    for (int c = 0; c < 6; ++c) m.forward(c, eigenstrain);
    m.combine();
    TensorLayers& strain = stress;  // strain first, then converted to stress in place
    for (int c = 0; c < 6; ++c) m.backward(c, strain);

    const double trace_factor = nu / (1.0 - 2.0 * nu);
    const double two_mu = m.youngs_modulus / (1.0 + nu);
    for (int t = 0; t < nz; ++t)
        for (int i = 0; i < nx; ++i)
            for (int j = 0; j < ny; ++j) {
                // own cell: elastic strain = total strain - eigenstrain
                SymmetricTensor elastic{};
                for (int c = 0; c < 6; ++c)
                    elastic[static_cast<std::size_t>(c)] =
                        strain[static_cast<std::size_t>(c)][static_cast<std::size_t>(t)](i, j) -
                        eigenstrain[static_cast<std::size_t>(c)][static_cast<std::size_t>(t)](i, j);
                const double trace_term = trace_factor * (elastic[0] + elastic[1] + elastic[2]);
                for (int c = 0; c < 6; ++c)
                    stress[static_cast<std::size_t>(c)][static_cast<std::size_t>(t)](i, j) =
                        two_mu * (elastic[static_cast<std::size_t>(c)] + (c < 3 ? trace_term : 0.0));
            }

    // surface pressure p_s = sum over layers and components of T_{k,c} * e_{k,c}
    m.surface_terms(eigenstrain);
    surface_pressure = m.cached_pressure;
}

const Grid& EigenstrainHalfSpace::grid() const {
    return impl_->grid;
}
int EigenstrainHalfSpace::layers() const {
    return impl_->nz;
}
double EigenstrainHalfSpace::layer_thickness() const {
    return impl_->dz;
}

std::size_t EigenstrainHalfSpace::memory_bytes() const {
    const Impl& m = *impl_;
    const std::size_t psi = static_cast<std::size_t>(m.quarter_x) * static_cast<std::size_t>(m.quarter_y) *
                            static_cast<std::size_t>(m.spectrum_z) * 15 * sizeof(fftw_complex);
    return psi + 6 * m.complex_count * sizeof(fftw_complex) +
           static_cast<std::size_t>(m.grid.nx) * m.row_real * sizeof(double) +
           (m.traction_spectra.size() + m.displacement_spectra.size() + 3) * m.surface_complex * sizeof(fftw_complex) +
           m.surface_real * sizeof(double) + 2 * m.grid.size() * sizeof(double);
}

}  // namespace tribosim::numerics
