// `tribosim bench contact --size N [--threads T] [--tolerance 1e-8] [--seed 1] [--wisdom PATH]
// [--plan-seconds 30] [--preconditioned] [--restart] [--coarse-to-fine] [--no-plain] --json`: the Polonsky-Keer solver
// on a reproducible Gaussian rough surface (Rq 0.27 um, correlation length 20 um, 1 um pixels, 250 MPa nominal
// pressure, steel on steel), against one bare FFT convolution of the same size made with the same plans, and against
// the textbook Polonsky-Keer loop of tests/support on the same surface (plain_*; max |dp| / max p between the two
// converged pressures in plain_max_pressure_difference). Times are wall clock and, in the *_cpu_* fields, CPU time of
// the process (robust to other work on the machine).
#include <algorithm>
#include <cmath>
#include <complex>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <mutex>
#include <numbers>
#include <string>
#include <vector>

#include <fftw3.h>

#include "bench.hpp"
#include "reference_polonsky_keer.hpp"
#include "tribosim/numerics/convolution.hpp"
#include "tribosim/numerics/fftw_planner.hpp"
#include "tribosim/numerics/polonsky_keer.hpp"
#include "tribosim/numerics/random_surface.hpp"

namespace {

using namespace tribosim;
using namespace tribosim::numerics;
using tribosim::bench::now_seconds;
using tribosim::testing::boussinesq_inverse;
using tribosim::testing::reference_polonsky_keer;
using tribosim::testing::ReferenceContactResult;
using tribosim::testing::ReferenceContactSettings;

// CPU time of this process: on a shared machine where other work takes the cores, wall time
// includes the time the process waited for one, CPU time does not
double cpu_seconds() {
    timespec time{};
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &time);
    return static_cast<double>(time.tv_sec) + 1e-9 * static_cast<double>(time.tv_nsec);
}

// 2x2 cell means: the surface on a twice coarser grid
Field coarsen(const Field& fine) {
    Field coarse(fine.rows() / 2, fine.cols() / 2);
    for (Eigen::Index i = 0; i < coarse.rows(); ++i)
        for (Eigen::Index j = 0; j < coarse.cols(); ++j) coarse(i, j) = fine.block(2 * i, 2 * j, 2, 2).mean();
    return coarse;
}

// The reference of the convolution timings: one bare zero-padded convolution as the standard
// DC-FFT does it, full 2D in-place r2c + real spectral product + c2r of the padded size, FFTW
// plans made the same way as the solver's (same flags, threads and wisdom).
class ReferenceConvolution {
public:
    ReferenceConvolution(const Convolution& convolution, int threads)
        : padded_x_(convolution.padded_nx()),
          padded_y_(convolution.padded_ny()),
          complex_y_(static_cast<std::size_t>(padded_y_ / 2 + 1)),
          complex_count_(static_cast<std::size_t>(padded_x_) * complex_y_),
          buffer_(fftw_alloc_complex(complex_count_)),
          kernel_(complex_count_, 1.0 / (static_cast<double>(padded_x_) * padded_y_)) {
        std::lock_guard<std::mutex> lock(fftw_planner_mutex());
        fftw_plan_with_nthreads(threads);
        double* real = reinterpret_cast<double*>(buffer_);
        forward_ = fftw_plan_dft_r2c_2d(padded_x_, padded_y_, real, buffer_, FFTW_MEASURE);
        backward_ = fftw_plan_dft_c2r_2d(padded_x_, padded_y_, buffer_, real, FFTW_MEASURE);
        fftw_plan_with_nthreads(1);
    }
    ReferenceConvolution(const ReferenceConvolution&) = delete;
    ReferenceConvolution& operator=(const ReferenceConvolution&) = delete;
    ~ReferenceConvolution() {
        {
            std::lock_guard<std::mutex> lock(fftw_planner_mutex());
            fftw_destroy_plan(forward_);
            fftw_destroy_plan(backward_);
        }
        fftw_free(buffer_);
    }

    // `repeats` timings of this convolution of `pressure` and of the solver's own (which
    // transforms only the non-zero rows, 3/4 of the work), interleaved
    void time(const Field& pressure, PolonskyKeerSolver& solver, int repeats) {
        Convolution& convolution = solver.convolution();
        for (int r = 0; r < repeats; ++r) {
            double t0 = now_seconds();
            const double c0 = cpu_seconds();
            double* real = reinterpret_cast<double*>(buffer_);
            const std::size_t stride = 2 * complex_y_;
            for (int i = 0; i < padded_x_; ++i) {
                double* row = real + static_cast<std::size_t>(i) * stride;
                if (i < pressure.rows()) {
                    for (int j = 0; j < pressure.cols(); ++j) row[j] = pressure(i, j);
                    std::fill(row + pressure.cols(), row + stride, 0.0);
                } else {
                    std::fill(row, row + stride, 0.0);
                }
            }
            fftw_execute_dft_r2c(forward_, real, buffer_);
            for (std::size_t c = 0; c < complex_count_; ++c) {
                buffer_[c][0] *= kernel_[c];
                buffer_[c][1] *= kernel_[c];
            }
            fftw_execute_dft_c2r(backward_, buffer_, real);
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
    }

    // the buffer and kernel, which are not the solver's memory
    long long bytes() const { return static_cast<long long>(complex_count_ * (sizeof(fftw_complex) + sizeof(double))); }

    std::vector<double> samples, cpu_samples, own_samples;

private:
    int padded_x_, padded_y_;
    std::size_t complex_y_, complex_count_;
    fftw_complex* buffer_;
    std::vector<double> kernel_;
    fftw_plan forward_ = nullptr, backward_ = nullptr;
};

double median(std::vector<double>& samples) {
    std::sort(samples.begin(), samples.end());
    return samples[samples.size() / 2];
}

struct ColdSolve {
    ContactResult result;
    double seconds = 0.0;
    double cpu_seconds = 0.0;
    double fft_convolution_seconds = 0.0;
    double fft_convolution_cpu_seconds = 0.0;
    double fft_convolution_min_seconds = 0.0;  // interference only slows down
    double solver_convolution_seconds = 0.0;
    long long reference_bytes = 0;
};

// The cold solve from `pressure`, with the convolutions timed before and after it (median of
// both) so that a busy machine affects both sides alike.
ColdSolve cold_solve(PolonskyKeerSolver& solver, const Field& separation, const ContactSettings& settings, int threads,
                     Field& pressure) {
    ReferenceConvolution reference(solver.convolution(), threads);
    const int repeats = std::max(5, static_cast<int>(1e7 / solver.grid().size()));
    reference.time(pressure, solver, repeats);
    ColdSolve cold;
    const double start = now_seconds();
    const double cpu_start = cpu_seconds();
    cold.result = solver.solve(separation, settings, pressure);
    cold.seconds = now_seconds() - start;
    cold.cpu_seconds = cpu_seconds() - cpu_start;
    reference.time(pressure, solver, repeats);
    cold.fft_convolution_seconds = median(reference.samples);
    cold.fft_convolution_cpu_seconds = median(reference.cpu_samples);
    cold.fft_convolution_min_seconds = reference.samples.front();
    cold.solver_convolution_seconds = median(reference.own_samples);
    cold.reference_bytes = reference.bytes();
    return cold;
}

struct ReferenceRuns {
    ReferenceContactResult plain, preconditioned, preconditioned_warm;
    double plain_seconds = 0.0, plain_cpu_seconds = 0.0, plain_difference = -1.0;
    double preconditioned_seconds = 0.0, preconditioned_difference = -1.0;
};

// The textbook loop (tests/support) on the same surface, tolerance, plans and kernel; then
// preconditioned, cold and warm (1 % step from its converged pressure). Differences are
// max |dp| / max p against the solver's `pressure`.
ReferenceRuns reference_runs(PolonskyKeerSolver& solver, const Field& separation, const ContactSettings& settings,
                             const Field& pressure) {
    const Grid& grid = solver.grid();
    Convolution& convolution = solver.convolution();
    ReferenceRuns runs;
    ReferenceContactSettings reference;
    reference.pressure_sum = settings.load / grid.cell_area();
    reference.tolerance = settings.tolerance;
    reference.max_iterations = settings.max_iterations;
    Field plain_pressure = grid.zeros();
    double start = now_seconds();
    const double cpu_start = cpu_seconds();
    runs.plain = reference_polonsky_keer(convolution, solver.normal_kernel(), separation, reference, plain_pressure);
    runs.plain_seconds = now_seconds() - start;
    runs.plain_cpu_seconds = cpu_seconds() - cpu_start;
    runs.plain_difference = (plain_pressure - pressure).abs().maxCoeff() / pressure.maxCoeff();

    const KernelSpectrum inverse = boussinesq_inverse(convolution, solver.composite_modulus());
    reference.preconditioner = &inverse;
    Field preconditioned_pressure = grid.zeros();
    start = now_seconds();
    runs.preconditioned =
        reference_polonsky_keer(convolution, solver.normal_kernel(), separation, reference, preconditioned_pressure);
    runs.preconditioned_seconds = now_seconds() - start;
    runs.preconditioned_difference = (preconditioned_pressure - pressure).abs().maxCoeff() / pressure.maxCoeff();
    reference.pressure_sum = 1.01 * settings.load / grid.cell_area();
    reference.warm_start = true;
    runs.preconditioned_warm =
        reference_polonsky_keer(convolution, solver.normal_kernel(), separation, reference, preconditioned_pressure);
    return runs;
}

// Solve on the twice coarser grid, inject the pressure, warm-start the fine solve; as JSON.
std::string coarse_to_fine(PolonskyKeerSolver& solver, const Field& separation, const ContactSettings& settings,
                           const ElasticPair& materials) {
    const Grid& grid = solver.grid();
    const int n = grid.nx;
    double start = now_seconds();
    Grid coarse_grid = grid;
    coarse_grid.nx = coarse_grid.ny = n / 2;
    coarse_grid.dx = coarse_grid.dy = 2.0 * grid.dx;
    PolonskyKeerSolver coarse_solver(coarse_grid, materials);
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
    return text;
}

int bench_contact(const tribosim::bench::Options& options) {
    const int n = static_cast<int>(options.integer("size", 512, 8, 8192));
    const int threads = static_cast<int>(options.integer("threads", 1, 1, 1024));
    const double tolerance = options.number("tolerance", 1e-8);
    const auto seed = static_cast<std::uint64_t>(options.integer("seed", 1, 0, 1LL << 62));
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
    const ColdSolve cold_run = cold_solve(solver, separation, settings, threads, pressure);
    const ContactResult& cold = cold_run.result;
    const double seconds = cold_run.seconds;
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
    const double overhead_ratio =
        seconds_per_iteration / (convolutions_per_iteration * cold_run.fft_convolution_seconds);
    const double cpu_seconds_per_iteration = cold_run.cpu_seconds / std::max(1, cold.iterations);
    const double overhead_ratio_cpu =
        cpu_seconds_per_iteration / (convolutions_per_iteration * cold_run.fft_convolution_cpu_seconds);
    const double overhead_ratio_own =
        seconds_per_iteration / (convolutions_per_iteration * cold_run.solver_convolution_seconds);

    const ReferenceRuns reference =
        options.flag("no-plain") ? ReferenceRuns{} : reference_runs(solver, separation, settings, pressure);
    const std::string coarse_json = options.flag("coarse-to-fine") && n % 2 == 0
                                        ? coarse_to_fine(solver, separation, settings, steel)
                                        : std::string("null");

    std::error_code ignored;
    std::filesystem::create_directories(std::filesystem::path(wisdom).parent_path(), ignored);
    const bool wisdom_saved = export_wisdom(wisdom);

    std::printf(
        "{\"benchmark\": \"contact\", \"size\": %d, \"threads\": %d, \"tolerance\": %g, \"converged\": %s, "
        "\"preconditioned_solver\": %s, \"direction_update\": \"%s\", \"iterations\": %d, \"residual\": %.3e, "
        "\"seconds\": %.6g, \"seconds_per_iteration\": %.6g, "
        "\"convolutions_per_iteration\": %.4f, \"fft_convolution_seconds\": %.6g, \"fft_convolution_min_seconds\": "
        "%.6g, "
        "\"overhead_ratio\": %.4f, \"solver_convolution_seconds\": %.6g, \"overhead_ratio_own\": %.4f, "
        "\"cpu_seconds\": %.6g, \"cpu_seconds_per_iteration\": %.6g, \"fft_convolution_cpu_seconds\": %.6g, "
        "\"overhead_ratio_cpu\": %.4f, "
        "\"setup_seconds\": %.6g, \"peak_memory_bytes\": %lld, \"baseline_memory_bytes\": %lld, \"bytes_per_point\": "
        "%.1f, "
        "\"contact_fraction\": %.4f, \"warm_start_iterations\": %d, \"warm_start_seconds\": %.6g, "
        "\"warm_start_load_change\": 0.01, \"plain_iterations\": %d, \"plain_converged\": %s, "
        "\"plain_seconds\": %.6g, \"plain_cpu_seconds\": %.6g, \"plain_convolutions\": %d, "
        "\"plain_max_pressure_difference\": %.3e, "
        "\"preconditioned_iterations\": %d, \"preconditioned_converged\": %s, \"preconditioned_convolutions\": %d, "
        "\"preconditioned_seconds\": %.6g, \"preconditioned_max_pressure_difference\": %.3e, "
        "\"preconditioned_warm_start_iterations\": %d, "
        "\"wisdom_loaded\": %s, \"wisdom_saved\": %s, \"coarse_to_fine\": %s}\n",
        n, threads, tolerance, cold.converged ? "true" : "false", settings.preconditioned ? "true" : "false",
        restart ? "restart" : "polak_ribiere", cold.iterations, cold.residual, seconds, seconds_per_iteration,
        convolutions_per_iteration, cold_run.fft_convolution_seconds, cold_run.fft_convolution_min_seconds,
        overhead_ratio, cold_run.solver_convolution_seconds, overhead_ratio_own, cold_run.cpu_seconds,
        cpu_seconds_per_iteration, cold_run.fft_convolution_cpu_seconds, overhead_ratio_cpu, setup_seconds, peak_memory,
        baseline_memory, static_cast<double>(peak_memory - baseline_memory - cold_run.reference_bytes) / grid.size(),
        static_cast<double>(cold.contact_points) / grid.size(), warm.iterations, warm_seconds,
        reference.plain.iterations, reference.plain.converged ? "true" : "false", reference.plain_seconds,
        reference.plain_cpu_seconds, reference.plain.convolutions, reference.plain_difference,
        reference.preconditioned.iterations, reference.preconditioned.converged ? "true" : "false",
        reference.preconditioned.convolutions, reference.preconditioned_seconds, reference.preconditioned_difference,
        reference.preconditioned_warm.iterations, wisdom_loaded ? "true" : "false", wisdom_saved ? "true" : "false",
        coarse_json.c_str());
    return cold.converged ? 0 : 3;
}

}  // namespace

TRIBOSIM_BENCH("contact", "Polonsky-Keer contact on a Gaussian rough surface: iterations, time, FFT overhead, memory",
               bench_contact);
