// Surface generation and processing: FFT-filtered Gaussian surface, its statistics, and the
// moving-average resampling of a measurement with twice the resolution (thesis 1 um -> 2 um).
#include <cmath>
#include <cstdio>

#include "bench.hpp"
#include "tribosim/numerics/random_surface.hpp"
#include "tribosim/numerics/surface_processing.hpp"
#include "tribosim/numerics/surface_statistics.hpp"

namespace {

int bench_surfaces(const tribosim::bench::Options& options) {
    using namespace tribosim;
    const int n = static_cast<int>(options.integer("size", 240, 8, 8192));
    const int repeats = static_cast<int>(options.integer("repeats", 5, 1, 1000));
    const double spacing = 2e-6;
    const Grid grid{n, n, spacing, spacing, Boundary::periodic};
    numerics::RandomSurfaceSpec spec;
    spec.rq = numerics::rq_from_ra(0.27e-6);
    spec.correlation_length_x = spec.correlation_length_y = 20e-6;

    double generate = 1e300, statistics = 1e300, resample = 1e300;
    Field height;
    numerics::SurfaceStatistics stats;
    const Grid fine{2 * n, 2 * n, spacing / 2, spacing / 2, Boundary::periodic};
    const Field measured = numerics::random_surface(fine, spec);
    for (int r = 0; r < repeats; ++r) {
        spec.seed = static_cast<std::uint64_t>(r + 1);
        double t0 = bench::now_seconds();
        height = numerics::random_surface(grid, spec);
        double t1 = bench::now_seconds();
        stats = numerics::surface_statistics(height, spacing, spacing, true);
        double t2 = bench::now_seconds();
        const Field coarse = numerics::moving_average_resample(measured, spacing / 2, spacing / 2, spacing, spacing);
        double t3 = bench::now_seconds();
        generate = std::min(generate, t1 - t0);
        statistics = std::min(statistics, t2 - t1);
        resample = std::min(resample, t3 - t2);
    }
    std::printf(
        "{\"bench\": \"surfaces\", \"size\": %d, \"repeats\": %d, \"generate_s\": %.6g, \"statistics_s\": %.6g, "
        "\"resample_2n_to_n_s\": %.6g, \"rq\": %.6g, \"ra\": %.6g, \"correlation_length_x\": %.6g, "
        "\"peak_memory_bytes\": %lld}\n",
        n, repeats, generate, statistics, resample, stats.rq, stats.ra, stats.correlation_length_x,
        bench::peak_memory_bytes());
    return 0;
}

}  // namespace

TRIBOSIM_BENCH("surfaces", "Gaussian surface generation, statistics and 2:1 moving-average resampling", bench_surfaces);
