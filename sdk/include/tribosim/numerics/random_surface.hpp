#pragma once
// Gaussian random rough surfaces by FFT filtering of white noise (Hu & Tonder 1992; Persson et
// al. 2005 for the self-affine spectrum). The field is periodic on the grid.
//
// Noise: std::mt19937_64 (its output sequence is fixed by the C++ standard) seeded with `seed`;
// each pair of 64-bit draws (a, b) gives u1 = ((a >> 11) + 1) 2^-53 in (0, 1] and
// u2 = (b >> 11) 2^-53 in [0, 1), and Box-Muller z0 = sqrt(-2 ln u1) cos(2 pi u2),
// z1 = sqrt(-2 ln u1) sin(2 pi u2) fill cells in row-major order (i ny + j). No
// std::*_distribution is used (their output is implementation-defined). The transforms are
// single-threaded FFTW_ESTIMATE plans, so the result is bit-identical for any thread count on
// one platform (libm and FFTW build fixed).
//
// Filter: H(qx, qy) = sqrt(C(qx, qy)), C the target power spectrum (angular wavenumbers, rad/m):
//   gaussian    ACF R = Rq^2 exp(-(tx/bx)^2 - (ty/by)^2)    C ~ exp(-(qx bx)^2/4 - (qy by)^2/4)
//   exponential ACF R = Rq^2 exp(-sqrt((tx/bx)^2 + (ty/by)^2))
//                                                           C ~ (1 + (qx bx)^2 + (qy by)^2)^(-3/2)
//   self_affine C ~ 1 for q < qr, (q/qr)^(-2(1+H)) for qr <= q <= qs, 0 for q > qs or q < qL
//               (q = |(qx, qy)|, qr = 2 pi/rolloff, qs = 2 pi/short cutoff, qL = 2 pi/long cutoff)
// bx, by are the correlation lengths: the lags at which the ACF falls to 1/e.
// The mean (q = 0) is removed and the realised field is scaled so that its rq equals the
// requested rq exactly (to rounding).
#include <cstdint>
#include <string>

#include "tribosim/grid.hpp"

namespace tribosim::numerics {

enum class SpectrumShape { gaussian, exponential, self_affine };

struct RandomSurfaceSpec {
    SpectrumShape shape = SpectrumShape::gaussian;
    double rq = 0.0;                       // m, > 0
    double correlation_length_x = 0.0;     // m (gaussian, exponential)
    double correlation_length_y = 0.0;     // m
    double hurst = 0.8;                    // 1, 0 < H < 1 (self_affine)
    double rolloff_wavelength = 0.0;       // m (self_affine), lambda_r
    double short_cutoff_wavelength = 0.0;  // m (self_affine), lambda_s; 0: 2 cells (Nyquist)
    double long_cutoff_wavelength = 0.0;   // m (self_affine), lambda_L; 0: none
    std::uint64_t seed = 0;
};

// The filter gain H(qx, qy) (arbitrary scale) for the spec.
double spectrum_filter(const RandomSurfaceSpec& spec, double qx, double qy);

// An nx-by-ny zero-mean surface with rq exactly spec.rq.
Field random_surface(const Grid& grid, const RandomSurfaceSpec& spec);

// random_surface, kept in the run's shared tables (shared_tables.hpp): the evaluations of a sweep
// on the same surface generate it once. The same field as random_surface.
Field shared_random_surface(const Grid& grid, const RandomSurfaceSpec& spec);

// The standard normal stream used by random_surface (exposed for tests): `count` values.
std::vector<double> standard_normal_stream(std::uint64_t seed, std::size_t count);

// Gaussian height distribution: Ra = Rq sqrt(2 / pi).
// Isotropic Gaussian-ACF surface of root-mean-square height `rq` (m) and 1/e correlation
// length (m): the reproducible rough surface of tests and benchmarks.
inline Field gaussian_random_surface(const Grid& grid, double rq, double correlation_length, std::uint64_t seed) {
    RandomSurfaceSpec spec;
    spec.rq = rq;
    spec.correlation_length_x = correlation_length;
    spec.correlation_length_y = correlation_length;
    spec.seed = seed;
    return random_surface(grid, spec);
}

inline double rq_from_ra(double ra) {
    return ra / 0.79788456080286536;
}
inline double ra_from_rq(double rq) {
    return rq * 0.79788456080286536;
}

}  // namespace tribosim::numerics
