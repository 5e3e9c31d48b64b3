#pragma once
// Discrete convolution of a surface field with influence coefficients by FFT:
//   out(i, j) = sum_{k,l} K(i - k, j - l) in(k, l)
// DC-FFT (Liu, Wang & Liu 2000) in non-periodic directions: coefficients sampled for offsets
// -(n-1) .. (n-1), zero-padded to 2n, wrap-around order; plain circular convolution in periodic
// directions (the coefficient function must then return the periodic kernel for offsets
// -(n/2) .. (n-1)/2, images summed by the caller or built in the frequency domain).
//
// Plans are made once per shape (thread-safe planner, shared FFTW wisdom) and reused; apply()
// does not allocate. One Convolution object owns its transform buffers: use it from one thread
// at a time (distinct objects may run concurrently).
//
// A kernel that is point-symmetric, K(-di, -dj) = K(di, dj) (Boussinesq, Cerruti on the normal
// displacement is not), has a real spectrum; it is detected (to 1e-12 of the largest coefficient) and stored as real
// numbers, halving memory and work of the spectral product.
#include <complex>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "tribosim/grid.hpp"

namespace tribosim::numerics {

// K(di, dj): response at cell (i, j) to a unit source at cell (i - di, j - dj).
using CoefficientFunction = std::function<double(int di, int dj)>;

// The transformed influence coefficients for one Convolution shape.
class KernelSpectrum {
public:
    KernelSpectrum() = default;
    bool empty() const { return values_.empty() && real_values_.empty(); }
    bool is_real() const { return real_; }

private:
    friend class Convolution;
    std::vector<std::complex<double>> values_;  // r2c layout of the padded shape, scaled by 1/size
    std::vector<double> real_values_;           // the same when the spectrum is real
    bool real_ = false;                         // kernel point-symmetric: spectrum is real
    int padded_nx_ = 0;
    int padded_ny_ = 0;
};

class Convolution {
public:
    explicit Convolution(const Grid& grid);
    ~Convolution();
    Convolution(const Convolution&) = delete;
    Convolution& operator=(const Convolution&) = delete;

    // Samples `coefficient` over the padded offset range and transforms it.
    KernelSpectrum spectrum(const CoefficientFunction& coefficient) const;
    // The same from spectral samples given directly: `frequency_response(kx, ky)` with kx, ky in
    // rad/m on the padded frequency grid (for kernels known in closed form in Fourier space).
    // It must return sum_{di,dj} K(di, dj) exp(-i (kx di dx + ky dj dy)); for coefficients
    // K = G dx dy of a continuous kernel G this is the Fourier transform of G,
    // integral G(x, y) exp(-i (kx x + ky y)) dx dy. kx runs over 2 pi m / (padded_nx dx),
    // m = -(padded_nx / 2) .. (padded_nx - 1) / 2; ky over 2 pi l / (padded_ny dy), l = 0 .. padded_ny / 2.
    KernelSpectrum spectrum_from_frequency(
        const std::function<std::complex<double>(double kx, double ky)>& frequency_response) const;

    // out = K * in. `in` and `out` are nx-by-ny; they may alias.
    void apply(const KernelSpectrum& kernel, const Field& in, Field& out) const;
    // out = sum_m K_m * in_m, with one inverse transform (e.g. pressure and shear together).
    void apply_sum(const std::vector<const KernelSpectrum*>& kernels, const std::vector<const Field*>& inputs,
                   Field& out) const;
    // Several outputs of the same inputs, outputs[c] = sum_m K(c, m) * inputs[m], with
    // kernels[c * input_count + m] = K(c, m): every input is transformed once (M forward and C
    // inverse transforms instead of C (M + 1) with apply_sum). The input spectra are kept in
    // buffers made on first use; later calls with no more inputs do not allocate.
    void apply_many(const KernelSpectrum* const* kernels, const Field* const* inputs, std::size_t input_count,
                    Field* const* outputs, std::size_t output_count) const;

    // Fused use without copies (for solvers that compute their input and consume the output in
    // their own passes over the grid): input() zeroes the padding and returns the nx-by-ny block
    // of the transform buffer for the caller to fill; transform() convolves it and returns the
    // result as a view into the same buffer, valid until the next call on this object.
    using BufferView = Eigen::Map<Field, Eigen::Unaligned, Eigen::OuterStride<>>;
    using ConstBufferView = Eigen::Map<const Field, Eigen::Unaligned, Eigen::OuterStride<>>;
    BufferView input();
    ConstBufferView transform(const KernelSpectrum& kernel);

    int padded_nx() const;
    int padded_ny() const;
    const Grid& grid() const;

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

// Load and save FFTW wisdom (planning results) so that repeated runs plan quickly. Returns
// false when the file is absent or unreadable; never throws.
bool import_wisdom(const std::string& path);
// TRIBOSIM_FFTW_WISDOM, else $XDG_CACHE_HOME/tribosim/fftw-wisdom or ~/.cache/tribosim/fftw-wisdom
// ("" when none of them is set).
std::string default_wisdom_path();
bool export_wisdom(const std::string& path);
// A 64-bit fingerprint (FNV-1a) of this process's wisdom as FFTW would export it: equal
// fingerprints mean nothing was learnt in between (a point's process need not write it back).
std::uint64_t wisdom_fingerprint();

// Planner effort for plans made from now on (default: measure). `estimate` plans instantly
// with slower transforms; `patient` plans long for the fastest ones.
enum class PlannerEffort { estimate, measure, patient };
void set_planner_effort(PlannerEffort effort);
// Time bound for measuring one plan (seconds; 0 or not finite: none). Past it FFTW keeps the
// best plan found so far; wisdom is saved and reused as usual. Default 30 s per plan.
inline constexpr double default_planner_time_limit = 30.0;
void set_planner_time_limit(double seconds);
double planner_time_limit_seconds();
// Threads per transform for plans made from now on (default 1).
void set_transform_threads(int threads);
// The current setting (other sdk numerics that plan their own transforms follow it).
int transform_thread_count();

}  // namespace tribosim::numerics
