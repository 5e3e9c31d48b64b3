#pragma once
// Areal roughness statistics of a height field (ISO 25178 style, discrete estimators).
// With h' = h - mean(h) over the N = nx ny cells:
//   ra  = (1/N) sum |h'|                    (Sa)
//   rq  = sqrt((1/N) sum h'^2)              (Sq)
//   skewness = (1/N) sum h'^3 / rq^3        (Ssk, 0 for a Gaussian surface)
//   kurtosis = (1/N) sum h'^4 / rq^4        (Sku, 3 for a Gaussian surface; not the excess)
//   rms_slope_x = sqrt(mean((dh/dx)^2)), dh/dx by central differences (2nd order); at the
//     edges of a non-periodic field one-sided differences are left out (interior points only)
//   max_peak_height = max(h') (Sp), max_valley_depth = -min(h') (Sv, positive)
//   correlation_length_x: the lag tau_x at which the normalised autocorrelation along x,
//     ACF(tau) = sum h'(x) h'(x + tau) / sum h'^2 (both sums over the pairs that exist; circular
//     for a periodic field), first falls below `threshold` (default 1/e), linearly interpolated
//     between lags. NaN when it does not fall below within half the field length.
#include <cmath>
#include <vector>

#include "tribosim/grid.hpp"

namespace tribosim::numerics {

struct SurfaceStatistics {
    double mean = 0.0;                  // m
    double ra = 0.0;                    // m
    double rq = 0.0;                    // m
    double skewness = 0.0;              // 1
    double kurtosis = 0.0;              // 1
    double rms_slope_x = 0.0;           // 1
    double rms_slope_y = 0.0;           // 1
    double correlation_length_x = 0.0;  // m (NaN: not reached)
    double correlation_length_y = 0.0;  // m (NaN: not reached)
    double max_peak_height = 0.0;       // m
    double max_valley_depth = 0.0;      // m
};

inline constexpr double kCorrelationThreshold = 0.36787944117144233;  // 1/e

// `periodic`: the field repeats (differences and lags wrap around).
SurfaceStatistics surface_statistics(const Field& height, double dx, double dy, bool periodic,
                                     double correlation_threshold = kCorrelationThreshold);

// Normalised autocorrelation along one axis (axis 0: x, 1: y) for lags 0 .. max_lag (cells).
std::vector<double> axis_autocorrelation(const Field& height, int axis, int max_lag, bool periodic);

// Radially averaged power spectral density of a periodic field:
//   C(q) = (dx dy / (nx ny)) |FFT(h')|^2 / (2 pi)^2     (m^4, q in rad/m, Persson/Jacobs 2017)
// averaged over rings of width dq = 2 pi / max(Lx, Ly). Rings with no sample are left out.
struct PowerSpectrum {
    std::vector<double> wavenumber;  // rad/m, ring centre
    std::vector<double> density;     // m^4
};
PowerSpectrum radial_power_spectrum(const Field& height, double dx, double dy);

// One-sided 1-D power spectral density along one axis (axis 0: x, 1: y), averaged over the
// lines of the other axis, of a field periodic along that axis (no window):
//   C1(q) = 2 d / (2 pi n) |FFT_line(h')|^2    (m^3, q = 2 pi k / (n d), k = 1 .. n/2)
// with the Nyquist term (even n) not doubled, so that sum_k C1(q_k) dq = the variance of the
// lines about their own mean (dq = 2 pi / (n d)).
PowerSpectrum axis_power_spectrum(const Field& height, double dx, double dy, int axis);

// Gradient statistics of ISO 25178 from central differences on the cells where both exist (all
// cells of a periodic field, the interior of a non-periodic one):
//   Sdq = sqrt(mean(hx^2 + hy^2))                     (root-mean-square gradient, 1)
//   Sdr = mean(sqrt(1 + hx^2 + hy^2)) - 1             (developed interfacial area ratio, 1)
struct GradientStatistics {
    double rms_gradient = 0.0;          // Sdq
    double developed_area_ratio = 0.0;  // Sdr
};
GradientStatistics gradient_statistics(const Field& height, double dx, double dy, bool periodic);

}  // namespace tribosim::numerics
