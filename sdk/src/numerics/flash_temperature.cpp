#include "tribosim/numerics/flash_temperature.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>

#include "tribosim/errors.hpp"

namespace tribosim::numerics {
namespace {

double seconds_since(std::chrono::steady_clock::time_point start) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

double max_over(const std::vector<Eigen::Index>& nodes, const Field& field, double offset, double factor) {
    double largest = -std::numeric_limits<double>::infinity();
    for (Eigen::Index node : nodes) largest = std::max(largest, offset + factor * field.data()[node]);
    return largest;
}

}  // namespace

struct FlashTemperature::Entry {
    std::shared_ptr<const MovingHeatSourceKernel> kernel;
    KernelSpectrum spectrum;
};

FlashTemperature::FlashTemperature(const Grid& grid, std::size_t cache_capacity)
    : grid_(grid),
      capacity_(std::max<std::size_t>(cache_capacity, 2)),
      convolution_(grid) {
}

FlashTemperature::~FlashTemperature() = default;

const FlashTemperature::Entry& FlashTemperature::entry(const HeatedBody& body, const KernelQuadrature& quadrature,
                                                       double& seconds) {
    for (auto it = entries_.begin(); it != entries_.end(); ++it) {
        const MovingHeatSourceKernel& kernel = *(*it)->kernel;
        if (kernel.body() == body && kernel.quadrature() == quadrature) {
            entries_.splice(entries_.begin(), entries_, it);
            return *entries_.front();
        }
    }
    const auto start = std::chrono::steady_clock::now();
    auto made = std::make_unique<Entry>();
    made->kernel = std::make_shared<const MovingHeatSourceKernel>(grid_, body, quadrature);
    const MovingHeatSourceKernel& kernel = *made->kernel;
    made->spectrum = convolution_.spectrum([&kernel](int di, int dj) { return kernel.coefficient(di, dj); });
    seconds += seconds_since(start);
    ++builds_;
    entries_.push_front(std::move(made));
    while (entries_.size() > capacity_) entries_.pop_back();
    return *entries_.front();
}

const KernelSpectrum& FlashTemperature::combined_spectrum(const Entry& first, const Entry& second, double& seconds) {
    if (combined_first_ != first.kernel.get() || combined_second_ != second.kernel.get() || combined_.empty()) {
        const auto start = std::chrono::steady_clock::now();
        const MovingHeatSourceKernel& a = *first.kernel;
        const MovingHeatSourceKernel& b = *second.kernel;
        combined_ =
            convolution_.spectrum([&](int di, int dj) { return a.coefficient(di, dj) + b.coefficient(di, dj); });
        combined_first_ = first.kernel.get();
        combined_second_ = second.kernel.get();
        combined_keep_first_ = first.kernel;  // keep the pointers valid as a cache key
        combined_keep_second_ = second.kernel;
        seconds += seconds_since(start);
    }
    return combined_;
}

void FlashTemperature::use_kernel(std::shared_ptr<const MovingHeatSourceKernel> kernel) {
    if (!kernel || !(kernel->grid() == grid_))
        throw std::invalid_argument("FlashTemperature::use_kernel: the kernel is not of this grid");
    for (const auto& entry : entries_)
        if (entry->kernel->body() == kernel->body() && entry->kernel->quadrature() == kernel->quadrature()) return;
    auto made = std::make_unique<Entry>();
    made->kernel = std::move(kernel);
    const MovingHeatSourceKernel& k = *made->kernel;
    made->spectrum = convolution_.spectrum([&k](int di, int dj) { return k.coefficient(di, dj); });
    entries_.push_front(std::move(made));
    while (entries_.size() > capacity_) entries_.pop_back();
}

std::shared_ptr<const MovingHeatSourceKernel> FlashTemperature::kernel(const HeatedBody& body,
                                                                       const KernelQuadrature& quadrature) {
    double seconds = 0.0;
    return entry(body, quadrature, seconds).kernel;
}

void FlashTemperature::temperature_rise(const HeatedBody& body, const KernelQuadrature& quadrature, const Field& flux,
                                        Field& out) {
    double seconds = 0.0;
    convolution_.apply(entry(body, quadrature, seconds).spectrum, flux, out);
}

void FlashTemperature::forget_partition() {
    previous_factor_.setConstant(std::numeric_limits<double>::quiet_NaN());
}

FlashResult FlashTemperature::solve(const FlashBody& body1, const FlashBody& body2, const Field& heat_flux,
                                    const Field& contact, const FlashOptions& options, Field& temperature1,
                                    Field& temperature2, Field& partition_factor) {
    if (!body1.heated.switched_off() && !body2.heated.switched_off())
        return solve_heated(body1, body2, heat_flux, contact, options, temperature1, temperature2, partition_factor);
    // A source switched off (contact lost): the partition is the one of the contact while it lasted,
    // solved at the switch-off time (the partition factor is time independent, Paper A after
    // eq. 14); each body then cools from the heat it took, T_b = T_bulk,b + M_b,off * q_b.
    const FlashBody on1{body1.heated.at_switch_off(), body1.bulk_temperature};
    const FlashBody on2{body2.heated.at_switch_off(), body2.bulk_temperature};
    FlashResult result =
        solve_heated(on1, on2, heat_flux, contact, options, temperature1, temperature2, partition_factor);
    double seconds = 0.0;
    if (result.contact_nodes > 0) {
        convolution_.apply(entry(body1.heated, options.quadrature, seconds).spectrum, flux1_, rise1_);
        convolution_.apply(entry(body2.heated, options.quadrature, seconds).spectrum, flux2_, rise2_);
        temperature1 = body1.bulk_temperature + rise1_;
        temperature2 = body2.bulk_temperature + rise2_;
    }
    result.kernel_seconds += seconds;
    return result;
}

FlashResult FlashTemperature::solve_heated(const FlashBody& body1, const FlashBody& body2, const Field& heat_flux,
                                           const Field& contact, const FlashOptions& options, Field& temperature1,
                                           Field& temperature2, Field& partition_factor) {
    if (heat_flux.rows() != grid_.nx || heat_flux.cols() != grid_.ny || contact.rows() != grid_.nx ||
        contact.cols() != grid_.ny)
        throw std::invalid_argument("flash temperature: fields do not match the grid");
    if (!heat_flux.allFinite()) throw std::invalid_argument("flash temperature: heat flux is not finite");
    FlashResult result;
    const Eigen::Index size = static_cast<Eigen::Index>(grid_.size());
    for (Field* field :
         {&temperature1, &temperature2, &partition_factor, &scatter_, &gathered_, &rise1_, &rise2_, &flux1_, &flux2_})
        if (field->rows() != grid_.nx || field->cols() != grid_.ny) field->resize(grid_.nx, grid_.ny);
    if (previous_factor_.rows() != grid_.nx || previous_factor_.cols() != grid_.ny)
        previous_factor_ = Field::Constant(grid_.nx, grid_.ny, std::numeric_limits<double>::quiet_NaN());

    contact_nodes_.clear();
    double total_heat = 0.0;
    for (Eigen::Index node = 0; node < size; ++node)
        if (contact.data()[node] > 0.0) {
            contact_nodes_.push_back(node);
            total_heat += heat_flux.data()[node];
        }
    total_heat *= grid_.cell_area();
    result.contact_nodes = static_cast<int>(contact_nodes_.size());

    // heat outside the contact cannot enter either body
    flux1_.setZero();
    flux2_.setZero();
    partition_factor.setZero();
    const Entry& entry1 = entry(body1.heated, options.quadrature, result.kernel_seconds);
    const Entry& entry2 = entry(body2.heated, options.quadrature, result.kernel_seconds);

    if (contact_nodes_.empty()) {
        temperature1.setConstant(body1.bulk_temperature);
        temperature2.setConstant(body2.bulk_temperature);
        return result;
    }
    const PartitionCase problem{body1, body2, heat_flux, entry1, entry2, total_heat};
    Temperatures out{temperature1, temperature2, partition_factor};
    switch (options.partition) {
        case HeatPartition::global: solve_global(problem, out, result); return result;
        case HeatPartition::local: solve_local(problem, options, out, result); return result;
        case HeatPartition::body1:
        case HeatPartition::body2: break;
    }
    // all heat into one body
    const double factor = options.partition == HeatPartition::body1 ? 1.0 : 0.0;
    split_heat(factor, heat_flux, partition_factor);
    convolution_.apply(entry1.spectrum, flux1_, rise1_);
    convolution_.apply(entry2.spectrum, flux2_, rise2_);
    temperature1 = body1.bulk_temperature + rise1_;
    temperature2 = body2.bulk_temperature + rise2_;
    result.heat_to_body1 = factor * total_heat;
    result.heat_to_body2 = (1.0 - factor) * total_heat;
    result.partition_to_body1 = total_heat != 0.0 ? factor : 0.0;
    return result;
}

void FlashTemperature::split_heat(double factor, const Field& heat_flux, Field& partition_factor) {
    for (Eigen::Index node : contact_nodes_) {
        flux1_.data()[node] = factor * heat_flux.data()[node];
        flux2_.data()[node] = (1.0 - factor) * heat_flux.data()[node];
        partition_factor.data()[node] = factor;
    }
}

// Global partition: flux on the contact only, then both rises once; f is the root of the
// monotone piecewise-linear h(f) = max_C(T1b + f rise1) - max_C(T2b + (1 - f) rise2).
void FlashTemperature::solve_global(const PartitionCase& problem, Temperatures& out, FlashResult& result) {
    const FlashBody& body1 = problem.body1;
    const FlashBody& body2 = problem.body2;
    scatter_.setZero();
    for (Eigen::Index node : contact_nodes_) scatter_.data()[node] = problem.heat_flux.data()[node];
    convolution_.apply(problem.entry1.spectrum, scatter_, rise1_);
    convolution_.apply(problem.entry2.spectrum, scatter_, rise2_);
    auto mismatch = [&](double f) {
        return max_over(contact_nodes_, rise1_, body1.bulk_temperature, f) -
               max_over(contact_nodes_, rise2_, body2.bulk_temperature, 1.0 - f);
    };
    const double scale = std::max(
        {rise1_.abs().maxCoeff(), rise2_.abs().maxCoeff(), std::abs(body1.bulk_temperature - body2.bulk_temperature)});
    double factor = 0.0;
    if (rise1_.abs().maxCoeff() == 0.0 && rise2_.abs().maxCoeff() == 0.0) {
        factor = 0.0;  // no heat: the partition is undefined, nothing is partitioned
    } else {
        double low = 0.0, high = 1.0, width = 1.0;
        int expansions = 0;
        while (mismatch(low) > 0.0 && expansions++ < 200) low -= (width *= 2.0);
        while (mismatch(high) < 0.0 && expansions++ < 200) high += (width *= 2.0);
        if (mismatch(low) > 0.0 || mismatch(high) < 0.0) {
            throw ConvergenceError("global partition: no factor balances the maximum temperatures", expansions,
                                   std::abs(mismatch(0.5)) / scale);
        }
        for (result.iterations = 0; result.iterations < 200; ++result.iterations) {
            const double middle = 0.5 * (low + high);
            if (middle <= low || middle >= high) break;
            (mismatch(middle) < 0.0 ? low : high) = middle;
        }
        factor = 0.5 * (low + high);
        result.residual = std::abs(mismatch(factor)) / scale;
    }
    split_heat(factor, problem.heat_flux, out.partition_factor);
    out.temperature1 = body1.bulk_temperature + factor * rise1_;
    out.temperature2 = body2.bulk_temperature + (1.0 - factor) * rise2_;
    result.heat_to_body1 = factor * problem.total_heat;
    result.heat_to_body2 = (1.0 - factor) * problem.total_heat;
    result.partition_to_body1 = problem.total_heat != 0.0 ? factor : 0.0;
}

// Local partition: the flux into body 1 on the contact nodes such that both surface
// temperatures agree node by node, (M1 + M2) q1 = M2 q + (T2b - T1b), by a Krylov solver.
void FlashTemperature::solve_local(const PartitionCase& problem, const FlashOptions& options, Temperatures& out,
                                   FlashResult& result) {
    const Field& heat_flux = problem.heat_flux;
    const KernelSpectrum& combined = combined_spectrum(problem.entry1, problem.entry2, result.kernel_seconds);
    const Eigen::Index unknowns = static_cast<Eigen::Index>(contact_nodes_.size());
    rhs_.resize(unknowns);
    unknown_.resize(unknowns);
    // right-hand side M2 q + (T2b - T1b) on the contact
    scatter_.setZero();
    for (Eigen::Index node : contact_nodes_) scatter_.data()[node] = heat_flux.data()[node];
    convolution_.apply(problem.entry2.spectrum, scatter_, rise2_);
    const double bulk_difference = problem.body2.bulk_temperature - problem.body1.bulk_temperature;
    const double self1 = problem.entry1.kernel->self_coefficient(), self2 = problem.entry2.kernel->self_coefficient();
    for (Eigen::Index k = 0; k < unknowns; ++k) {
        const Eigen::Index node = contact_nodes_[k];
        rhs_[k] = rise2_.data()[node] + bulk_difference;
        // warm start from the previous partition where it exists, else the local split of two
        // isolated cells
        const double previous = previous_factor_.data()[node];
        const double guess = std::isfinite(previous) ? previous : self2 / (self1 + self2);
        unknown_[k] = guess * heat_flux.data()[node];
    }
    scatter_.setZero();
    LinearOperator apply = [&](const Eigen::VectorXd& in, Eigen::VectorXd& result_vector) {
        for (Eigen::Index k = 0; k < unknowns; ++k) scatter_.data()[contact_nodes_[k]] = in[k];
        convolution_.apply(combined, scatter_, gathered_);
        for (Eigen::Index k = 0; k < unknowns; ++k) result_vector[k] = gathered_.data()[contact_nodes_[k]];
    };
    KrylovResult solved;
    if (options.method == KrylovMethod::gmres) {
        if (gmres_.restart() != options.restart) gmres_ = Gmres(options.restart);
        solved = gmres_.solve(apply, rhs_, unknown_, options.krylov);
    } else {
        solved = bicgstab_.solve(apply, rhs_, unknown_, options.krylov);
    }
    result.iterations = solved.iterations;
    result.residual = solved.residual;
    result.converged = solved.converged;
    store_local_partition(problem, out, result);
}

// the fluxes, partition factors and temperatures of the solved local partition
void FlashTemperature::store_local_partition(const PartitionCase& problem, Temperatures& out, FlashResult& result) {
    const Field& heat_flux = problem.heat_flux;
    const Eigen::Index unknowns = static_cast<Eigen::Index>(contact_nodes_.size());
    double heat1 = 0.0;
    for (Eigen::Index k = 0; k < unknowns; ++k) {
        const Eigen::Index node = contact_nodes_[k];
        const double q = heat_flux.data()[node];
        flux1_.data()[node] = unknown_[k];
        flux2_.data()[node] = q - unknown_[k];
        out.partition_factor.data()[node] = q != 0.0 ? unknown_[k] / q : 0.0;
        heat1 += unknown_[k];
    }
    heat1 *= grid_.cell_area();
    result.heat_to_body1 = heat1;
    result.heat_to_body2 = problem.total_heat - heat1;
    result.partition_to_body1 = problem.total_heat != 0.0 ? heat1 / problem.total_heat : 0.0;
    previous_factor_.setConstant(std::numeric_limits<double>::quiet_NaN());
    for (Eigen::Index node : contact_nodes_)
        if (heat_flux.data()[node] != 0.0) previous_factor_.data()[node] = out.partition_factor.data()[node];
    convolution_.apply(problem.entry1.spectrum, flux1_, rise1_);
    convolution_.apply(problem.entry2.spectrum, flux2_, rise2_);
    out.temperature1 = problem.body1.bulk_temperature + rise1_;
    out.temperature2 = problem.body2.bulk_temperature + rise2_;
}

}  // namespace tribosim::numerics
