// Elastic-plastic sphere contact by the SAM (sdk numerics/sam.hpp): the thesis case, an AISI
// 52100 sphere R = 0.5 mm on a flat of the same steel (E = 210 GPa, nu = 0.3, Swift B = 1750 MPa,
// C = 16, n = 0.067, alpha = 1e6), frictionless, both bodies plastic (identical), at
// `--load-factor` times Johnson's first-yield load, on `--size` x `--size` x `--depth` cuboids
// (grid over +-2.2 a, zone 2 a deep, a the Hertz radius at the load), `--steps` load steps.
// Reports time per plastic iteration and per contact solve, and memory per volume element.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <numbers>
#include <string>

#include "bench.hpp"
#include "tribosim/numerics/convolution.hpp"
#include "tribosim/numerics/sam.hpp"

namespace {

int bench_sam(const tribosim::bench::Options& options) {
    using namespace tribosim;
    using namespace tribosim::numerics;
    const int n = static_cast<int>(options.integer("size", 64, 8, 1024));
    const int layers = static_cast<int>(options.integer("depth", n / 2, 1, 1024));
    const double factor = options.number("load-factor", 100.0);
    const int steps = static_cast<int>(options.integer("steps", 5, 1, 10000));
    const double mu = options.number("friction", 0.0);
    const bool nested = options.flag("nested");
    const int threads = static_cast<int>(options.integer("threads", 2, 1, 1024));
    // FFTW wisdom as the CLI keeps it: with it, the setup is the kernel sampling, not planning
    const std::string wisdom = options.text("wisdom", default_wisdom_path());
    const bool wisdom_loaded = import_wisdom(wisdom);
    set_transform_threads(threads);
    const double youngs = 210e9, nu = 0.3, radius = 0.5e-3, pi = std::numbers::pi;
    const SwiftHardening swift;
    const double yield = swift.yield_stress(0.0);
    const double composite = youngs / (2.0 * (1.0 - nu * nu));
    const double p0_first = 1.613 * yield;  // von Mises first yield, nu = 0.3 (Johnson eq. 3.45)
    const double a_first = pi * p0_first * radius / (2.0 * composite);
    const double load_first = 2.0 / 3.0 * pi * a_first * a_first * p0_first;
    const double load = factor * load_first;
    const double a = a_first * std::cbrt(factor);
    const double spacing = 4.4 * a / n;  // grid over +-2.2 a, zone 2 a deep (as sam_sphere.json)
    const Grid grid{n, n, spacing, spacing, Boundary::non_periodic};
    Field separation(n, n);
    for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j) separation(i, j) = (grid.x(i) * grid.x(i) + grid.y(j) * grid.y(j)) / (2.0 * radius);
    separation -= separation.minCoeff();

    const double t0 = bench::now_seconds();
    SamSolver solver(grid, ElasticPair{youngs, nu, youngs, nu}, 1, swift, {}, layers, 2.0 * a);
    const double t1 = bench::now_seconds();
    SamSettings settings;
    settings.layers = layers;
    settings.max_depth = 2.0 * a;
    settings.load_steps = steps;
    settings.friction = mu;
    settings.counter_body_plastic = true;
    settings.nested_loops = nested;
    settings.contact.tolerance = 1e-10;
    PlasticState state;
    Field pressure;
    const SamResult result = solver.solve(separation, 0.0, load, settings, state, pressure);
    const double t2 = bench::now_seconds();
    const double cells = static_cast<double>(n) * n * layers;
    std::error_code ignored;
    std::filesystem::create_directories(std::filesystem::path(wisdom).parent_path(), ignored);
    const bool wisdom_saved = export_wisdom(wisdom);
    const int passes = std::max(1, result.plastic_iterations);
    std::printf(
        "{\"benchmark\": \"sam\", \"size\": %d, \"depth\": %d, \"load_factor\": %g, \"load\": %.6g, \"steps\": %d, "
        "\"threads\": %d, \"nested_loops\": %s, \"friction\": %g, \"converged\": %s, \"failure\": \"%s\", "
        "\"setup_seconds\": %.4g, \"solve_seconds\": %.4g, \"total_seconds\": %.4g, "
        "\"plastic_iterations\": %d, \"contact_solves\": %d, \"seconds_per_plastic_iteration\": %.4g, "
        "\"seconds_per_contact_solve\": %.4g, \"memory_bytes\": %zu, \"bytes_per_volume_element\": %.1f, "
        "\"peak_memory_bytes\": %lld, \"max_equivalent_plastic_strain\": %.6g, \"depth_max_over_a\": %.4f, "
        "\"residual_depth\": %.6g, \"max_pressure_over_yield\": %.5g, \"mean_pressure_over_yield\": %.5g, "
        "\"contact_radius_hertz\": %.6g, \"wisdom_loaded\": %s, \"wisdom_saved\": %s}\n",
        n, layers, factor, load, steps, threads, nested ? "true" : "false", mu, result.converged ? "true" : "false",
        result.failure.c_str(), t1 - t0, t2 - t1, t2 - t0, result.plastic_iterations, result.contact_iterations,
        solver.plastic_seconds() / passes, solver.contact_seconds() / std::max(1, result.contact_iterations),
        solver.memory_bytes(), solver.memory_bytes() / cells, bench::peak_memory_bytes(),
        result.max_equivalent_plastic_strain, result.depth_of_max / a, result.residual_depth,
        pressure.maxCoeff() / yield,
        result.contact.load / (static_cast<double>(result.contact.contact_points) * grid.cell_area()) / yield, a,
        wisdom_loaded ? "true" : "false", wisdom_saved ? "true" : "false");
    return 0;
}

}  // namespace

TRIBOSIM_BENCH("sam", "elastic-plastic sphere (thesis AISI 52100 case) by the SAM: --size N --depth M --load-factor F",
               bench_sam);
