#include "tribosim/numerics/convolution.hpp"

#include <fftw3.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <mutex>
#include <numbers>
#include <stdexcept>

#include <tuple>
#include "tribosim/numerics/fftw_planner.hpp"

namespace tribosim::numerics {
namespace {

// FFTW's planner (and wisdom) is not thread-safe; executing a plan on new arrays is. One lock
// for every sdk module that plans.
std::mutex& planner_mutex() {
    return fftw_planner_mutex();
}

unsigned planner_flags = FFTW_MEASURE;
int transform_threads = 1;
// Bound on the measuring of one plan: past it FFTW returns the best plan found so far. Large
// shapes (4096^2 and up) otherwise measure for many minutes on a busy machine.
double planner_time_limit = default_planner_time_limit;

// In-place r2c / c2r plans of one padded shape, shared by all Convolution objects of that
// shape. Destroyed at exit (PlanCache), so that LeakSanitizer sees every plan freed; plans are
// executed only while a model runs, never from a static destructor.
// With zero padding in x only the first `data_rows` rows of the input are non-zero and only
// those of the output are used: the row transforms (along y) are done for those rows alone and
// the column transforms (along x) for all columns, 3/4 of the work of the full 2D transforms.
struct PlanPair {
    fftw_plan forward = nullptr;  // full 2D, for dense data (kernel coefficients)
    fftw_plan backward = nullptr;
    fftw_plan rows_forward = nullptr;  // r2c along y of the data rows (null: no x padding)
    fftw_plan columns_forward = nullptr;
    fftw_plan columns_backward = nullptr;
    fftw_plan rows_backward = nullptr;  // c2r along y of the data rows
};

struct PlanCache {
    std::map<std::tuple<int, int, int, unsigned, int>, PlanPair> plans;
    PlanCache() = default;
    PlanCache(const PlanCache&) = delete;
    PlanCache& operator=(const PlanCache&) = delete;
    ~PlanCache() {  // at exit, one thread left: no lock (the planner mutex may be gone already)
        for (auto& [key, pair] : plans)
            for (fftw_plan plan : {pair.forward, pair.backward, pair.rows_forward, pair.columns_forward,
                                   pair.columns_backward, pair.rows_backward})
                if (plan != nullptr) fftw_destroy_plan(plan);
    }
};

const PlanPair& plans_for(int padded_nx, int padded_ny, int data_rows) {
    static PlanCache plan_cache;
    auto& cache = plan_cache.plans;
    std::lock_guard<std::mutex> lock(planner_mutex());
    const auto key = std::make_tuple(padded_nx, padded_ny, data_rows, planner_flags, transform_threads);
    auto it = cache.find(key);
    if (it != cache.end()) return it->second;
    fftw_plan_with_nthreads(transform_threads);  // threads initialised with the planner lock
    const std::size_t complex_count = static_cast<std::size_t>(padded_nx) * (padded_ny / 2 + 1);
    // Measuring overwrites the arrays, so plan on a scratch buffer of the same alignment
    // (fftw_malloc) as the buffers the plans are later executed on.
    fftw_complex* scratch = fftw_alloc_complex(complex_count);
    if (scratch == nullptr) throw std::bad_alloc();
    PlanPair plans;
    double* real = reinterpret_cast<double*>(scratch);
    // the limit is global in FFTW: set for these plans only (other modules plan without it)
    fftw_set_timelimit(planner_time_limit > 0.0 ? planner_time_limit : FFTW_NO_TIMELIMIT);
    plans.forward = fftw_plan_dft_r2c_2d(padded_nx, padded_ny, real, scratch, planner_flags);
    plans.backward = fftw_plan_dft_c2r_2d(padded_nx, padded_ny, scratch, real, planner_flags);
    bool pruned_ok = true;
    if (data_rows < padded_nx) {
        const int complex_ny = padded_ny / 2 + 1;
        const fftw_iodim row{padded_ny, 1, 1};
        const fftw_iodim rows_in_real{data_rows, 2 * complex_ny, complex_ny};  // real stride, complex stride
        const fftw_iodim rows_in_complex{data_rows, complex_ny, 2 * complex_ny};
        const fftw_iodim column{padded_nx, complex_ny, complex_ny};
        const fftw_iodim columns{complex_ny, 1, 1};
        plans.rows_forward = fftw_plan_guru_dft_r2c(1, &row, 1, &rows_in_real, real, scratch, planner_flags);
        plans.columns_forward =
            fftw_plan_guru_dft(1, &column, 1, &columns, scratch, scratch, FFTW_FORWARD, planner_flags);
        plans.columns_backward =
            fftw_plan_guru_dft(1, &column, 1, &columns, scratch, scratch, FFTW_BACKWARD, planner_flags);
        plans.rows_backward = fftw_plan_guru_dft_c2r(1, &row, 1, &rows_in_complex, scratch, real, planner_flags);
        pruned_ok = plans.rows_forward && plans.columns_forward && plans.columns_backward && plans.rows_backward;
    }
    fftw_set_timelimit(FFTW_NO_TIMELIMIT);
    fftw_free(scratch);
    if (plans.forward == nullptr || plans.backward == nullptr || !pruned_ok)
        throw std::runtime_error("FFTW could not plan a " + std::to_string(padded_nx) + "x" +
                                 std::to_string(padded_ny) + " transform");
    return cache.emplace(key, plans).first->second;
}

struct FftwDeleter {
    void operator()(fftw_complex* pointer) const { fftw_free(pointer); }
};
using FftwBuffer = std::unique_ptr<fftw_complex[], FftwDeleter>;

FftwBuffer allocate(std::size_t count) {
    FftwBuffer buffer(fftw_alloc_complex(count));
    if (!buffer) throw std::bad_alloc();
    return buffer;
}

// Offset represented by index `index` of a padded direction of `n` cells.
//   periodic: n samples, offsets -(n/2) .. (n-1)/2;  zero-padded: 2n samples, -(n-1) .. n-1,
//   index n (offset +-n) is never reached by a product and left zero.
bool offset_of(int index, int n, bool periodic, int& offset) {
    if (periodic) {
        offset = index <= (n - 1) / 2 ? index : index - n;
        return true;
    }
    if (index == n) return false;
    offset = index < n ? index : index - 2 * n;
    return true;
}

}  // namespace

struct Convolution::Impl {
    Grid grid;
    int padded_nx = 0;
    int padded_ny = 0;
    int complex_ny = 0;   // padded_ny / 2 + 1
    int real_stride = 0;  // 2 * complex_ny: row stride of the in-place real view
    std::size_t complex_count = 0;
    const PlanPair* plans = nullptr;
    FftwBuffer buffer;                              // transform work array (in place)
    mutable FftwBuffer sum_buffer;                  // spectral accumulator of apply_sum, made on first use
    mutable std::vector<FftwBuffer> input_spectra;  // transformed inputs of apply_many, made on first use

    double* real() const { return reinterpret_cast<double*>(buffer.get()); }

    // Transforms of zero-padded data (rows nx ... padded_nx - 1 zero on input, unused on output).
    void forward_padded() const {
        if (plans->rows_forward) {
            fftw_execute_dft_r2c(plans->rows_forward, real(), buffer.get());
            fftw_execute_dft(plans->columns_forward, buffer.get(), buffer.get());
        } else {
            fftw_execute_dft_r2c(plans->forward, real(), buffer.get());
        }
    }
    void backward_padded() const {
        if (plans->rows_backward) {
            fftw_execute_dft(plans->columns_backward, buffer.get(), buffer.get());
            fftw_execute_dft_c2r(plans->rows_backward, buffer.get(), real());
        } else {
            fftw_execute_dft_c2r(plans->backward, buffer.get(), real());
        }
    }
    std::complex<double>* spectral() const { return reinterpret_cast<std::complex<double>*>(buffer.get()); }

    // zero the part of the buffer outside the nx-by-ny block
    void zero_padding() const {
        double* data = real();
        const int nx = grid.nx, ny = grid.ny;
        for (int i = 0; i < nx; ++i) {
            double* row = data + static_cast<std::size_t>(i) * real_stride;
            std::fill(row + ny, row + real_stride, 0.0);
        }
        std::fill(data + static_cast<std::size_t>(nx) * real_stride,
                  data + static_cast<std::size_t>(padded_nx) * real_stride, 0.0);
    }

    // buffer <- zero-padded `in`, then forward transform
    void load_and_forward(const Field& in) const {
        double* data = real();
        const int nx = grid.nx, ny = grid.ny;
        for (int i = 0; i < nx; ++i) {
            const double* source = in.data() + static_cast<std::size_t>(i) * ny;
            std::copy(source, source + ny, data + static_cast<std::size_t>(i) * real_stride);
        }
        zero_padding();
        forward_padded();
    }

    void multiply(const KernelSpectrum& kernel) const {
        std::complex<double>* spectral_data = spectral();
        if (kernel.real_) {
            const double* k = kernel.real_values_.data();
            for (std::size_t c = 0; c < complex_count; ++c) spectral_data[c] *= k[c];
        } else {
            const std::complex<double>* k = kernel.values_.data();
            for (std::size_t c = 0; c < complex_count; ++c) spectral_data[c] *= k[c];
        }
    }

    // inverse transform of buffer, first nx-by-ny block into `out`
    void backward_and_store(Field& out) const {
        double* data = real();
        backward_padded();
        const int nx = grid.nx, ny = grid.ny;
        if (out.rows() != nx || out.cols() != ny) out.resize(nx, ny);
        for (int i = 0; i < nx; ++i) {
            const double* row = data + static_cast<std::size_t>(i) * real_stride;
            std::copy(row, row + ny, out.data() + static_cast<std::size_t>(i) * ny);
        }
    }

    void check(const KernelSpectrum& kernel) const {
        if (kernel.empty() || kernel.padded_nx_ != padded_nx || kernel.padded_ny_ != padded_ny)
            throw std::invalid_argument("Convolution: kernel spectrum made for another grid shape");
    }
    void check(const Field& field) const {
        if (field.rows() != grid.nx || field.cols() != grid.ny)
            throw std::invalid_argument("Convolution: field is not nx-by-ny");
    }
};

Convolution::Convolution(const Grid& grid) : impl_(std::make_unique<Impl>()) {
    if (grid.nx < 1 || grid.ny < 1) throw std::invalid_argument("Convolution: empty grid");
    Impl& m = *impl_;
    m.grid = grid;
    m.padded_nx = grid.periodic_x() ? grid.nx : 2 * grid.nx;
    m.padded_ny = grid.periodic_y() ? grid.ny : 2 * grid.ny;
    m.complex_ny = m.padded_ny / 2 + 1;
    m.real_stride = 2 * m.complex_ny;
    m.complex_count = static_cast<std::size_t>(m.padded_nx) * m.complex_ny;
    m.plans = &plans_for(m.padded_nx, m.padded_ny, grid.nx);
    m.buffer = allocate(m.complex_count);
}

Convolution::~Convolution() = default;

int Convolution::padded_nx() const {
    return impl_->padded_nx;
}
int Convolution::padded_ny() const {
    return impl_->padded_ny;
}
const Grid& Convolution::grid() const {
    return impl_->grid;
}

KernelSpectrum Convolution::spectrum(const CoefficientFunction& coefficient) const {
    const Impl& m = *impl_;
    const int px = m.padded_nx, py = m.padded_ny;
    // Coefficients in wrap-around order, sampled straight into the work buffer.
    double* data = m.real();
    const std::size_t stride = static_cast<std::size_t>(m.real_stride);
    std::fill(data, data + static_cast<std::size_t>(px) * stride, 0.0);
    double largest = 0.0;
    for (int i = 0; i < px; ++i) {
        int di = 0;
        if (!offset_of(i, m.grid.nx, m.grid.periodic_x(), di)) continue;
        for (int j = 0; j < py; ++j) {
            int dj = 0;
            if (!offset_of(j, m.grid.ny, m.grid.periodic_y(), dj)) continue;
            const double value = coefficient(di, dj);
            if (!std::isfinite(value))
                throw std::invalid_argument("Convolution: influence coefficient is not finite at offset (" +
                                            std::to_string(di) + ", " + std::to_string(dj) + ")");
            data[i * stride + j] = value;
            largest = std::max(largest, std::abs(value));
        }
    }
    // K(-d) = K(d) up to rounding of the coefficient formula (image sums reach 1e-14 of the
    // largest coefficient): the spectrum is real.
    bool symmetric = true;
    const double tolerance = 1e-12 * largest;
    for (int i = 0; i < px && symmetric; ++i) {
        const std::size_t mirror_i = static_cast<std::size_t>((px - i) % px);
        for (int j = 0; j < py; ++j) {
            const std::size_t mirror_j = static_cast<std::size_t>((py - j) % py);
            if (std::abs(data[i * stride + j] - data[mirror_i * stride + mirror_j]) > tolerance) {
                symmetric = false;
                break;
            }
        }
    }
    fftw_execute_dft_r2c(m.plans->forward, data, m.buffer.get());

    KernelSpectrum result;
    result.padded_nx_ = px;
    result.padded_ny_ = py;
    result.real_ = symmetric;
    const double scale = 1.0 / (static_cast<double>(px) * py);  // FFTW transforms are unnormalised
    const std::complex<double>* spectral = m.spectral();
    if (symmetric) {
        result.real_values_.resize(m.complex_count);
        for (std::size_t c = 0; c < m.complex_count; ++c) result.real_values_[c] = spectral[c].real() * scale;
    } else {
        result.values_.resize(m.complex_count);
        for (std::size_t c = 0; c < m.complex_count; ++c) result.values_[c] = spectral[c] * scale;
    }
    return result;
}

KernelSpectrum Convolution::spectrum_from_frequency(
    const std::function<std::complex<double>(double kx, double ky)>& frequency_response) const {
    const Impl& m = *impl_;
    const int px = m.padded_nx, py = m.padded_ny;
    const double two_pi = 2.0 * std::numbers::pi;
    std::complex<double>* values = m.spectral();  // the work buffer holds the samples
    bool real = true;
    for (int i = 0; i < px; ++i) {
        const int mi = i <= (px - 1) / 2 ? i : i - px;
        const double kx = two_pi * mi / (px * m.grid.dx);
        for (int l = 0; l < m.complex_ny; ++l) {
            const double ky = two_pi * l / (py * m.grid.dy);
            const std::complex<double> value = frequency_response(kx, ky);
            if (!std::isfinite(value.real()) || !std::isfinite(value.imag()))
                throw std::invalid_argument("Convolution: frequency response is not finite");
            values[static_cast<std::size_t>(i) * m.complex_ny + l] = value;
            if (value.imag() != 0.0) real = false;
        }
    }
    KernelSpectrum result;
    result.padded_nx_ = px;
    result.padded_ny_ = py;
    result.real_ = real;
    const double scale = 1.0 / (static_cast<double>(px) * py);
    if (real) {
        result.real_values_.resize(m.complex_count);
        for (std::size_t c = 0; c < m.complex_count; ++c) result.real_values_[c] = values[c].real() * scale;
    } else {
        result.values_.resize(m.complex_count);
        for (std::size_t c = 0; c < m.complex_count; ++c) result.values_[c] = values[c] * scale;
    }
    return result;
}

void Convolution::apply(const KernelSpectrum& kernel, const Field& in, Field& out) const {
    const Impl& m = *impl_;
    m.check(kernel);
    m.check(in);
    m.load_and_forward(in);
    m.multiply(kernel);
    m.backward_and_store(out);
}

Convolution::BufferView Convolution::input() {
    const Impl& m = *impl_;
    m.zero_padding();
    return BufferView(m.real(), m.grid.nx, m.grid.ny, Eigen::OuterStride<>(m.real_stride));
}

Convolution::ConstBufferView Convolution::transform(const KernelSpectrum& kernel) {
    const Impl& m = *impl_;
    m.check(kernel);
    double* data = m.real();
    m.forward_padded();
    m.multiply(kernel);
    m.backward_padded();
    return ConstBufferView(data, m.grid.nx, m.grid.ny, Eigen::OuterStride<>(m.real_stride));
}

void Convolution::apply_sum(const std::vector<const KernelSpectrum*>& kernels, const std::vector<const Field*>& inputs,
                            Field& out) const {
    const Impl& m = *impl_;
    if (kernels.size() != inputs.size() || kernels.empty())
        throw std::invalid_argument("Convolution::apply_sum: need as many kernels as inputs, at least one");
    if (kernels.size() == 1) {
        apply(*kernels[0], *inputs[0], out);
        return;
    }
    for (std::size_t n = 0; n < kernels.size(); ++n) {
        m.check(*kernels[n]);
        m.check(*inputs[n]);
    }
    if (!m.sum_buffer) m.sum_buffer = allocate(m.complex_count);
    auto* sum = reinterpret_cast<std::complex<double>*>(m.sum_buffer.get());
    std::complex<double>* spectral = m.spectral();
    // Accumulate K_m in_m; the last product is added in the work array itself.
    const std::size_t last = kernels.size() - 1;
    for (std::size_t n = 0; n <= last; ++n) {
        m.load_and_forward(*inputs[n]);
        const KernelSpectrum& kernel = *kernels[n];
        const bool real = kernel.real_;
        const double* real_k = kernel.real_values_.data();
        const std::complex<double>* complex_k = kernel.values_.data();
        if (n == 0) {
            for (std::size_t c = 0; c < m.complex_count; ++c)
                sum[c] = real ? spectral[c] * real_k[c] : spectral[c] * complex_k[c];
        } else if (n < last) {
            for (std::size_t c = 0; c < m.complex_count; ++c)
                sum[c] += real ? spectral[c] * real_k[c] : spectral[c] * complex_k[c];
        } else {
            for (std::size_t c = 0; c < m.complex_count; ++c)
                spectral[c] = sum[c] + (real ? spectral[c] * real_k[c] : spectral[c] * complex_k[c]);
        }
    }
    m.backward_and_store(out);
}

void Convolution::apply_many(const KernelSpectrum* const* kernels, const Field* const* inputs, std::size_t input_count,
                             Field* const* outputs, std::size_t output_count) const {
    const Impl& m = *impl_;
    if (input_count == 0 || output_count == 0)
        throw std::invalid_argument("Convolution::apply_many: need at least one input and one output");
    for (std::size_t n = 0; n < input_count; ++n) m.check(*inputs[n]);
    for (std::size_t k = 0; k < input_count * output_count; ++k) m.check(*kernels[k]);
    while (m.input_spectra.size() < input_count) m.input_spectra.push_back(allocate(m.complex_count));
    std::complex<double>* spectral = m.spectral();
    for (std::size_t n = 0; n < input_count; ++n) {
        m.load_and_forward(*inputs[n]);
        std::copy(spectral, spectral + m.complex_count,
                  reinterpret_cast<std::complex<double>*>(m.input_spectra[n].get()));
    }
    for (std::size_t c = 0; c < output_count; ++c) {
        for (std::size_t n = 0; n < input_count; ++n) {
            const KernelSpectrum& kernel = *kernels[c * input_count + n];
            const auto* in = reinterpret_cast<const std::complex<double>*>(m.input_spectra[n].get());
            const bool first = n == 0;
            if (kernel.real_) {
                const double* k = kernel.real_values_.data();
                for (std::size_t f = 0; f < m.complex_count; ++f)
                    spectral[f] = first ? in[f] * k[f] : spectral[f] + in[f] * k[f];
            } else {
                const std::complex<double>* k = kernel.values_.data();
                for (std::size_t f = 0; f < m.complex_count; ++f)
                    spectral[f] = first ? in[f] * k[f] : spectral[f] + in[f] * k[f];
            }
        }
        m.backward_and_store(*outputs[c]);
    }
}

std::string default_wisdom_path() {
    if (const char* path = std::getenv("TRIBOSIM_FFTW_WISDOM")) return path;
    std::filesystem::path base;
    if (const char* cache = std::getenv("XDG_CACHE_HOME"))
        base = cache;
    else if (const char* home = std::getenv("HOME"))
        base = std::filesystem::path(home) / ".cache";
    else
        return "";
    return (base / "tribosim" / "fftw-wisdom").string();
}

// Only a regular file is wisdom: a FIFO would block the read forever, /dev/zero never end.
static bool is_regular_or_absent(const std::string& path, bool absent_ok) {
    std::error_code error;
    const auto status = std::filesystem::status(path, error);
    if (status.type() == std::filesystem::file_type::not_found) return absent_ok;
    return !error && status.type() == std::filesystem::file_type::regular;
}

bool import_wisdom(const std::string& path) {
    if (!is_regular_or_absent(path, false)) return false;
    std::lock_guard<std::mutex> lock(planner_mutex());
    return fftw_import_wisdom_from_filename(path.c_str()) != 0;
}

bool export_wisdom(const std::string& path) {
    if (!is_regular_or_absent(path, true)) return false;
    std::lock_guard<std::mutex> lock(planner_mutex());
    return fftw_export_wisdom_to_filename(path.c_str()) != 0;
}

std::uint64_t wisdom_fingerprint() {
    std::lock_guard<std::mutex> lock(planner_mutex());
    std::uint64_t hash = 14695981039346656037ull;
    fftw_export_wisdom(
        [](char c, void* data) {
            auto& h = *static_cast<std::uint64_t*>(data);
            h = (h ^ static_cast<unsigned char>(c)) * 1099511628211ull;
        },
        &hash);
    return hash;
}

void set_planner_effort(PlannerEffort effort) {
    std::lock_guard<std::mutex> lock(planner_mutex());
    switch (effort) {
        case PlannerEffort::estimate: planner_flags = FFTW_ESTIMATE; break;
        case PlannerEffort::measure: planner_flags = FFTW_MEASURE; break;
        case PlannerEffort::patient: planner_flags = FFTW_PATIENT; break;
    }
}

void set_planner_time_limit(double seconds) {
    std::lock_guard<std::mutex> lock(planner_mutex());
    planner_time_limit = std::isfinite(seconds) && seconds > 0.0 ? seconds : 0.0;
}

double planner_time_limit_seconds() {
    std::lock_guard<std::mutex> lock(planner_mutex());
    return planner_time_limit;
}

void set_transform_threads(int threads) {
    std::lock_guard<std::mutex> lock(planner_mutex());
    transform_threads = std::max(1, threads);
}

int transform_thread_count() {
    std::lock_guard<std::mutex> lock(planner_mutex());
    return transform_threads;
}

}  // namespace tribosim::numerics
