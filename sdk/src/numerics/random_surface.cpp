#include "tribosim/numerics/random_surface.hpp"

#include <fftw3.h>

#include <cmath>
#include <cstdio>
#include <numbers>
#include <random>
#include <stdexcept>

#include "tribosim/numerics/fftw_planner.hpp"
#include "tribosim/numerics/shared_tables.hpp"

namespace tribosim::numerics {

std::vector<double> standard_normal_stream(std::uint64_t seed, std::size_t count) {
    std::mt19937_64 engine(seed);
    constexpr double two_to_minus_53 = 1.0 / 9007199254740992.0;
    std::vector<double> values(count);
    for (std::size_t k = 0; k < count; k += 2) {
        const std::uint64_t a = engine();
        const std::uint64_t b = engine();
        const double u1 = static_cast<double>((a >> 11) + 1) * two_to_minus_53;  // (0, 1]
        const double u2 = static_cast<double>(b >> 11) * two_to_minus_53;        // [0, 1)
        const double radius = std::sqrt(-2.0 * std::log(u1));
        const double angle = 2.0 * std::numbers::pi * u2;
        values[k] = radius * std::cos(angle);
        if (k + 1 < count) values[k + 1] = radius * std::sin(angle);
    }
    return values;
}

double spectrum_filter(const RandomSurfaceSpec& spec, double qx, double qy) {
    switch (spec.shape) {
        case SpectrumShape::gaussian: {
            const double ax = qx * spec.correlation_length_x, ay = qy * spec.correlation_length_y;
            return std::exp(-(ax * ax + ay * ay) / 8.0);  // sqrt of exp(-(...)/4)
        }
        case SpectrumShape::exponential: {
            const double ax = qx * spec.correlation_length_x, ay = qy * spec.correlation_length_y;
            return std::pow(1.0 + ax * ax + ay * ay, -0.75);  // sqrt of (...)^(-3/2)
        }
        case SpectrumShape::self_affine: {
            const double q = std::hypot(qx, qy);
            const double two_pi = 2.0 * std::numbers::pi;
            const double q_rolloff = two_pi / spec.rolloff_wavelength;
            const double q_short = two_pi / spec.short_cutoff_wavelength;
            if (q > q_short * (1.0 + 1e-12)) return 0.0;
            if (spec.long_cutoff_wavelength > 0.0 && q < two_pi / spec.long_cutoff_wavelength * (1.0 - 1e-12))
                return 0.0;
            if (q < q_rolloff) return 1.0;
            return std::pow(q / q_rolloff, -(1.0 + spec.hurst));  // sqrt of (q/qr)^(-2(1+H))
        }
    }
    return 0.0;
}

Field random_surface(const Grid& grid, const RandomSurfaceSpec& input) {
    if (grid.nx < 2 || grid.ny < 1) throw std::invalid_argument("random_surface: grid too small");
    if (!(input.rq > 0.0)) throw std::invalid_argument("random_surface: rq must be positive");
    RandomSurfaceSpec spec = input;
    if (spec.shape == SpectrumShape::self_affine) {
        if (!(spec.hurst > 0.0 && spec.hurst < 1.0)) throw std::invalid_argument("random_surface: 0 < H < 1");
        if (spec.short_cutoff_wavelength <= 0.0) spec.short_cutoff_wavelength = 2.0 * std::max(grid.dx, grid.dy);
        if (spec.rolloff_wavelength <= 0.0) spec.rolloff_wavelength = std::max(grid.length_x(), grid.length_y());
    } else if (!(spec.correlation_length_x > 0.0 && spec.correlation_length_y > 0.0)) {
        throw std::invalid_argument("random_surface: correlation lengths must be positive");
    }

    const int nx = grid.nx, ny = grid.ny, ny_half = ny / 2 + 1;
    const std::size_t real_count = grid.size();
    const std::size_t complex_count = static_cast<std::size_t>(nx) * ny_half;
    double* real = fftw_alloc_real(real_count);
    fftw_complex* spectrum = fftw_alloc_complex(complex_count);
    if (real == nullptr || spectrum == nullptr) throw std::bad_alloc();
    fftw_plan forward, backward;
    {
        // Single-threaded estimate plans: deterministic, independent of the thread settings
        // other modules chose for their own plans.
        std::lock_guard<std::mutex> lock(fftw_planner_mutex());
        const int previous_threads = fftw_planner_nthreads();
        fftw_plan_with_nthreads(1);
        forward = fftw_plan_dft_r2c_2d(nx, ny, real, spectrum, FFTW_ESTIMATE);
        backward = fftw_plan_dft_c2r_2d(nx, ny, spectrum, real, FFTW_ESTIMATE);
        fftw_plan_with_nthreads(previous_threads);
    }
    const std::vector<double> noise = standard_normal_stream(spec.seed, real_count);
    std::copy(noise.begin(), noise.end(), real);
    fftw_execute(forward);

    const double two_pi = 2.0 * std::numbers::pi;
    double total_gain = 0.0;
    for (int i = 0; i < nx; ++i) {
        const int kx = i <= nx / 2 ? i : i - nx;
        const double qx = two_pi * kx / grid.length_x();
        for (int j = 0; j < ny_half; ++j) {
            const double qy = two_pi * j / grid.length_y();
            const double gain = (i == 0 && j == 0) ? 0.0 : spectrum_filter(spec, qx, qy);
            auto& c = spectrum[static_cast<std::size_t>(i) * ny_half + j];
            c[0] *= gain;
            c[1] *= gain;
            total_gain += gain;
        }
    }
    fftw_execute(backward);
    {
        std::lock_guard<std::mutex> lock(fftw_planner_mutex());
        fftw_destroy_plan(forward);
        fftw_destroy_plan(backward);
    }
    Field height(nx, ny);
    for (int i = 0; i < nx; ++i)
        for (int j = 0; j < ny; ++j) height(i, j) = real[static_cast<std::size_t>(i) * ny + j];
    fftw_free(real);
    fftw_free(spectrum);
    if (!(total_gain > 0.0)) throw std::invalid_argument("random_surface: the spectrum has no mode on this grid");

    height -= height.mean();
    const double realised_rq = std::sqrt(height.square().mean());
    if (!(realised_rq > 0.0)) throw std::invalid_argument("random_surface: the filtered field is zero");
    height *= spec.rq / realised_rq;
    return height;
}

Field shared_random_surface(const Grid& grid, const RandomSurfaceSpec& spec) {
    char key[512];
    std::snprintf(key, sizeof key,
                  "random surface: grid %d x %d, %.17g x %.17g m; shape %d, rq %.17g m, correlation lengths %.17g "
                  "%.17g m, hurst %.17g, wavelengths %.17g %.17g %.17g m, seed %llu",
                  grid.nx, grid.ny, grid.dx, grid.dy, static_cast<int>(spec.shape), spec.rq, spec.correlation_length_x,
                  spec.correlation_length_y, spec.hurst, spec.rolloff_wavelength, spec.short_cutoff_wavelength,
                  spec.long_cutoff_wavelength, static_cast<unsigned long long>(spec.seed));
    const SharedTable table = shared_table(key, [&] {
        const Field field = random_surface(grid, spec);
        return std::vector<double>(field.data(), field.data() + field.size());
    });
    return Eigen::Map<const Field>(table->data(), grid.nx, grid.ny);
}

}  // namespace tribosim::numerics
