#include "reference_polonsky_keer.hpp"

#include <algorithm>
#include <cmath>
#include <complex>
#include <numbers>

namespace tribosim::testing {

using numerics::Convolution;
using numerics::KernelSpectrum;

namespace {

// p <- s p on the nodes below H with s such that sum p = pressure_sum, repeated while the
// scaling takes nodes to H; the whole field when the capped nodes leave no room
void balance_under_cap(Field& pressure, double pressure_sum, double H) {
    for (Eigen::Index pass = 0; pass < pressure.size(); ++pass) {
        long capped = 0;
        double free_sum = 0.0;
        for (Eigen::Index c = 0; c < pressure.size(); ++c) {
            if (pressure.data()[c] >= H)
                ++capped;
            else
                free_sum += pressure.data()[c];
        }
        const double room = pressure_sum - H * static_cast<double>(capped);
        if (!(room > 0.0 && free_sum > 0.0)) {
            pressure = (pressure * (pressure_sum / pressure.sum())).min(H);
            return;
        }
        bool newly_capped = false;
        for (Eigen::Index c = 0; c < pressure.size(); ++c) {
            double& p = pressure.data()[c];
            if (p >= H) continue;
            p *= room / free_sum;
            if (p >= H) {
                p = H;
                newly_capped = true;
            }
        }
        if (!newly_capped) return;
    }
}

}  // namespace

ReferenceContactResult reference_polonsky_keer(Convolution& convolution, const KernelSpectrum& kernel,
                                               const Field& separation, const ReferenceContactSettings& settings,
                                               Field& pressure) {
    const Eigen::Index n = separation.size();
    const double* h = separation.data();
    const double H = settings.hardness;
    const bool capped_possible = std::isfinite(H);
    const double pressure_sum = settings.pressure_sum;
    Field displacement(separation.rows(), separation.cols()), gap = displacement, response = displacement;
    Field direction = Field::Zero(separation.rows(), separation.cols());
    Field previous = displacement, preconditioned = displacement;
    if (settings.warm_start && pressure.sum() > 0.0)
        pressure *= pressure_sum / pressure.sum();
    else
        pressure.setConstant(pressure_sum / static_cast<double>(n));
    if (capped_possible) pressure = pressure.min(H);
    double* p = pressure.data();
    double* u = displacement.data();
    double* g = gap.data();
    double* t = direction.data();
    double* r = response.data();
    auto free = [&](Eigen::Index c) { return p[c] > 0.0 && p[c] < H; };
    double G_old = 1.0;
    bool conjugate = false;  // delta of the paper: 0 on the first step and after nodes entered
    ReferenceContactResult result;
    for (int iteration = 1; iteration <= settings.max_iterations; ++iteration) {
        result.iterations = iteration;
        convolution.input() = pressure;
        displacement = convolution.transform(kernel);
        ++result.convolutions;
        // gap relative to its mean over the free set (B-6), G (B-7)
        double gap_sum = 0.0;
        long contact = 0;
        for (Eigen::Index c = 0; c < n; ++c)
            if (free(c)) {
                gap_sum += h[c] + u[c];
                ++contact;
            }
        if (contact == 0) break;  // no free node left: reported as not converged
        const double gap_mean = gap_sum / static_cast<double>(contact);
        for (Eigen::Index c = 0; c < n; ++c) g[c] = h[c] + u[c] - gap_mean;
        double* z = g;
        if (settings.preconditioner != nullptr) {
            for (Eigen::Index c = 0; c < n; ++c) previous.data()[c] = free(c) ? g[c] : 0.0;
            convolution.input() = previous;
            preconditioned = convolution.transform(*settings.preconditioner);
            ++result.convolutions;
            z = preconditioned.data();
            double z_sum = 0.0;
            for (Eigen::Index c = 0; c < n; ++c)
                if (free(c)) z_sum += z[c];
            const double z_mean = z_sum / static_cast<double>(contact);
            for (Eigen::Index c = 0; c < n; ++c) z[c] -= z_mean;
        }
        double G = 0.0;
        for (Eigen::Index c = 0; c < n; ++c)
            if (free(c)) G += g[c] * z[c];
        // conjugate direction on the free set (B-8, B-9)
        const double factor = conjugate ? G / G_old : 0.0;
        G_old = G;
        for (Eigen::Index c = 0; c < n; ++c) t[c] = free(c) ? z[c] + factor * t[c] : 0.0;
        // r = K * t minus its free-set mean, step length (B-10 ... B-13)
        convolution.input() = direction;
        response = convolution.transform(kernel);
        ++result.convolutions;
        double response_sum = 0.0;
        for (Eigen::Index c = 0; c < n; ++c)
            if (free(c)) response_sum += r[c];
        const double response_mean = response_sum / static_cast<double>(contact);
        double gap_direction = 0.0, response_direction = 0.0;
        for (Eigen::Index c = 0; c < n; ++c)
            if (free(c)) {
                gap_direction += g[c] * t[c];
                response_direction += (r[c] - response_mean) * t[c];
            }
        const double tau = gap_direction / response_direction;
        // step projected on 0 <= p <= H; overlapping nodes at p = 0 and opening nodes at p = H
        // re-enter with the gap step (B-14 ... B-17)
        previous = pressure;
        for (Eigen::Index c = 0; c < n; ++c)
            if (previous.data()[c] > 0.0 && previous.data()[c] < H)
                p[c] = std::min(H, std::max(0.0, p[c] - tau * t[c]));
        long entered = 0;
        for (Eigen::Index c = 0; c < n; ++c)
            if (p[c] == 0.0 && g[c] < 0.0) {
                p[c] = capped_possible ? std::min(H, -tau * g[c]) : -tau * g[c];
                ++entered;
            }
        if (capped_possible) {
            // preconditioned, tau acts on z ~ M g: the step in gap units is tau (g . z) / (g . g)
            double gap_squares = 0.0;
            for (Eigen::Index c = 0; c < n; ++c)
                if (previous.data()[c] > 0.0 && previous.data()[c] < H) gap_squares += g[c] * g[c];
            const double gap_tau = settings.preconditioner != nullptr ? tau * G / gap_squares : tau;
            for (Eigen::Index c = 0; c < n; ++c)
                if (previous.data()[c] >= H && g[c] > 0.0) {
                    p[c] = std::max(0.0, H - gap_tau * g[c]);
                    ++entered;
                }
        }
        conjugate = entered == 0;
        // load balance (B-18, B-19); under the cap the free nodes carry what the capped ones
        // leave, and those the scaling takes to H are capped in turn
        if (capped_possible)
            balance_under_cap(pressure, pressure_sum, H);
        else
            pressure *= pressure_sum / pressure.sum();
        // the stopping rule (B-20)
        const double change = (pressure - previous).abs().sum() / pressure_sum;
        if (!std::isfinite(change)) break;
        const bool balanced = !capped_possible || std::abs(pressure.sum() - pressure_sum) <= 1e-9 * pressure_sum;
        if (change <= settings.tolerance && balanced) {
            result.converged = true;
            break;
        }
    }
    return result;
}

KernelSpectrum boussinesq_inverse(const Convolution& convolution, double composite_modulus) {
    const Grid& grid = convolution.grid();
    const double smallest_k =
        2.0 * std::numbers::pi / std::max(convolution.padded_nx() * grid.dx, convolution.padded_ny() * grid.dy);
    return convolution.spectrum_from_frequency([composite_modulus, smallest_k](double kx, double ky) {
        return std::complex<double>(0.5 * composite_modulus * std::max(std::hypot(kx, ky), smallest_k), 0.0);
    });
}

}  // namespace tribosim::testing
