// FFT convolution against direct summation on small grids, all boundaries, even and
// non-even kernels.
#include <catch2/catch.hpp>

#include <cmath>
#include <complex>
#include <random>

#include "tribosim/numerics/convolution.hpp"

using tribosim::Boundary;
using tribosim::Field;
using tribosim::Grid;
using tribosim::numerics::Convolution;
using tribosim::numerics::KernelSpectrum;

namespace {

Grid make_grid(int nx, int ny, Boundary boundary) {
    Grid grid;
    grid.nx = nx;
    grid.ny = ny;
    grid.dx = 1e-6;
    grid.dy = 1.5e-6;
    grid.boundary = boundary;
    return grid;
}

// offset of cell i from cell k in a direction of n cells, wrapped to -(n/2)..(n-1)/2 if periodic
int wrapped(int d, int n, bool periodic) {
    if (!periodic) return d;
    int r = ((d % n) + n) % n;
    return r <= (n - 1) / 2 ? r : r - n;
}

Field direct(const Grid& grid, const std::function<double(int, int)>& kernel, const Field& in) {
    Field out = grid.zeros();
    for (int i = 0; i < grid.nx; ++i)
        for (int j = 0; j < grid.ny; ++j) {
            double sum = 0.0;
            for (int k = 0; k < grid.nx; ++k)
                for (int l = 0; l < grid.ny; ++l)
                    sum +=
                        kernel(wrapped(i - k, grid.nx, grid.periodic_x()), wrapped(j - l, grid.ny, grid.periodic_y())) *
                        in(k, l);
            out(i, j) = sum;
        }
    return out;
}

Field random_field(const Grid& grid, unsigned seed) {
    std::mt19937 generator(seed);
    std::uniform_real_distribution<double> uniform(-1.0, 1.0);
    Field field = grid.zeros();
    for (Eigen::Index c = 0; c < field.size(); ++c) field.data()[c] = uniform(generator);
    return field;
}

double relative_error(const Field& result, const Field& reference) {
    return (result - reference).abs().maxCoeff() / reference.abs().maxCoeff();
}

// even in both offsets (like Boussinesq)
double even_kernel(int di, int dj) {
    return 1.0 / (1.0 + di * di + 0.7 * dj * dj);
}
// no symmetry at all (like a thermal or Cerruti kernel)
double odd_kernel(int di, int dj) {
    return std::exp(-0.3 * (di + 2.0)) * (di > -2 ? 1.0 : 0.2) / (1.0 + std::abs(dj)) + 0.05 * dj + 0.01 * di * dj;
}

}  // namespace

TEST_CASE("FFT convolution matches direct summation", "[convolution]") {
    const auto boundary = GENERATE(Boundary::non_periodic, Boundary::periodic, Boundary::line_contact);
    const auto shape = GENERATE(std::pair{8, 8}, std::pair{7, 5}, std::pair{1, 6}, std::pair{6, 1});
    const Grid grid = make_grid(shape.first, shape.second, boundary);
    CAPTURE(tribosim::to_string(boundary), grid.nx, grid.ny);
    Convolution convolution(grid);
    CHECK(convolution.padded_nx() == (grid.periodic_x() ? grid.nx : 2 * grid.nx));
    CHECK(convolution.padded_ny() == (grid.periodic_y() ? grid.ny : 2 * grid.ny));
    const Field in = random_field(grid, 42);

    SECTION("even kernel: real spectrum") {
        const KernelSpectrum spectrum = convolution.spectrum(even_kernel);
        CHECK(spectrum.is_real());
        Field out;
        convolution.apply(spectrum, in, out);
        CHECK(relative_error(out, direct(grid, even_kernel, in)) < 1e-12);
    }
    SECTION("non-even kernel: complex spectrum") {
        const KernelSpectrum spectrum = convolution.spectrum(odd_kernel);
        CHECK_FALSE(spectrum.is_real());
        Field out;
        convolution.apply(spectrum, in, out);
        CHECK(relative_error(out, direct(grid, odd_kernel, in)) < 1e-12);
    }
    SECTION("in and out may alias; repeated use gives the same result") {
        const KernelSpectrum spectrum = convolution.spectrum(odd_kernel);
        const Field reference = direct(grid, odd_kernel, in);
        Field data = in;
        convolution.apply(spectrum, data, data);
        CHECK(relative_error(data, reference) < 1e-12);
        Field again;
        convolution.apply(spectrum, in, again);
        CHECK((again - data).abs().maxCoeff() == 0.0);
    }
    SECTION("apply_sum of two kernels") {
        const KernelSpectrum even = convolution.spectrum(even_kernel);
        const KernelSpectrum odd = convolution.spectrum(odd_kernel);
        const Field second = random_field(grid, 7);
        Field out;
        convolution.apply_sum({&even, &odd}, {&in, &second}, out);
        const Field reference = direct(grid, even_kernel, in) + direct(grid, odd_kernel, second);
        CHECK(relative_error(out, reference) < 1e-12);
        // three terms (the middle branch of the accumulation)
        convolution.apply_sum({&odd, &even, &odd}, {&in, &second, &second}, out);
        const Field reference3 =
            direct(grid, odd_kernel, in) + direct(grid, even_kernel, second) + direct(grid, odd_kernel, second);
        CHECK(relative_error(out, reference3) < 1e-12);
    }
    SECTION("apply_many: three outputs of two inputs, each as apply_sum gives it") {
        const KernelSpectrum even = convolution.spectrum(even_kernel);
        const KernelSpectrum odd = convolution.spectrum(odd_kernel);
        const Field second = random_field(grid, 7);
        const KernelSpectrum* kernels[] = {&even, &odd, &odd, &even, &odd, &odd};
        const Field* inputs[] = {&in, &second};
        Field first_out, second_out, third_out;
        Field* outputs[] = {&first_out, &second_out, &third_out};
        convolution.apply_many(kernels, inputs, 2, outputs, 3);
        for (int c = 0; c < 3; ++c) {
            Field reference;
            convolution.apply_sum({kernels[2 * c], kernels[2 * c + 1]}, {&in, &second}, reference);
            CHECK((*outputs[c] - reference).abs().maxCoeff() <= 1e-15 * reference.abs().maxCoeff());
        }
        CHECK(relative_error(first_out, direct(grid, even_kernel, in) + direct(grid, odd_kernel, second)) < 1e-12);
        // one input: the plain convolution of each kernel
        const KernelSpectrum* single[] = {&odd, &even};
        convolution.apply_many(single, inputs, 1, outputs, 2);
        CHECK(relative_error(first_out, direct(grid, odd_kernel, in)) < 1e-12);
        CHECK(relative_error(second_out, direct(grid, even_kernel, in)) < 1e-12);
    }
}

TEST_CASE("Kernel given in the frequency domain", "[convolution]") {
    // K = unit source shifted by one cell in x and two in y: out(i, j) = in(i - 1, j - 2).
    // Its response is exp(-i (kx dx + 2 ky dy)).
    const auto boundary = GENERATE(Boundary::non_periodic, Boundary::periodic, Boundary::line_contact);
    const Grid grid = make_grid(7, 6, boundary);
    Convolution convolution(grid);
    const KernelSpectrum shift = convolution.spectrum_from_frequency([&](double kx, double ky) {
        return std::exp(std::complex<double>(0.0, -(kx * grid.dx + 2.0 * ky * grid.dy)));
    });
    CHECK_FALSE(shift.is_real());
    const Field in = random_field(grid, 3);
    Field out;
    convolution.apply(shift, in, out);
    const auto kernel = [](int di, int dj) { return di == 1 && dj == 2 ? 1.0 : 0.0; };
    CHECK(relative_error(out, direct(grid, kernel, in)) < 1e-12);

    // A real response (a discrete Laplacian-like even kernel) is stored as real.
    const KernelSpectrum smooth = convolution.spectrum_from_frequency([&](double kx, double ky) {
        return std::complex<double>(2.0 + 2.0 * std::cos(kx * grid.dx) + std::cos(ky * grid.dy), 0.0);
    });
    CHECK(smooth.is_real());
    // 2 delta + (delta(+-1, 0)) + 0.5 (delta(0, +-1))
    const auto smooth_kernel = [](int di, int dj) {
        if (di == 0 && dj == 0) return 2.0;
        if (std::abs(di) == 1 && dj == 0) return 1.0;
        if (di == 0 && std::abs(dj) == 1) return 0.5;
        return 0.0;
    };
    convolution.apply(smooth, in, out);
    CHECK(relative_error(out, direct(grid, smooth_kernel, in)) < 1e-12);
}

TEST_CASE("Convolution rejects mismatched shapes", "[convolution]") {
    Convolution small(make_grid(4, 4, Boundary::non_periodic));
    Convolution other(make_grid(5, 4, Boundary::non_periodic));
    const KernelSpectrum spectrum = small.spectrum(even_kernel);
    Field in = Field::Zero(5, 4), out;
    CHECK_THROWS_AS(other.apply(spectrum, in, out), std::invalid_argument);
    Field wrong = Field::Zero(3, 4);
    CHECK_THROWS_AS(small.apply(spectrum, wrong, out), std::invalid_argument);
}

TEST_CASE("FFTW wisdom round trip", "[convolution]") {
    const std::string path = "sdk_tests_wisdom.txt";
    CHECK(tribosim::numerics::export_wisdom(path));
    CHECK(tribosim::numerics::import_wisdom(path));
    CHECK_FALSE(tribosim::numerics::import_wisdom("/nonexistent/dir/wisdom.txt"));
    std::remove(path.c_str());
}

TEST_CASE("the wisdom fingerprint changes when a new transform is planned, and only then", "[convolution]") {
    const std::uint64_t before = tribosim::numerics::wisdom_fingerprint();
    CHECK(tribosim::numerics::wisdom_fingerprint() == before);
    // a transform shape no other test plans (planned by measuring: new wisdom)
    const Grid grid = make_grid(37, 29, Boundary::periodic);
    Convolution convolution(grid);
    Field out;
    convolution.apply(convolution.spectrum(even_kernel), random_field(grid, 7), out);
    const std::uint64_t after = tribosim::numerics::wisdom_fingerprint();
    CHECK(after != before);
    Convolution again(grid);  // the same shape: the plans are reused, nothing learnt
    again.apply(again.spectrum(even_kernel), random_field(grid, 8), out);
    CHECK(tribosim::numerics::wisdom_fingerprint() == after);
}
