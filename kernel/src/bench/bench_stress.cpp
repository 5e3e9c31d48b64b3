// `tribosim bench stress --size N [--layers L] [--no-shear] [--line] [--repeats R]`: cost of the
// subsurface stress (numerics::SubsurfaceStress, stress.love) on an N x N grid: setup (coefficient
// tables and kernel spectra) and one compute of all six components on L layers, against the bare
// FFTs it needs (M forward transforms of the M inputs and 6 inverse transforms per layer) and
// against the former scheme (one apply_sum per component: 6 (M + 1) transforms per layer),
// measured in the same run.
//
// Case: Hertz pressure of radius N/4 cells, shear traction 0.1 of it (friction), AISI 52100
// (nu = 0.3); layers from the surface to a depth of the contact radius.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <vector>

#include "bench.hpp"
#include "tribosim/errors.hpp"
#include "tribosim/numerics/convolution.hpp"
#include "tribosim/numerics/love_stress.hpp"

namespace {

using namespace tribosim;
using namespace tribosim::numerics;
using tribosim::bench::median_seconds;
using tribosim::bench::now_seconds;

int bench_stress(const tribosim::bench::Options& options) {
    const long long size = options.integer("size", 160, 8, 2048);
    const long long layers = options.integer("layers", 1, 1, 200);
    const long long repeats = options.integer("repeats", 5, 1, 1000);
    const bool with_shear = !options.flag("no-shear");
    const bool line = options.flag("line");
    const int n = static_cast<int>(size);
    const double dx = 1e-6, radius = 0.25 * n * dx;
    const Grid grid{n, n, dx, dx, line ? Boundary::line_contact : Boundary::non_periodic};
    std::vector<double> depths;
    for (long long k = 0; k < layers; ++k)
        depths.push_back(layers == 1 ? 0.0 : radius * static_cast<double>(k) / static_cast<double>(layers - 1));

    Field pressure = grid.zeros();
    for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j) {
            const double r2 = (grid.x(i) * grid.x(i) + (line ? 0.0 : grid.y(j) * grid.y(j))) / (radius * radius);
            if (r2 < 1.0) pressure(i, j) = 2e9 * std::sqrt(1.0 - r2);
        }
    const Field shear = 0.1 * pressure;
    const Field* shear_input = with_shear ? &shear : nullptr;

    double start = now_seconds();
    SubsurfaceStress stress(grid, depths, 0.3, with_shear);
    const double setup = now_seconds() - start;
    std::array<VolumeField, kStressComponents> volume;
    stress.compute(pressure, shear_input, volume);  // shapes the outputs
    const double compute =
        median_seconds(static_cast<int>(repeats), [&] { stress.compute(pressure, shear_input, volume); });

    // the same layer 0 by the former scheme (one apply_sum per component), and the bare transforms
    Convolution convolution(grid);
    std::array<KernelSpectrum, kStressComponents> pressure_kernels, shear_kernels;
    const StressInfluence pressure_influence(grid, SurfaceLoad::pressure, depths[0], 0.3);
    const StressInfluence shear_influence(grid, SurfaceLoad::shear_x, depths[0], 0.3);
    for (int c = 0; c < kStressComponents; ++c) {
        pressure_kernels[c] = convolution.spectrum(pressure_influence.coefficients(static_cast<StressComponent>(c)));
        if (with_shear)
            shear_kernels[c] = convolution.spectrum(shear_influence.coefficients(static_cast<StressComponent>(c)));
    }
    std::array<Field, kStressComponents> former;
    const auto former_layer = [&] {
        for (int c = 0; c < kStressComponents; ++c) {
            if (with_shear)
                convolution.apply_sum({&pressure_kernels[c], &shear_kernels[c]}, {&pressure, &shear}, former[c]);
            else
                convolution.apply(pressure_kernels[c], pressure, former[c]);
        }
    };
    former_layer();
    const double former_per_layer = median_seconds(static_cast<int>(repeats), former_layer);
    double difference = 0.0, scale = 0.0;
    for (int c = 0; c < kStressComponents; ++c) {
        difference = std::max(difference, (former[c] - volume[c].layers[0]).abs().maxCoeff());
        scale = std::max(scale, former[c].abs().maxCoeff());
    }
    Field transformed;
    convolution.apply(pressure_kernels[0], pressure, transformed);
    const double one_convolution = median_seconds(
        static_cast<int>(repeats), [&] { convolution.apply(pressure_kernels[0], pressure, transformed); });
    // a convolution is one forward and one inverse transform (plus the product): half of it per transform
    const int inputs = with_shear ? 2 : 1;
    const double bare_per_layer = 0.5 * one_convolution * (inputs + kStressComponents);
    const double per_layer = compute / static_cast<double>(layers);

    std::printf(
        "{\"benchmark\": \"stress\", \"size\": %lld, \"boundary\": \"%s\", \"layers\": %lld, \"shear\": %s, "
        "\"setup_seconds\": %.4g, \"compute_seconds\": %.4g, \"compute_per_layer_seconds\": %.4g, "
        "\"one_convolution_seconds\": %.4g, \"bare_transforms_per_layer_seconds\": %.4g, "
        "\"compute_vs_bare_transforms\": %.3f, \"former_per_layer_seconds\": %.4g, \"speedup_vs_former\": %.3f, "
        "\"max_difference_vs_former\": %.3g, \"peak_memory_bytes\": %lld}\n",
        size, line ? "line_contact" : "non_periodic", layers, with_shear ? "true" : "false", setup, compute, per_layer,
        one_convolution, bare_per_layer, per_layer / bare_per_layer, former_per_layer, former_per_layer / per_layer,
        scale > 0.0 ? difference / scale : 0.0, tribosim::bench::peak_memory_bytes());
    return 0;
}

}  // namespace

TRIBOSIM_BENCH("stress",
               "subsurface stress (Love/Cerruti, DC-FFT): setup and compute vs the bare FFTs and the per-component "
               "scheme: --size N --layers L --no-shear --line --repeats R",
               bench_stress);
