#include "tribosim/numerics/polonsky_keer.hpp"

#include <algorithm>
#include <complex>
#include <numbers>
#include <cstdint>
#include <cmath>
#include <stdexcept>
#include <string>

namespace tribosim::numerics {
namespace {

// The pressure a node gets from one iteration before load scaling (B-15 ... B-17 with the
// hardness cap as a second bound): free nodes follow the conjugate direction, a node at a
// bound with a gradient pointing inwards (overlap at p = 0, or a separating tendency at p = H)
// re-enters with the gap step.
struct Step {
    double tau_cg = 0.0;       // conjugate gradient step
    double tau_overlap = 0.0;  // step for re-entering nodes
    double hardness = 0.0;
};

struct Trial {
    double pressure;
    bool entered;    // left a bound
    bool corrected;  // differs from p - tau t (entered or clipped)
};

inline Trial trial_pressure(double p, double t, double g, const Step& step) {
    const double H = step.hardness;
    double value;
    bool entered = false;
    if (p > 0.0 && p < H) {
        value = p - step.tau_cg * t;
    } else if (p <= 0.0) {
        if (g < 0.0) {
            value = -step.tau_overlap * g;
            entered = true;
        } else {
            value = 0.0;
        }
    } else {
        if (g > 0.0) {
            value = H - step.tau_overlap * g;
            entered = true;
        } else {
            value = H;
        }
    }
    bool clipped = false;
    if (value <= 0.0) {
        clipped = value < 0.0 || (p > 0.0);
        value = 0.0;
    } else if (value >= H) {
        clipped = value > H || p < H;
        value = H;
    }
    return {value, entered, entered || clipped};
}

// The pressure trial_pressure gives, without the flags and without branches (the hot passes
// use it): p is 0, free or H, and t = 0 off the free set, so every case is p - tau t - step g
// clamped to [0, H], with the gap step only at the bounds.
inline double trial_value(double p, double t, double g, bool free, const Step& step) {
    const double bound_step = static_cast<double>(!free) * step.tau_overlap;
    return std::min(step.hardness, std::max(0.0, p - step.tau_cg * t - bound_step * g));
}

inline bool is_free(double p, double H) { return (p > 0.0) & (p < H); }

// Sums over the free nodes of g - reference (shifted sums keep G accurate near convergence),
// and with the last iteration's residual r_old for the Polak-Ribiere factor (0 without it).
struct GapSums {
    long free = 0;
    double sum = 0.0;
    double sum_squares = 0.0;
    double cross = 0.0;          // sum (g - reference) r_old
    double previous_sum = 0.0;   // sum r_old
    void add(double shifted, double previous) {
        ++free;
        sum += shifted;
        sum_squares += shifted * shifted;
        cross += shifted * previous;
        previous_sum += previous;
    }
    // add(shifted, previous) when `counted`, without a branch
    void add_if(bool counted, double shifted, double previous) {
        const double weight = static_cast<double>(counted);
        free += counted;
        sum += weight * shifted;
        sum_squares += weight * shifted * shifted;
        cross += weight * shifted * previous;
        previous_sum += weight * previous;
    }
};

}  // namespace

PolonskyKeerSolver::PolonskyKeerSolver(const Grid& grid, const ElasticPair& materials)
    : grid_(grid), materials_(materials), convolution_(grid) {
    if (!(materials.youngs_modulus_1 > 0.0) || !(materials.youngs_modulus_2 > 0.0))
        throw std::invalid_argument("PolonskyKeerSolver: Young's moduli must be positive");
    composite_modulus_ = materials.composite_modulus();
    self_compliance_ = normal_self_compliance(grid, composite_modulus_);
    normal_kernel_ = normal_displacement_spectrum(convolution_, composite_modulus_);
    displacement_ = grid.zeros();
    direction_ = grid.zeros();
    // indices are 32-bit; a larger grid lists none and always takes the pass
    if (grid.size() <= std::numeric_limits<std::uint32_t>::max())
        leaving_candidates_.resize(std::max<std::size_t>(64, grid.size() / 16));
}

void PolonskyKeerSolver::full_displacement(const Field& pressure) {
    auto in = convolution_.input();
    in = pressure;
    auto result = convolution_.transform(normal_kernel_);
    displacement_ = result;
}

ContactResult PolonskyKeerSolver::solve(const Field& separation, const ContactSettings& settings, Field& pressure) {
    const Grid& grid = grid_;
    if (separation.rows() != grid.nx || separation.cols() != grid.ny)
        throw std::invalid_argument("PolonskyKeerSolver: separation is not nx-by-ny");
    if (!separation.allFinite()) throw std::invalid_argument("PolonskyKeerSolver: separation is not finite");
    if (!(settings.hardness > 0.0)) throw std::invalid_argument("PolonskyKeerSolver: hardness must be positive");
    if (!(settings.tolerance > 0.0)) throw std::invalid_argument("PolonskyKeerSolver: tolerance must be positive");
    if (settings.control == ContactControl::load) {
        if (!(settings.load >= 0.0) || !std::isfinite(settings.load))
            throw std::invalid_argument("PolonskyKeerSolver: load must be finite and >= 0");
        const double capacity = settings.hardness * grid.area();
        if (settings.load > capacity)
            throw std::invalid_argument("PolonskyKeerSolver: load " + std::to_string(settings.load) +
                                        " N exceeds hardness x domain area = " + std::to_string(capacity) +
                                        " N; the hardness-capped contact cannot carry it");
    } else if (!std::isfinite(settings.approach)) {
        throw std::invalid_argument("PolonskyKeerSolver: approach must be finite");
    }
    if (settings.control == ContactControl::approach && grid.boundary == Boundary::line_contact)
        throw std::invalid_argument(
            "PolonskyKeerSolver: approach control is undefined for line contact (the approach of a "
            "half-space line contact diverges logarithmically); use load control");
    if (settings.friction != nullptr &&
        (settings.friction->rows() != grid.nx || settings.friction->cols() != grid.ny))
        throw std::invalid_argument("PolonskyKeerSolver: friction field is not nx-by-ny");
    if (pressure.rows() != grid.nx || pressure.cols() != grid.ny) pressure = grid.zeros();
    hardness_ = settings.hardness;

    const double beta = materials_.dundurs_beta();
    const bool any_friction =
        settings.friction != nullptr ? (settings.friction->abs().maxCoeff() > 0.0) : settings.friction_coefficient != 0.0;
    coupled_ = settings.shear_coupling && any_friction && beta != 0.0;
    if (!coupled_) return solve_normal(separation, settings, settings.warm_start, pressure);

    // Normal-tangential coupling as a fixed point: the traction of the last pressure changes
    // the separation, the normal problem is solved again from the last pressure. The
    // contraction factor is about |beta mu| < 0.3, so few passes are needed.
    if (tangential_kernel_.empty())
        tangential_kernel_ = tangential_displacement_spectrum(convolution_, composite_modulus_, beta);
    if (traction_displacement_.rows() != grid.nx || !settings.warm_start) traction_displacement_ = grid.zeros();
    effective_separation_.resize(grid.nx, grid.ny);
    previous_pressure_.resize(grid.nx, grid.ny);
    ContactResult total;
    bool warm = settings.warm_start;
    for (int pass = 0; pass < settings.max_coupling_iterations; ++pass) {
        effective_separation_ = separation + traction_displacement_;
        previous_pressure_ = pressure;
        ContactResult result = solve_normal(effective_separation_, settings, warm, pressure);
        warm = true;
        total.iterations += result.iterations;
        total.convolutions += result.convolutions + 1;
        total.coupling_iterations = pass + 1;
        result.iterations = total.iterations;
        result.convolutions = total.convolutions;
        result.coupling_iterations = total.coupling_iterations;
        // traction displacement of the new pressure
        auto in = convolution_.input();
        if (settings.friction != nullptr)
            in = *settings.friction * pressure;
        else
            in = settings.friction_coefficient * pressure;
        traction_displacement_ = convolution_.transform(tangential_kernel_);
        const double pressure_sum = pressure.sum();
        const double change = pressure_sum > 0.0 ? (pressure - previous_pressure_).abs().sum() / pressure_sum : 0.0;
        total = result;
        if (!result.converged) return total;  // inner failure: reported as is
        if (pass > 0 && change <= settings.tolerance) {
            total.converged = true;
            return total;
        }
        total.converged = false;
        total.residual = std::max(result.residual, change);
    }
    return total;
}

ContactResult PolonskyKeerSolver::solve_normal(const Field& separation, const ContactSettings& settings, bool warm,
                                               Field& pressure) {
    const Grid& grid = grid_;
    const int nx = grid.nx, ny = grid.ny;
    const std::size_t n = grid.size();
    const double cell_area = grid.cell_area();
    const bool load_control = settings.control == ContactControl::load;
    const double H = settings.hardness;
    const double* h = separation.data();
    double* p = pressure.data();
    double* u = displacement_.data();
    const bool preconditioned = settings.preconditioned;
    if (preconditioned && preconditioner_.empty()) {
        // M = E* |k| / 2, the inverse of the Boussinesq spectrum 2 / (E* |k|); the lowest
        // frequency of the padded grid stands in for k = 0 (the mean is removed anyway)
        const double smallest_k = 2.0 * std::numbers::pi /
                                  std::max(convolution_.padded_nx() * grid_.dx, convolution_.padded_ny() * grid_.dy);
        const double modulus = composite_modulus_;
        preconditioner_ = convolution_.spectrum_from_frequency([modulus, smallest_k](double kx, double ky) {
            return std::complex<double>(0.5 * modulus * std::max(std::hypot(kx, ky), smallest_k), 0.0);
        });
    }
    double* t = direction_.data();
    const bool polak_ribiere = settings.direction_update == ContactSettings::DirectionUpdate::polak_ribiere;
    if (polak_ribiere && previous_residual_.size() != n) previous_residual_.assign(n, 0.0f);
    float* r_old = polak_ribiere ? previous_residual_.data() : nullptr;
    auto previous_at = [r_old](std::size_t c) { return r_old != nullptr ? static_cast<double>(r_old[c]) : 0.0; };
    ContactResult result;
    result.coupling_iterations = 1;

    // ---- initial pressure
    const double target = load_control ? settings.load / cell_area : 0.0;  // sum of p
    double alpha = load_control ? 0.0 : settings.approach;
    const double min_separation = separation.minCoeff();
    bool have_guess = warm && pressure.allFinite() && pressure.maxCoeff() > 0.0;
    if (have_guess) {
        for (std::size_t c = 0; c < n; ++c) p[c] = std::clamp(p[c], 0.0, H);
    }
    if (load_control) {
        if (target == 0.0) {
            pressure.setZero();
            displacement_.setZero();
            approach_ = min_separation;
            result.converged = true;
            result.approach = approach_;
            return result;
        }
        if (!have_guess) pressure.setConstant(target / static_cast<double>(n));
        // scale to the load, free nodes only when capped nodes leave room
        double free_sum = 0.0;
        long capped = 0;
        for (std::size_t c = 0; c < n; ++c) {
            if (p[c] >= H) ++capped;
            else free_sum += p[c];
        }
        const double room = target - (capped > 0 ? H * capped : 0.0);
        if (room > 0.0 && free_sum > 0.0) {
            const double s = room / free_sum;
            for (std::size_t c = 0; c < n; ++c)
                if (p[c] < H) p[c] = std::min(H, s * p[c]);
        } else {
            const double s = target / (free_sum + (capped > 0 ? H * capped : 0.0));
            for (std::size_t c = 0; c < n; ++c) p[c] *= s;
        }
        full_displacement(pressure);
        result.convolutions = 1;
    } else {
        if (alpha <= min_separation) {  // no interference: no contact
            pressure.setZero();
            displacement_.setZero();
            approach_ = alpha;
            result.converged = true;
            result.approach = alpha;
            return result;
        }
        if (!have_guess) {
            // interference over the self compliance, then the least-squares factor that best
            // closes the interference with that shape
            for (std::size_t c = 0; c < n; ++c) p[c] = std::max(0.0, alpha - h[c]) / self_compliance_;
            full_displacement(pressure);
            double numerator = 0.0, denominator = 0.0;
            for (std::size_t c = 0; c < n; ++c)
                if (p[c] > 0.0) {
                    numerator += (alpha - h[c]) * u[c];
                    denominator += u[c] * u[c];
                }
            const double s = denominator > 0.0 ? numerator / denominator : 1.0;
            for (std::size_t c = 0; c < n; ++c) p[c] = std::min(H, s * p[c]);
            result.convolutions = 1;
        }
        full_displacement(pressure);
        ++result.convolutions;
    }

    // ---- sums over the free set for the first iteration
    auto gap_sums = [&](double reference) {
        GapSums sums;
        for (std::size_t c = 0; c < n; ++c)
            if (p[c] > 0.0 && p[c] < H) sums.add(h[c] + u[c] - reference, previous_at(c));
        return sums;
    };
    double reference = load_control ? 0.0 : alpha;
    if (load_control) {
        const GapSums first = gap_sums(0.0);
        reference = first.free > 0 ? first.sum / first.free : min_separation;
    }
    GapSums sums = gap_sums(reference);

    bool reset_direction = true;  // delta = 0: steepest descent step
    double G_old = 0.0;
    const int refresh_interval = 50;  // recompute u = K * p at least this often (rounding drift)
    int since_refresh = 0;
    double tau_previous = 1.0 / self_compliance_;
    // Pa/m: the pressure per unit gap a node re-entering from a bound gets (B-16). It is the CG
    // step of the plain iteration; preconditioned, the step acts on z ~ M g, so it is converted
    // with the free-set ratio (g . z) / (g . g) (a step in the wrong units left capped nodes
    // that should leave the cap almost in place, and the step-size criterion then stopped the
    // iteration on a wrong capped set).
    double gap_step = 1.0 / self_compliance_;
    const bool finite_hardness = std::isfinite(H);
    const double clip_window_factor = 4.0;

    // Preconditioned under the cap: a residual that has not improved for this many iterations
    // hands over to the plain iteration (seen when nearly the whole domain is capped and the
    // free set is a few nodes; the plain iteration then converges, the preconditioned one
    // thrashes between capped and free nodes).
    const int stall_iterations = 10;
    double best_residual = std::numeric_limits<double>::infinity();
    int best_iteration = 0;
    bool stalled = false;
    bool collapsed = false;
    for (int iteration = 1; iteration <= settings.max_iterations; ++iteration) {
        result.iterations = iteration;
        // mean gap of the free set (B-6; for load control it estimates the approach) and G (B-7)
        double gap_mean = reference;
        double G = 0.0;
        double G_cross = 0.0;  // z . r_old over the free set, for Polak-Ribiere
        double gap_squares = 0.0;  // g . g over the free set (G before preconditioning)
        if (sums.free > 0) {
            if (load_control) {
                const double shift = sums.sum / sums.free;
                gap_mean = reference + shift;
                G = std::max(0.0, sums.sum_squares - sums.sum * shift);
                G_cross = sums.cross - shift * sums.previous_sum;
            } else {
                G = sums.sum_squares;
                G_cross = sums.cross;
            }
        }
        // preconditioned: z = M * g on the free set (mean-free for load control), G = g . z.
        // z stays in the transform buffer, whose nx-by-ny block input() keeps: the direction pass
        // below reads it cell by cell before writing the direction there.
        bool use_z = false;
        double z_mean = 0.0;
        if (preconditioned && sums.free > 0) {
            {
                auto in = convolution_.input();
                double* buffer = in.data();
                const Eigen::Index stride = in.outerStride();
                for (int i = 0; i < nx; ++i) {
                    double* row = buffer + i * stride;
                    const std::size_t base = static_cast<std::size_t>(i) * ny;
                    for (int j = 0; j < ny; ++j) {
                        const std::size_t c = base + j;
                        row[j] = (p[c] > 0.0 && p[c] < H) ? h[c] + u[c] - gap_mean : 0.0;
                    }
                }
            }
            auto smoothed = convolution_.transform(preconditioner_);
            ++result.convolutions;
            const Eigen::Index stride = smoothed.outerStride();
            double z_sum = 0.0, gz = 0.0, g_sum = 0.0, z_previous = 0.0, previous_sum = 0.0;
            for (int i = 0; i < nx; ++i) {
                const double* row = smoothed.data() + i * stride;
                const std::size_t base = static_cast<std::size_t>(i) * ny;
                for (int j = 0; j < ny; ++j) {
                    const std::size_t c = base + j;
                    if (p[c] > 0.0 && p[c] < H) {
                        const double g = h[c] + u[c] - gap_mean;
                        z_sum += row[j];
                        gz += g * row[j];
                        g_sum += g;
                        const double previous = previous_at(c);
                        z_previous += row[j] * previous;
                        previous_sum += previous;
                    }
                }
            }
            z_mean = load_control ? z_sum / sums.free : 0.0;
            gap_squares = G;
            G = std::max(0.0, gz - z_mean * g_sum);
            G_cross = z_previous - z_mean * previous_sum;
            use_z = true;
        }
        // B-8 (Fletcher-Reeves, restarted after set changes), or Polak-Ribiere with its own
        // restart at a negative factor
        double direction_factor = 0.0;
        if (!reset_direction && G_old > 0.0)
            direction_factor = polak_ribiere ? std::max(0.0, (G - G_cross) / G_old) : G / G_old;
        G_old = G;

        // conjugate direction (B-8, B-9), written to the transform buffer at the same time, and
        // what the step needs to know without another pass: the free-set pressure sum, the
        // overlapping nodes that will enter (B-16), the free nodes that may reach p = 0 and the
        // smallest step at which a free node would reach H
        double gap_direction = 0.0, direction_sum = 0.0, free_pressure_sum = 0.0;
        double overlap_sum = 0.0, overlap_max = 0.0;  // of -g over p = 0, g < 0
        long overlapping = 0;
        bool any_capped_before = false;
        // free nodes that a step below `clip_window` can bring to p = 0 (p - tau t <= 0), listed
        // so that the step's pressure sum needs no pass when they are few; a longer step means
        // a pass
        const double clip_window = clip_window_factor * tau_previous;
        std::uint32_t* candidates = leaving_candidates_.data();
        const std::size_t capacity = leaving_candidates_.size();
        std::size_t candidate_count = 0;
        double cap_step = std::numeric_limits<double>::infinity();  // min (H - p) / -t over t < 0
        {
            auto in = convolution_.input();
            double* buffer = in.data();
            const Eigen::Index stride = in.outerStride();
            for (int i = 0; i < nx; ++i) {
                double* row = buffer + i * stride;
                const std::size_t base = static_cast<std::size_t>(i) * ny;
                for (int j = 0; j < ny; ++j) {
                    const std::size_t c = base + j;
                    const double pc = p[c];
                    const double g = h[c] + u[c] - gap_mean;
                    double value = 0.0;
                    if (pc > 0.0 && pc < H) {
                        value = (use_z ? row[j] - z_mean : g) + direction_factor * t[c];
                        gap_direction += g * value;
                        direction_sum += value;
                        free_pressure_sum += pc;
                        if (value > 0.0) {
                            if (pc < clip_window * value) {
                                if (candidate_count < capacity) candidates[candidate_count] = static_cast<std::uint32_t>(c);
                                ++candidate_count;
                            }
                        } else if (value < 0.0 && finite_hardness) {
                            cap_step = std::min(cap_step, (H - pc) / -value);
                        }
                    } else if (pc <= 0.0) {
                        if (g < 0.0) {
                            ++overlapping;
                            overlap_sum -= g;
                            overlap_max = std::max(overlap_max, -g);
                        }
                    } else {
                        any_capped_before = true;
                    }
                    t[c] = value;
                    row[j] = value;
                    if (r_old != nullptr) r_old[c] = static_cast<float>((pc > 0.0 && pc < H) ? g : 0.0);
                }
            }
        }
        // r = K * t (B-10), its mean over the free set (B-11, B-12) and the step (B-13)
        auto response = convolution_.transform(normal_kernel_);
        ++result.convolutions;
        const double* r = response.data();
        const Eigen::Index r_stride = response.outerStride();
        double response_sum = 0.0, response_direction = 0.0;
        for (int i = 0; i < nx; ++i) {
            const double* row = r + i * r_stride;
            const std::size_t base = static_cast<std::size_t>(i) * ny;
            for (int j = 0; j < ny; ++j) {
                const std::size_t c = base + j;
                // t = 0 off the free set
                response_sum += static_cast<double>(is_free(p[c], H)) * row[j];
                response_direction += row[j] * t[c];
            }
        }
        const double response_mean = (load_control && sums.free > 0) ? response_sum / sums.free : 0.0;
        const double denominator = response_direction - response_mean * direction_sum;
        Step step;
        step.hardness = H;
        bool degenerate = false;
        if (denominator > 0.0 && gap_direction > 0.0 && std::isfinite(gap_direction / denominator)) {
            step.tau_cg = gap_direction / denominator;
            tau_previous = step.tau_cg;
            gap_step = use_z ? (gap_squares > 0.0 ? step.tau_cg * G / gap_squares : gap_step) : step.tau_cg;
        } else {
            // G = 0: the free set is solved, only set changes remain. Otherwise the direction
            // lost conjugacy to rounding: no step now, steepest descent next.
            step.tau_cg = 0.0;
            degenerate = G > 0.0;
        }
        step.tau_overlap = gap_step;

        // trial pressures, their sum and the set changes (B-15 ... B-17). When the step stays
        // inside the window of the listed nodes and no node reaches H (with a margin for
        // rounding), the sum follows from the sums above and the list; otherwise one pass
        // evaluates every trial pressure.
        double free_sum = 0.0;
        long capped = 0, entered = 0;
        bool corrected = false;
        const double margin = 1.0 - 1e-12;
        const bool sum_from_sums = !any_capped_before && candidate_count <= capacity &&
                                   step.tau_cg < margin * clip_window && step.tau_cg < margin * cap_step &&
                                   step.tau_overlap * overlap_max < margin * H;
        if (sum_from_sums) {
            // the unlisted free nodes stay free; the listed ones that reach p <= 0 drop out
            double dropped = 0.0;
            bool clipped = false;
            for (std::size_t k = 0; k < candidate_count; ++k) {
                const std::size_t c = candidates[k];
                const double value = p[c] - step.tau_cg * t[c];
                if (value <= 0.0) {
                    dropped += value;
                    clipped = true;
                }
            }
            free_sum = free_pressure_sum - step.tau_cg * direction_sum + step.tau_overlap * overlap_sum - dropped;
            entered = overlapping;
            corrected = overlapping > 0 || clipped;
        } else {
            for (std::size_t c = 0; c < n; ++c) {
                const double g = h[c] + u[c] - gap_mean;
                const Trial trial = trial_pressure(p[c], t[c], g, step);
                if (trial.pressure >= H) ++capped;
                else free_sum += trial.pressure;
                entered += trial.entered;
                corrected = corrected || trial.corrected;
            }
        }
        // delta = 0 when nodes entered the contact (B-16); Polak-Ribiere carries on
        reset_direction = (!polak_ribiere && entered > 0) || degenerate;

        // load balance (B-18, B-19: p <- (F_n / F_it) p; the thesis text has the ratio inverted)
        double scale_free = 1.0, scale_capped = 1.0;
        if (load_control) {
            const double room = target - (capped > 0 ? H * capped : 0.0);
            if (room > 0.0 && free_sum > 0.0) {
                scale_free = room / free_sum;
            } else {
                const double total = free_sum + (capped > 0 ? H * capped : 0.0);
                scale_free = scale_capped = total > 0.0 ? target / total : 1.0;
            }
        }
        const bool incremental = !corrected && capped == 0 && !any_capped_before && since_refresh < refresh_interval;

        // new pressure, change (B-20), and either the displacement update with the next
        // free-set sums, or the new pressure written to the transform buffer (r is not needed
        // then) for u = K * p
        double change = 0.0, pressure_sum = 0.0;
        bool clipped_late = false;
        GapSums next;
        const double next_reference = gap_mean;
        auto new_pressure = [&](std::size_t c) {
            const double g = h[c] + u[c] - gap_mean;
            const double trial = trial_value(p[c], t[c], g, is_free(p[c], H), step);
            double value = trial < H ? scale_free * trial : scale_capped * H;
            if (value > H) {
                value = H;
                clipped_late = true;
            }
            change += std::abs(value - p[c]);
            pressure_sum += value;
            p[c] = value;
            return value;
        };
        if (incremental) {
            for (int i = 0; i < nx; ++i) {
                const double* row = r + i * r_stride;
                const std::size_t base = static_cast<std::size_t>(i) * ny;
                for (int j = 0; j < ny; ++j) {
                    const std::size_t c = base + j;
                    const double value = new_pressure(c);
                    u[c] = scale_free * (u[c] - step.tau_cg * row[j]);
                    next.add_if(is_free(value, H), h[c] + u[c] - next_reference, previous_at(c));
                }
            }
            if (clipped_late) {
                full_displacement(pressure);
                ++result.convolutions;
                since_refresh = 0;
                next = gap_sums(next_reference);
            } else {
                ++since_refresh;
            }
        } else {
            {
                auto in = convolution_.input();
                double* buffer = in.data();
                const Eigen::Index stride = in.outerStride();
                for (int i = 0; i < nx; ++i) {
                    double* row = buffer + i * stride;
                    const std::size_t base = static_cast<std::size_t>(i) * ny;
                    for (int j = 0; j < ny; ++j) row[j] = new_pressure(base + j);
                }
            }
            auto displacement = convolution_.transform(normal_kernel_);
            ++result.convolutions;
            since_refresh = 0;
            const double* d = displacement.data();
            const Eigen::Index d_stride = displacement.outerStride();
            for (int i = 0; i < nx; ++i) {
                const double* row = d + i * d_stride;
                const std::size_t base = static_cast<std::size_t>(i) * ny;
                for (int j = 0; j < ny; ++j) {
                    const std::size_t c = base + j;
                    u[c] = row[j];
                    next.add_if(is_free(p[c], H), h[c] + u[c] - next_reference, previous_at(c));
                }
            }
        }
        sums = next;
        reference = next_reference;

        const double residual = load_control ? change / target : (pressure_sum > 0.0 ? change / pressure_sum : 0.0);
        result.residual = residual;
        if (!std::isfinite(residual)) break;  // reported as not converged
        // a load-controlled iteration whose pressure vanished cannot recover (no free node, no
        // overlap left to enter; seen from a scattered capped start): a warm start is dropped for
        // the cold one, a cold start reports non-convergence, never a zero-load solution
        if (load_control && !(pressure_sum > 0.0)) {
            result.residual = 1.0;
            collapsed = true;
            break;
        }
        // converged: small change and, with load control, the load carried
        const bool balanced = !load_control || std::abs(pressure_sum - target) <= 1e-9 * target;
        if (residual <= settings.tolerance && !degenerate && balanced) {
            result.converged = true;
            break;
        }
        if (residual < best_residual) {
            best_residual = residual;
            best_iteration = iteration;
        } else if (preconditioned && finite_hardness && iteration - best_iteration >= stall_iterations) {
            stalled = true;
            break;
        }
    }

    // exact displacement of the final pressure, approach and counts
    if (since_refresh > 0) {
        full_displacement(pressure);
        ++result.convolutions;
    }
    if (load_control) {
        // alpha = h + u on the free contact nodes (B-1); bounds from the other nodes if none
        double sum = 0.0;
        long free = 0;
        double upper = std::numeric_limits<double>::infinity(), lower = -upper;
        for (std::size_t c = 0; c < n; ++c) {
            const double contact_gap = h[c] + u[c];
            if (p[c] > 0.0 && p[c] < H) {
                sum += contact_gap;
                ++free;
            } else if (p[c] <= 0.0) {
                upper = std::min(upper, contact_gap);
            } else {
                lower = std::max(lower, contact_gap);
            }
        }
        if (free > 0) alpha = sum / free;
        else if (std::isfinite(upper) && std::isfinite(lower)) alpha = 0.5 * (upper + lower);
        else alpha = std::isfinite(lower) ? lower : upper;
    }
    approach_ = alpha;
    result.approach = alpha;
    double pressure_sum = 0.0;
    for (std::size_t c = 0; c < n; ++c) {
        pressure_sum += p[c];
        result.contact_points += p[c] > 0.0;
        result.capped_points += p[c] >= H;
    }
    result.load = pressure_sum * cell_area;
    // a second solve that replaces this result, its work counted with this one's
    auto continue_with = [&](const ContactSettings& next_settings, bool next_warm) {
        const int iterations = result.iterations, convolutions = result.convolutions;
        result = solve_normal(separation, next_settings, next_warm, pressure);
        result.iterations += iterations;
        result.convolutions += convolutions;
    };
    if (collapsed && have_guess) {
        continue_with(settings, false);
    } else if (preconditioned && finite_hardness && (result.converged || stalled)) {
        // Under the cap the preconditioned iteration is checked by the plain one, started from
        // its result: one iteration when the capped set is right, and the plain iteration's
        // answer when it is not or when the preconditioned one stalled (a stalled state is no
        // start: the plain iteration then starts afresh).
        ContactSettings plain = settings;
        plain.preconditioned = false;
        continue_with(plain, !stalled);
    }
    return result;
}

void PolonskyKeerSolver::surface_fields(const Field& separation, const Field& pressure, Field* gap,
                                        Field* displacement, Field* plastic_depression) const {
    const std::size_t n = grid_.size();
    const double* h = separation.data();
    const double* p = pressure.data();
    const double* u = displacement_.data();
    const double* traction = coupled_ ? traction_displacement_.data() : nullptr;
    if (gap != nullptr) gap->resize(grid_.nx, grid_.ny);
    if (displacement != nullptr) displacement->resize(grid_.nx, grid_.ny);
    if (plastic_depression != nullptr) plastic_depression->resize(grid_.nx, grid_.ny);
    for (std::size_t c = 0; c < n; ++c) {
        const double total_displacement = u[c] + (traction != nullptr ? traction[c] : 0.0);
        const double g = h[c] + total_displacement - approach_;
        if (gap != nullptr) gap->data()[c] = p[c] > 0.0 ? 0.0 : std::max(0.0, g);
        if (displacement != nullptr) displacement->data()[c] = total_displacement;
        if (plastic_depression != nullptr) plastic_depression->data()[c] = p[c] >= hardness_ ? std::max(0.0, -g) : 0.0;
    }
}

}  // namespace tribosim::numerics
