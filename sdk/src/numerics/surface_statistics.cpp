#include "tribosim/numerics/surface_statistics.hpp"

#include <fftw3.h>

#include <algorithm>
#include <limits>
#include <numbers>
#include <stdexcept>

#include "tribosim/numerics/fftw_planner.hpp"

namespace tribosim::numerics {
namespace {

// Mean of h'(i, j) h'(i + lag, j) (axis 0) or h'(i, j) h'(i, j + lag) (axis 1) over the pairs
// that exist (all cells when periodic).
double lagged_product_mean(const Field& centred, int axis, int lag, bool periodic) {
    const int nx = static_cast<int>(centred.rows());
    const int ny = static_cast<int>(centred.cols());
    const int n_along = axis == 0 ? nx : ny;
    const int first_count = periodic ? n_along : n_along - lag;
    if (first_count <= 0) return std::numeric_limits<double>::quiet_NaN();
    double sum = 0.0;
    if (axis == 0) {
        for (int i = 0; i < first_count; ++i) {
            const int shifted = (i + lag) % nx;
            sum += (centred.row(i) * centred.row(shifted)).sum();
        }
        return sum / (static_cast<double>(first_count) * ny);
    }
    for (int i = 0; i < nx; ++i)
        for (int j = 0; j < first_count; ++j) sum += centred(i, j) * centred(i, (j + lag) % ny);
    return sum / (static_cast<double>(first_count) * nx);
}

double correlation_length(const Field& centred, int axis, double spacing, bool periodic, double threshold) {
    const int n_along = static_cast<int>(axis == 0 ? centred.rows() : centred.cols());
    const double variance = lagged_product_mean(centred, axis, 0, periodic);
    if (!(variance > 0.0)) return std::numeric_limits<double>::quiet_NaN();
    double previous = 1.0;
    for (int lag = 1; lag <= n_along / 2; ++lag) {
        const double value = lagged_product_mean(centred, axis, lag, periodic) / variance;
        if (value < threshold) {
            const double fraction = (previous - threshold) / (previous - value);
            return (lag - 1 + fraction) * spacing;
        }
        previous = value;
    }
    return std::numeric_limits<double>::quiet_NaN();
}

double rms_slope(const Field& height, int axis, double spacing, bool periodic) {
    const int nx = static_cast<int>(height.rows());
    const int ny = static_cast<int>(height.cols());
    const int n_along = axis == 0 ? nx : ny;
    if (n_along < 3) return std::numeric_limits<double>::quiet_NaN();
    const int begin = periodic ? 0 : 1;
    const int end = periodic ? n_along : n_along - 1;
    double sum = 0.0;
    long long count = 0;
    for (int k = begin; k < end; ++k) {
        const int next = (k + 1) % n_along;
        const int before = (k - 1 + n_along) % n_along;
        if (axis == 0) {
            sum += ((height.row(next) - height.row(before)) / (2.0 * spacing)).square().sum();
            count += ny;
        } else {
            sum += ((height.col(next) - height.col(before)) / (2.0 * spacing)).square().sum();
            count += nx;
        }
    }
    return std::sqrt(sum / static_cast<double>(count));
}

}  // namespace

SurfaceStatistics surface_statistics(const Field& height, double dx, double dy, bool periodic,
                                     double correlation_threshold) {
    if (height.size() == 0) throw std::invalid_argument("surface_statistics: empty field");
    SurfaceStatistics stats;
    const double count = static_cast<double>(height.size());
    stats.mean = height.mean();
    const Field centred = height - stats.mean;
    stats.ra = centred.abs().sum() / count;
    const double m2 = centred.square().sum() / count;
    stats.rq = std::sqrt(m2);
    if (m2 > 0.0) {
        stats.skewness = centred.cube().sum() / count / (m2 * stats.rq);
        stats.kurtosis = centred.square().square().sum() / count / (m2 * m2);
    } else {
        stats.skewness = std::numeric_limits<double>::quiet_NaN();
        stats.kurtosis = std::numeric_limits<double>::quiet_NaN();
    }
    stats.rms_slope_x = rms_slope(height, 0, dx, periodic);
    stats.rms_slope_y = rms_slope(height, 1, dy, periodic);
    stats.correlation_length_x = correlation_length(centred, 0, dx, periodic, correlation_threshold);
    stats.correlation_length_y = correlation_length(centred, 1, dy, periodic, correlation_threshold);
    stats.max_peak_height = centred.maxCoeff();
    stats.max_valley_depth = -centred.minCoeff();
    return stats;
}

std::vector<double> axis_autocorrelation(const Field& height, int axis, int max_lag, bool periodic) {
    const Field centred = height - height.mean();
    const double variance = lagged_product_mean(centred, axis, 0, periodic);
    std::vector<double> acf;
    acf.reserve(max_lag + 1);
    for (int lag = 0; lag <= max_lag; ++lag)
        acf.push_back(lagged_product_mean(centred, axis, lag, periodic) / variance);
    return acf;
}

PowerSpectrum radial_power_spectrum(const Field& height, double dx, double dy) {
    const int nx = static_cast<int>(height.rows());
    const int ny = static_cast<int>(height.cols());
    const int ny_half = ny / 2 + 1;
    double* real = fftw_alloc_real(static_cast<std::size_t>(nx) * ny);
    fftw_complex* spectrum = fftw_alloc_complex(static_cast<std::size_t>(nx) * ny_half);
    fftw_plan plan;
    {
        std::lock_guard<std::mutex> lock(fftw_planner_mutex());
        plan = fftw_plan_dft_r2c_2d(nx, ny, real, spectrum, FFTW_ESTIMATE);
    }
    const double mean = height.mean();
    for (int i = 0; i < nx; ++i)
        for (int j = 0; j < ny; ++j) real[static_cast<std::size_t>(i) * ny + j] = height(i, j) - mean;
    fftw_execute(plan);

    const double length_x = nx * dx, length_y = ny * dy;
    const double ring_width = 2.0 * std::numbers::pi / std::max(length_x, length_y);
    const double scale = dx * dy / (static_cast<double>(nx) * ny) / (4.0 * std::numbers::pi * std::numbers::pi);
    std::vector<double> sums, weights;
    for (int i = 0; i < nx; ++i) {
        const int kx = i <= nx / 2 ? i : i - nx;
        const double qx = 2.0 * std::numbers::pi * kx / length_x;
        for (int j = 0; j < ny_half; ++j) {
            const double qy = 2.0 * std::numbers::pi * j / length_y;
            const double q = std::hypot(qx, qy);
            if (q == 0.0) continue;
            const auto& c = spectrum[static_cast<std::size_t>(i) * ny_half + j];
            // columns 1 .. ceil(ny/2)-1 stand for themselves and their mirror image
            const double multiplicity = (j == 0 || (ny % 2 == 0 && j == ny / 2)) ? 1.0 : 2.0;
            const auto ring = static_cast<std::size_t>(std::lround(q / ring_width));
            if (ring >= sums.size()) {
                sums.resize(ring + 1, 0.0);
                weights.resize(ring + 1, 0.0);
            }
            sums[ring] += multiplicity * scale * (c[0] * c[0] + c[1] * c[1]);
            weights[ring] += multiplicity;
        }
    }
    {
        std::lock_guard<std::mutex> lock(fftw_planner_mutex());
        fftw_destroy_plan(plan);
    }
    fftw_free(real);
    fftw_free(spectrum);
    PowerSpectrum result;
    for (std::size_t ring = 0; ring < sums.size(); ++ring)
        if (weights[ring] > 0.0) {
            result.wavenumber.push_back(ring * ring_width);
            result.density.push_back(sums[ring] / weights[ring]);
        }
    return result;
}

PowerSpectrum axis_power_spectrum(const Field& height, double dx, double dy, int axis) {
    if (axis != 0 && axis != 1) throw std::invalid_argument("axis_power_spectrum: axis must be 0 (x) or 1 (y)");
    const int n = static_cast<int>(axis == 0 ? height.rows() : height.cols());
    const int lines = static_cast<int>(axis == 0 ? height.cols() : height.rows());
    const double d = axis == 0 ? dx : dy;
    if (n < 2 || lines < 1 || !(d > 0.0))
        throw std::invalid_argument("axis_power_spectrum: need 2 or more cells and d > 0");
    const int half = n / 2 + 1;
    double* real = fftw_alloc_real(static_cast<std::size_t>(n));
    fftw_complex* spectrum = fftw_alloc_complex(static_cast<std::size_t>(half));
    fftw_plan plan;
    {
        std::lock_guard<std::mutex> lock(fftw_planner_mutex());
        plan = fftw_plan_dft_r2c_1d(n, real, spectrum, FFTW_ESTIMATE);
    }
    std::vector<double> density(static_cast<std::size_t>(half), 0.0);
    for (int line = 0; line < lines; ++line) {
        double mean = 0.0;
        for (int k = 0; k < n; ++k) mean += axis == 0 ? height(k, line) : height(line, k);
        mean /= n;
        for (int k = 0; k < n; ++k) real[k] = (axis == 0 ? height(k, line) : height(line, k)) - mean;
        fftw_execute(plan);
        for (int k = 1; k < half; ++k) density[k] += spectrum[k][0] * spectrum[k][0] + spectrum[k][1] * spectrum[k][1];
    }
    {
        std::lock_guard<std::mutex> lock(fftw_planner_mutex());
        fftw_destroy_plan(plan);
    }
    fftw_free(real);
    fftw_free(spectrum);
    PowerSpectrum result;
    for (int k = 1; k < half; ++k) {
        // one-sided: the negative frequency doubles every term but the Nyquist one
        const double side = (n % 2 == 0 && k == n / 2) ? 1.0 : 2.0;
        result.wavenumber.push_back(2.0 * std::numbers::pi * k / (n * d));
        result.density.push_back(side * d / (2.0 * std::numbers::pi * n) * density[k] / lines);
    }
    return result;
}

GradientStatistics gradient_statistics(const Field& height, double dx, double dy, bool periodic) {
    const int nx = static_cast<int>(height.rows()), ny = static_cast<int>(height.cols());
    const int low = periodic ? 0 : 1;
    double sum_square = 0.0, sum_area = 0.0;
    std::size_t count = 0;
    for (int i = low; i < nx - low; ++i)
        for (int j = low; j < ny - low; ++j) {
            const int ip = (i + 1) % nx, im = (i - 1 + nx) % nx, jp = (j + 1) % ny, jm = (j - 1 + ny) % ny;
            const double hx = (height(ip, j) - height(im, j)) / (2.0 * dx);
            const double hy = (height(i, jp) - height(i, jm)) / (2.0 * dy);
            const double square = hx * hx + hy * hy;
            sum_square += square;
            // sqrt(1 + s) - 1 written so that small slopes keep their digits
            sum_area += square / (std::sqrt(1.0 + square) + 1.0);
            ++count;
        }
    GradientStatistics result;
    if (count == 0) return result;
    result.rms_gradient = std::sqrt(sum_square / static_cast<double>(count));
    result.developed_area_ratio = sum_area / static_cast<double>(count);
    return result;
}

}  // namespace tribosim::numerics
