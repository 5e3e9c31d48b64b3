// `tribosim bench contact --size N [--threads T] [--tolerance 1e-8] [--seed 1] [--wisdom PATH]
// [--plan-seconds 30] [--preconditioned] [--restart] [--coarse-to-fine] [--no-plain] --json`: the Polonsky-Keer solver on a reproducible Gaussian
// rough surface (Rq 0.27 um, correlation length 20 um, 1 um pixels, 250 MPa nominal pressure,
// steel on steel), against one bare FFT convolution of the same size made with the same plans,
// and against a textbook Polonsky-Keer loop on the same surface (plain_*; max |dp| / max p
// between the two converged pressures in plain_max_pressure_difference). Times are wall clock
// and, in the *_cpu_* fields, CPU time of the process (robust to other work on the machine).
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <ctime>
#include <string>
#include <mutex>
#include <numbers>
#include <complex>
#include <cmath>
#include <vector>

#include <fftw3.h>

#include "bench.hpp"
#include "tribosim/numerics/convolution.hpp"
#include "tribosim/numerics/fftw_planner.hpp"
#include "tribosim/numerics/polonsky_keer.hpp"
#include "tribosim/numerics/random_surface.hpp"

namespace {

using namespace tribosim;
using namespace tribosim::numerics;
using tribosim::bench::now_seconds;

// CPU time of this process: on a shared machine where other work takes the cores, wall time
// includes the time the process waited for one, CPU time does not
double cpu_seconds() {
    timespec time{};
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &time);
    return static_cast<double>(time.tv_sec) + 1e-9 * static_cast<double>(time.tv_nsec);
}


// The textbook single-loop conjugate gradient of Polonsky & Keer (1999), load control, no
// hardness, as the reference for the solver's iteration count: every iteration recomputes
// u = K * p and convolves the direction (two convolutions), the contact set is {p > 0}, and
// it stops on the solver's rule dx dy sum |p - p_old| / F <= tolerance. Gap g = h + u - mean.
struct PlainResult {
    bool converged = false;
    int iterations = 0;
    int convolutions = 0;
};

// With `preconditioner` (the spectrum of an approximate inverse of K), the conjugate gradient is
// preconditioned: z = M * g on the contact set, its contact-set mean removed, t = z + delta t,
// delta = (g . z) / (g . z)_old (Vollebregt 2014, J. Comput. Phys. 257, FFT-based preconditioner
// M = E* |k| / 2, the inverse of the Boussinesq operator 2 / (E* |k|)). One more convolution per
// iteration. `warm_start`: start from `pressure` rescaled to the load.
PlainResult plain_polonsky_keer(Convolution& convolution, const KernelSpectrum& kernel, const Field& separation,
                                double pressure_sum, double tolerance, int max_iterations, Field& pressure,
                                const KernelSpectrum* preconditioner = nullptr, bool warm_start = false) {
    const Eigen::Index n = separation.size();
    const double* h = separation.data();
    Field displacement(separation.rows(), separation.cols()), gap = displacement, response = displacement;
    Field direction = Field::Zero(separation.rows(), separation.cols());
    Field previous = displacement, preconditioned = displacement;
    if (warm_start && pressure.sum() > 0.0) pressure *= pressure_sum / pressure.sum();
    else pressure.setConstant(pressure_sum / static_cast<double>(n));
    double* p = pressure.data();
    double* u = displacement.data();
    double* g = gap.data();
    double* t = direction.data();
    double* r = response.data();
    double G_old = 1.0;
    bool conjugate = false;  // delta of the paper: 0 on the first step and after nodes entered
    PlainResult result;
    for (int iteration = 1; iteration <= max_iterations; ++iteration) {
        result.iterations = iteration;
        convolution.input() = pressure;
        displacement = convolution.transform(kernel);
        ++result.convolutions;
        // gap relative to its mean over the contact set, G
        double gap_sum = 0.0;
        long contact = 0;
        for (Eigen::Index c = 0; c < n; ++c)
            if (p[c] > 0.0) {
                gap_sum += h[c] + u[c];
                ++contact;
            }
        const double gap_mean = gap_sum / static_cast<double>(contact);
        for (Eigen::Index c = 0; c < n; ++c) g[c] = h[c] + u[c] - gap_mean;
        double* z = g;
        if (preconditioner != nullptr) {
            for (Eigen::Index c = 0; c < n; ++c) previous.data()[c] = p[c] > 0.0 ? g[c] : 0.0;
            convolution.input() = previous;
            preconditioned = convolution.transform(*preconditioner);
            ++result.convolutions;
            z = preconditioned.data();
            double z_sum = 0.0;
            for (Eigen::Index c = 0; c < n; ++c)
                if (p[c] > 0.0) z_sum += z[c];
            const double z_mean = z_sum / static_cast<double>(contact);
            for (Eigen::Index c = 0; c < n; ++c) z[c] -= z_mean;
        }
        double G = 0.0;
        for (Eigen::Index c = 0; c < n; ++c)
            if (p[c] > 0.0) G += g[c] * z[c];
        // conjugate direction on the contact set
        const double factor = conjugate ? G / G_old : 0.0;
        G_old = G;
        for (Eigen::Index c = 0; c < n; ++c) t[c] = p[c] > 0.0 ? z[c] + factor * t[c] : 0.0;
        // r = K * t minus its contact-set mean, step length
        convolution.input() = direction;
        response = convolution.transform(kernel);
        ++result.convolutions;
        double response_sum = 0.0;
        for (Eigen::Index c = 0; c < n; ++c)
            if (p[c] > 0.0) response_sum += r[c];
        const double response_mean = response_sum / static_cast<double>(contact);
        double gap_direction = 0.0, response_direction = 0.0;
        for (Eigen::Index c = 0; c < n; ++c)
            if (p[c] > 0.0) {
                gap_direction += g[c] * t[c];
                response_direction += (r[c] - response_mean) * t[c];
            }
        const double tau = gap_direction / response_direction;
        // step, projection on p >= 0, overlapping nodes enter with the gap step
        previous = pressure;
        for (Eigen::Index c = 0; c < n; ++c)
            if (p[c] > 0.0) p[c] = std::max(0.0, p[c] - tau * t[c]);
        long entered = 0;
        for (Eigen::Index c = 0; c < n; ++c)
            if (p[c] == 0.0 && g[c] < 0.0) {
                p[c] = -tau * g[c];
                ++entered;
            }
        conjugate = entered == 0;
        // load balance and the stopping rule
        pressure *= pressure_sum / pressure.sum();
        const double change = (pressure - previous).abs().sum() / pressure_sum;
        if (!std::isfinite(change)) break;
        if (change <= tolerance) {
            result.converged = true;
            break;
        }
    }
    return result;
}

// 2x2 cell means: the surface on a twice coarser grid
Field coarsen(const Field& fine) {
    Field coarse(fine.rows() / 2, fine.cols() / 2);
    for (Eigen::Index i = 0; i < coarse.rows(); ++i)
        for (Eigen::Index j = 0; j < coarse.cols(); ++j) coarse(i, j) = fine.block(2 * i, 2 * j, 2, 2).mean();
    return coarse;
}

int bench_contact(const tribosim::bench::Options& options) {
    const int n = static_cast<int>(options.integer("size", 512));
    const int threads = static_cast<int>(options.integer("threads", 1));
    const double tolerance = options.number("tolerance", 1e-8);
    const auto seed = static_cast<std::uint64_t>(options.integer("seed", 1));
    const std::string wisdom = options.text("wisdom", default_wisdom_path());
    const double nominal_pressure = 250e6, rq = 0.27e-6, correlation_length = 20e-6;

    const long long baseline_memory = tribosim::bench::peak_memory_bytes();  // libraries, before any field
    set_planner_time_limit(options.number("plan-seconds", default_planner_time_limit));
    const bool wisdom_loaded = import_wisdom(wisdom);
    set_transform_threads(threads);

    Grid grid;
    grid.nx = grid.ny = n;
    grid.dx = grid.dy = 1e-6;
    grid.boundary = Boundary::non_periodic;
    Field separation;
    {
        const Field surface = gaussian_random_surface(grid, rq, correlation_length, seed);
        separation = surface.maxCoeff() - surface;
    }
    const ElasticPair steel{210e9, 0.3, 210e9, 0.3};

    double start = now_seconds();
    PolonskyKeerSolver solver(grid, steel);
    const double setup_seconds = now_seconds() - start;  // plans (or wisdom) and kernel spectrum

    ContactSettings settings;
    settings.load = nominal_pressure * grid.area();
    settings.tolerance = tolerance;
    settings.max_iterations = 100000;
    settings.preconditioned = options.flag("preconditioned");
    if (options.flag("restart")) settings.direction_update = ContactSettings::DirectionUpdate::restart;
    const bool restart = settings.direction_update == ContactSettings::DirectionUpdate::restart;
    Field pressure = grid.zeros();
    // The reference: one bare zero-padded convolution as the standard DC-FFT does it, full 2D
    // in-place r2c + real spectral product + c2r of the padded size, FFTW plans made the same way
    // (same flags, threads and wisdom). The solver's own convolution object transforms only the
    // non-zero rows (3/4 of the work); it is timed too. Both are timed before and after the
    // solve (median of both) so that a busy machine affects both sides alike.
    Convolution& convolution = solver.convolution();
    const int padded_x = convolution.padded_nx(), padded_y = convolution.padded_ny();
    const std::size_t complex_y = static_cast<std::size_t>(padded_y / 2 + 1);
    const std::size_t complex_count = static_cast<std::size_t>(padded_x) * complex_y;
    fftw_complex* reference_buffer = fftw_alloc_complex(complex_count);
    std::vector<double> reference_kernel(complex_count, 1.0 / (static_cast<double>(padded_x) * padded_y));
    fftw_plan reference_forward = nullptr, reference_backward = nullptr;
    {
        std::lock_guard<std::mutex> lock(fftw_planner_mutex());
        fftw_plan_with_nthreads(threads);
        double* real = reinterpret_cast<double*>(reference_buffer);
        reference_forward = fftw_plan_dft_r2c_2d(padded_x, padded_y, real, reference_buffer, FFTW_MEASURE);
        reference_backward = fftw_plan_dft_c2r_2d(padded_x, padded_y, reference_buffer, real, FFTW_MEASURE);
        fftw_plan_with_nthreads(1);
    }
    const int repeats = std::max(5, static_cast<int>(1e7 / grid.size()));
    std::vector<double> samples, cpu_samples, own_samples;
    auto time_convolutions = [&] {
        for (int r = 0; r < repeats; ++r) {
            double t0 = now_seconds();
            const double c0 = cpu_seconds();
            double* real = reinterpret_cast<double*>(reference_buffer);
            const std::size_t stride = 2 * complex_y;
            for (int i = 0; i < padded_x; ++i) {
                double* row = real + static_cast<std::size_t>(i) * stride;
                if (i < n) {
                    for (int j = 0; j < n; ++j) row[j] = pressure(i, j);
                    std::fill(row + n, row + stride, 0.0);
                } else {
                    std::fill(row, row + stride, 0.0);
                }
            }
            fftw_execute_dft_r2c(reference_forward, real, reference_buffer);
            for (std::size_t c = 0; c < complex_count; ++c) {
                reference_buffer[c][0] *= reference_kernel[c];
                reference_buffer[c][1] *= reference_kernel[c];
            }
            fftw_execute_dft_c2r(reference_backward, reference_buffer, real);
            double t1 = now_seconds();
            const double c1 = cpu_seconds();
            if (real[0] < -1.0) std::puts("");  // keep the result alive
            samples.push_back(t1 - t0);
            cpu_samples.push_back(c1 - c0);
            t0 = now_seconds();
            auto in = convolution.input();
            in = pressure;
            auto out = convolution.transform(solver.normal_kernel());
            t1 = now_seconds();
            if (out(0, 0) < -1.0) std::puts("");
            own_samples.push_back(t1 - t0);
        }
    };
    time_convolutions();
    start = now_seconds();
    double cpu_start = cpu_seconds();
    const ContactResult cold = solver.solve(separation, settings, pressure);
    const double seconds = now_seconds() - start;
    const double solve_cpu_seconds = cpu_seconds() - cpu_start;
    time_convolutions();
    std::sort(samples.begin(), samples.end());
    std::sort(cpu_samples.begin(), cpu_samples.end());
    const double fft_convolution_seconds = samples[samples.size() / 2];
    const double fft_convolution_cpu_seconds = cpu_samples[cpu_samples.size() / 2];
    const double fft_convolution_min_seconds = samples.front();  // interference only slows down
    std::sort(own_samples.begin(), own_samples.end());
    const double solver_convolution_seconds = own_samples[own_samples.size() / 2];
    {
        std::lock_guard<std::mutex> lock(fftw_planner_mutex());
        fftw_destroy_plan(reference_forward);
        fftw_destroy_plan(reference_backward);
    }
    fftw_free(reference_buffer);
    const long long peak_memory = tribosim::bench::peak_memory_bytes();

    // warm start after a 1 % load increase
    Field warm_pressure = pressure;
    ContactSettings warm_settings = settings;
    warm_settings.load *= 1.01;
    warm_settings.warm_start = true;
    start = now_seconds();
    const ContactResult warm = solver.solve(separation, warm_settings, warm_pressure);
    const double warm_seconds = now_seconds() - start;

    const double seconds_per_iteration = seconds / std::max(1, cold.iterations);
    const double convolutions_per_iteration = static_cast<double>(cold.convolutions) / std::max(1, cold.iterations);
    const double overhead_ratio = seconds_per_iteration / (convolutions_per_iteration * fft_convolution_seconds);
    const double cpu_seconds_per_iteration = solve_cpu_seconds / std::max(1, cold.iterations);
    const double overhead_ratio_cpu =
        cpu_seconds_per_iteration / (convolutions_per_iteration * fft_convolution_cpu_seconds);
    const double overhead_ratio_own = seconds_per_iteration / (convolutions_per_iteration * solver_convolution_seconds);
    // the reference's buffer and kernel are not the solver's memory
    const long long reference_bytes = static_cast<long long>(complex_count * (sizeof(fftw_complex) + sizeof(double)));

    // the textbook loop on the same surface, tolerance, plans and kernel
    PlainResult plain;
    double plain_seconds = 0.0, plain_cpu_seconds = 0.0, plain_difference = -1.0;
    if (!options.flag("no-plain")) {
        Field plain_pressure = grid.zeros();
        start = now_seconds();
        cpu_start = cpu_seconds();
        plain = plain_polonsky_keer(convolution, solver.normal_kernel(), separation, settings.load / grid.cell_area(),
                                    tolerance, settings.max_iterations, plain_pressure);
        plain_seconds = now_seconds() - start;
        plain_cpu_seconds = cpu_seconds() - cpu_start;
        plain_difference = (plain_pressure - pressure).abs().maxCoeff() / pressure.maxCoeff();
    }
    // the same loop preconditioned, cold and warm (1 % step from its converged pressure)
    PlainResult preconditioned, preconditioned_warm;
    double preconditioned_seconds = 0.0, preconditioned_difference = -1.0;
    if (!options.flag("no-plain")) {
        const double composite = steel.composite_modulus();
        const double smallest_k = 2.0 * std::numbers::pi / (convolution.padded_nx() * grid.dx);
        const KernelSpectrum inverse = convolution.spectrum_from_frequency([&](double kx, double ky) {
            return std::complex<double>(0.5 * composite * std::max(std::hypot(kx, ky), smallest_k), 0.0);
        });
        Field preconditioned_pressure = grid.zeros();
        start = now_seconds();
        preconditioned = plain_polonsky_keer(convolution, solver.normal_kernel(), separation,
                                             settings.load / grid.cell_area(), tolerance, settings.max_iterations,
                                             preconditioned_pressure, &inverse);
        preconditioned_seconds = now_seconds() - start;
        preconditioned_difference = (preconditioned_pressure - pressure).abs().maxCoeff() / pressure.maxCoeff();
        preconditioned_warm = plain_polonsky_keer(convolution, solver.normal_kernel(), separation,
                                                  1.01 * settings.load / grid.cell_area(), tolerance,
                                                  settings.max_iterations, preconditioned_pressure, &inverse, true);
    }

    std::string coarse_to_fine = "null";
    if (options.flag("coarse-to-fine") && n % 2 == 0) {
        // solve on the twice coarser grid, inject the pressure, warm-start the fine solve
        start = now_seconds();
        Grid coarse_grid = grid;
        coarse_grid.nx = coarse_grid.ny = n / 2;
        coarse_grid.dx = coarse_grid.dy = 2.0 * grid.dx;
        PolonskyKeerSolver coarse_solver(coarse_grid, steel);
        const double coarse_setup = now_seconds() - start;
        start = now_seconds();
        Field coarse_separation = coarsen(separation);
        coarse_separation -= coarse_separation.minCoeff();
        Field coarse_pressure = coarse_grid.zeros();
        const ContactResult coarse = coarse_solver.solve(coarse_separation, settings, coarse_pressure);
        Field guess(n, n);
        for (int i = 0; i < n; ++i)
            for (int j = 0; j < n; ++j) guess(i, j) = coarse_pressure(i / 2, j / 2);
        ContactSettings fine_settings = settings;
        fine_settings.warm_start = true;
        const ContactResult fine = solver.solve(separation, fine_settings, guess);
        const double total = now_seconds() - start;
        char text[512];
        std::snprintf(text, sizeof text,
                      "{\"coarse_iterations\": %d, \"fine_iterations\": %d, \"seconds\": %.6g, "
                      "\"coarse_setup_seconds\": %.6g, \"converged\": %s}",
                      coarse.iterations, fine.iterations, total, coarse_setup, fine.converged ? "true" : "false");
        coarse_to_fine = text;
    }

    std::error_code ignored;
    std::filesystem::create_directories(std::filesystem::path(wisdom).parent_path(), ignored);
    const bool wisdom_saved = export_wisdom(wisdom);

    std::printf(
        "{\"benchmark\": \"contact\", \"size\": %d, \"threads\": %d, \"tolerance\": %g, \"converged\": %s, "
        "\"preconditioned_solver\": %s, \"direction_update\": \"%s\", \"iterations\": %d, \"residual\": %.3e, \"seconds\": %.6g, \"seconds_per_iteration\": %.6g, "
        "\"convolutions_per_iteration\": %.4f, \"fft_convolution_seconds\": %.6g, \"fft_convolution_min_seconds\": %.6g, "
        "\"overhead_ratio\": %.4f, \"solver_convolution_seconds\": %.6g, \"overhead_ratio_own\": %.4f, "
        "\"cpu_seconds\": %.6g, \"cpu_seconds_per_iteration\": %.6g, \"fft_convolution_cpu_seconds\": %.6g, "
        "\"overhead_ratio_cpu\": %.4f, "
        "\"setup_seconds\": %.6g, \"peak_memory_bytes\": %lld, \"baseline_memory_bytes\": %lld, \"bytes_per_point\": %.1f, "
        "\"contact_fraction\": %.4f, \"warm_start_iterations\": %d, \"warm_start_seconds\": %.6g, "
        "\"warm_start_load_change\": 0.01, \"plain_iterations\": %d, \"plain_converged\": %s, "
        "\"plain_seconds\": %.6g, \"plain_cpu_seconds\": %.6g, \"plain_convolutions\": %d, \"plain_max_pressure_difference\": %.3e, "
        "\"preconditioned_iterations\": %d, \"preconditioned_converged\": %s, \"preconditioned_convolutions\": %d, "
        "\"preconditioned_seconds\": %.6g, \"preconditioned_max_pressure_difference\": %.3e, "
        "\"preconditioned_warm_start_iterations\": %d, "
        "\"wisdom_loaded\": %s, \"wisdom_saved\": %s, \"coarse_to_fine\": %s}\n",
        n, threads, tolerance, cold.converged ? "true" : "false", settings.preconditioned ? "true" : "false", restart ? "restart" : "polak_ribiere", cold.iterations, cold.residual, seconds,
        seconds_per_iteration, convolutions_per_iteration, fft_convolution_seconds, fft_convolution_min_seconds,
        overhead_ratio, solver_convolution_seconds, overhead_ratio_own, solve_cpu_seconds,
        cpu_seconds_per_iteration, fft_convolution_cpu_seconds, overhead_ratio_cpu, setup_seconds,
        peak_memory, baseline_memory, static_cast<double>(peak_memory - baseline_memory - reference_bytes) / grid.size(),
        static_cast<double>(cold.contact_points) / grid.size(), warm.iterations, warm_seconds, plain.iterations,
        plain.converged ? "true" : "false", plain_seconds, plain_cpu_seconds, plain.convolutions, plain_difference,
        preconditioned.iterations, preconditioned.converged ? "true" : "false", preconditioned.convolutions,
        preconditioned_seconds, preconditioned_difference, preconditioned_warm.iterations,
        wisdom_loaded ? "true" : "false", wisdom_saved ? "true" : "false", coarse_to_fine.c_str());
    return cold.converged ? 0 : 3;
}

}  // namespace

TRIBOSIM_BENCH("contact", "Polonsky-Keer contact on a Gaussian rough surface: iterations, time, FFT overhead, memory",
               bench_contact);
