// `tribosim bench thermal --size N [--tolerance T] [--repeats R] [--json]`: cost of the flash
// temperature model (Paper A) on an N x N grid: influence-coefficient build, temperature solve
// with global and local partition, each against one FFT convolution of the same size measured
// in the same run; and the accuracy of the kernel against quadrature tolerance and of the
// maximum temperature against grid size.
//
// Case: Hertz-distributed heat source of radius N/4 cells, body 1 zirconia (stationary),
// body 2 AISI 52100 moving at Pe = V a / (2 kappa_2) = 5 (Paper A's materials).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <string>
#include <vector>

#include "bench.hpp"
#include "tribosim/numerics/convolution.hpp"
#include "tribosim/numerics/flash_temperature.hpp"
#include "tribosim/numerics/moving_heat_source.hpp"

namespace {

using namespace tribosim;
using namespace tribosim::numerics;
using tribosim::bench::median_seconds;
using tribosim::bench::now_seconds;

constexpr double kZirconiaConductivity = 2.5, kZirconiaDiffusivity = 2.5 / (6000.0 * 400.0);
constexpr double kSteelConductivity = 45.0, kSteelDiffusivity = 45.0 / (7880.0 * 460.0);

Field hertz_source(const Grid& grid, double radius, double peak) {
    Field q = grid.zeros();
    for (int i = 0; i < grid.nx; ++i)
        for (int j = 0; j < grid.ny; ++j) {
            const double r2 = (grid.x(i) * grid.x(i) + grid.y(j) * grid.y(j)) / (radius * radius);
            if (r2 < 1.0) q(i, j) = peak * std::sqrt(1.0 - r2);
        }
    return q;
}

// accuracy of the kernel against the quadrature tolerance (reference: tolerance 1e-13) on a
// 64 x 64 grid, for a stationary body, cell Peclet numbers V h / (2 kappa) of 0.5 and 50,
// and a short heating time (Fourier number 0.01 of one cell); "estimate_max" is the
// Kronrod-minus-Gauss estimate, i.e. the error of the embedded 7-point Gauss rule
std::string kernel_accuracy_json(double h) {
    std::string accuracy = "[";
    const Grid small{64, 64, h, h, Boundary::non_periodic};
    struct Case {
        const char* name;
        HeatedBody body;
    };
    const Case cases[] = {
        {"stationary", HeatedBody{0.0, kSteelConductivity, kSteelDiffusivity}},
        {"cell_peclet_0.5", HeatedBody{2.0 * kSteelDiffusivity * 0.5 / h, kSteelConductivity, kSteelDiffusivity}},
        {"cell_peclet_50", HeatedBody{2.0 * kSteelDiffusivity * 50.0 / h, kSteelConductivity, kSteelDiffusivity}},
        {"fourier_0.01", HeatedBody{0.0, kSteelConductivity, kSteelDiffusivity, 0.01 * h * h / kSteelDiffusivity}},
    };
    bool first = true;
    for (const Case& c : cases) {
        const MovingHeatSourceKernel reference(small, c.body, {1e-13});
        for (double t : {1e-4, 1e-6, 1e-8, 1e-10}) {
            const double begin = now_seconds();
            const MovingHeatSourceKernel kernel(small, c.body, {t});
            const double seconds = now_seconds() - begin;
            double worst = 0.0, sum_error = 0.0, sum = 0.0;
            for (int di = -63; di <= 63; ++di)
                for (int dj = -63; dj <= 63; ++dj) {
                    const double e = std::abs(kernel.coefficient(di, dj) - reference.coefficient(di, dj));
                    worst = std::max(worst, e);
                    sum_error += e;
                    sum += reference.coefficient(di, dj);
                }
            char line[400];
            std::snprintf(line, sizeof line,
                          "%s{\"case\": \"%s\", \"tolerance\": %.1e, \"panels\": %d, \"nodes\": %d, "
                          "\"build_s\": %.4g, \"max_error_rel_self\": %.3e, \"sum_error_rel_sum\": %.3e, "
                          "\"estimate_max\": %.3e}",
                          first ? "" : ",\n   ", c.name, t, kernel.panels(), kernel.nodes(), seconds,
                          worst / reference.self_coefficient(), sum_error / sum, kernel.max_error_estimate());
            accuracy += line;
            first = false;
        }
    }
    accuracy += "]";
    return accuracy;
}

// maximum temperature of a uniform square (Pe = V l / (2 kappa) = 5) against grid size;
// reference: the whole square as one source, maximised along the centreline
std::string grid_accuracy_json(const KernelQuadrature& quadrature) {
    std::string grids = "[";
    const double l = 10e-6, square_speed = 2.0 * kSteelDiffusivity * 5.0 / l;
    const HeatedBody body{square_speed, kSteelConductivity, kSteelDiffusivity};
    double low = -l, high = l;  // golden-section maximum of the continuous temperature
    auto f = [&](double x) { return rectangle_surface_temperature(x, 0.0, l, l, body, 1e-12); };
    for (int k = 0; k < 100; ++k) {
        const double a = low + 0.382 * (high - low), b = low + 0.618 * (high - low);
        if (f(a) > f(b))
            high = b;
        else
            low = a;
    }
    const double exact = f(0.5 * (low + high));
    bool first = true;
    for (int cells : {5, 11, 21, 41, 81}) {
        const int points = cells + 2 * (cells / 2 + 1);
        const double dx = 2.0 * l / cells;
        const Grid square_grid{points, points, dx, dx, Boundary::non_periodic};
        const double begin = now_seconds();
        FlashTemperature solver(square_grid);
        Field q = square_grid.zeros(), out;
        const int offset = (points - cells) / 2;
        q.block(offset, offset, cells, cells).setConstant(1.0);
        solver.temperature_rise(body, quadrature, q, out);
        const double seconds = now_seconds() - begin;
        char line[300];
        std::snprintf(line, sizeof line,
                      "%s{\"cells_across\": %d, \"grid\": %d, \"max_error\": %.3e, \"seconds\": %.4g}",
                      first ? "" : ",\n   ", cells, points, out.maxCoeff() / exact - 1.0, seconds);
        grids += line;
        first = false;
    }
    grids += "]";
    return grids;
}

int bench_thermal(const tribosim::bench::Options& options) {
    const int n = static_cast<int>(options.integer("size", 128, 8, 4096));
    const double tolerance = options.number("tolerance", 1e-8);
    const int repeats = static_cast<int>(options.integer("repeats", 5, 1, 1000));
    const double h = 1e-6, radius = 0.25 * n * h, peak = 1e9;
    const Grid grid{n, n, h, h, Boundary::non_periodic};
    const double speed = 2.0 * kSteelDiffusivity * 5.0 / radius;
    FlashBody ball{HeatedBody{0.0, kZirconiaConductivity, kZirconiaDiffusivity}, 293.15};
    FlashBody plate{HeatedBody{speed, kSteelConductivity, kSteelDiffusivity}, 293.15};
    const KernelQuadrature quadrature{tolerance};

    // kernel build (quadrature and table), both bodies
    double start = now_seconds();
    const MovingHeatSourceKernel ball_kernel(grid, ball.heated, quadrature);
    const double ball_build = now_seconds() - start;
    start = now_seconds();
    const MovingHeatSourceKernel plate_kernel(grid, plate.heated, quadrature);
    const double plate_build = now_seconds() - start;

    // one FFT convolution of the same size
    Convolution convolution(grid);
    start = now_seconds();
    const KernelSpectrum spectrum =
        convolution.spectrum([&](int di, int dj) { return plate_kernel.coefficient(di, dj); });
    const double spectrum_seconds = now_seconds() - start;
    const Field source = hertz_source(grid, radius, peak);
    const Field contact = (source > 0.0).cast<double>();
    Field rise(n, n);
    convolution.apply(spectrum, source, rise);
    const double convolution_seconds =
        median_seconds(std::max(repeats, 10), [&] { convolution.apply(spectrum, source, rise); });

    // temperature solves (kernels cached after the first)
    FlashTemperature flash(grid);
    Field t1, t2, phi;
    FlashOptions global_options;
    global_options.partition = HeatPartition::global;
    global_options.quadrature = quadrature;
    start = now_seconds();
    flash.solve(ball, plate, source, contact, global_options, t1, t2, phi);
    const double first_solve = now_seconds() - start;  // includes building both kernels
    const double global_seconds =
        median_seconds(repeats, [&] { flash.solve(ball, plate, source, contact, global_options, t1, t2, phi); });
    FlashOptions local_options = global_options;
    local_options.partition = HeatPartition::local;
    FlashResult local_result;
    const double local_cold_seconds = median_seconds(repeats, [&] {
        flash.forget_partition();
        local_result = flash.solve(ball, plate, source, contact, local_options, t1, t2, phi);
    });
    const int cold_iterations = local_result.iterations;
    const double cold_residual = local_result.residual;
    const double max_temperature = std::max(t1.maxCoeff(), t2.maxCoeff());
    const double local_warm_seconds = median_seconds(
        repeats, [&] { local_result = flash.solve(ball, plate, source, contact, local_options, t1, t2, phi); });

    const std::string accuracy = kernel_accuracy_json(h);
    const std::string grids = grid_accuracy_json(quadrature);

    std::printf(
        "{\"benchmark\": \"thermal\", \"size\": %d, \"quadrature_tolerance\": %.1e, \"peclet_plate\": 5,\n"
        " \"kernel_build_s\": {\"stationary_ball\": %.4g, \"moving_plate\": %.4g},\n"
        " \"kernel_panels\": {\"stationary_ball\": %d, \"moving_plate\": %d},\n"
        " \"kernel_error_estimate\": {\"stationary_ball\": %.3e, \"moving_plate\": %.3e},\n"
        " \"spectrum_s\": %.4g, \"convolution_s\": %.4g, \"first_solve_with_kernels_s\": %.4g,\n"
        " \"global_solve_s\": %.4g, \"global_per_convolution\": %.3g,\n"
        " \"local_solve_cold_s\": %.4g, \"local_cold_per_convolution\": %.3g, \"local_cold_iterations\": %d,"
        " \"local_cold_residual\": %.3e,\n"
        " \"local_solve_warm_s\": %.4g, \"local_warm_per_convolution\": %.3g, \"local_warm_iterations\": %d,\n"
        " \"max_temperature_K\": %.6g, \"partition_to_ball\": %.5g,\n"
        " \"accuracy_vs_tolerance\": %s,\n \"accuracy_vs_grid\": %s,\n \"peak_memory_bytes\": %lld}\n",
        n, tolerance, ball_build, plate_build, ball_kernel.panels(), plate_kernel.panels(),
        ball_kernel.max_error_estimate(), plate_kernel.max_error_estimate(), spectrum_seconds, convolution_seconds,
        first_solve, global_seconds, global_seconds / convolution_seconds, local_cold_seconds,
        local_cold_seconds / convolution_seconds, cold_iterations, cold_residual, local_warm_seconds,
        local_warm_seconds / convolution_seconds, local_result.iterations, max_temperature,
        local_result.partition_to_body1, accuracy.c_str(), grids.c_str(), tribosim::bench::peak_memory_bytes());
    return 0;
}

}  // namespace

TRIBOSIM_BENCH("thermal", "flash temperature: kernel build, global/local partition solve vs one FFT convolution",
               bench_thermal);
