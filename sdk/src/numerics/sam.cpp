#include "tribosim/numerics/sam.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>

namespace tribosim::numerics {

namespace {
double seconds_since(std::chrono::steady_clock::time_point start) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

double von_mises_of(const double s[6]) {
    const double mean = (s[0] + s[1] + s[2]) / 3.0;
    const double dxx = s[0] - mean, dyy = s[1] - mean, dzz = s[2] - mean;
    const double j2 = 0.5 * (dxx * dxx + dyy * dyy + dzz * dzz) + s[3] * s[3] + s[4] * s[4] + s[5] * s[5];
    return std::sqrt(3.0 * j2);
}
}  // namespace

double SwiftHardening::yield_stress(double equivalent_plastic_strain) const {
    if (exponent == 0.0) return strength;
    return strength * std::pow(offset + scale * equivalent_plastic_strain, exponent);
}

double SwiftHardening::slope(double equivalent_plastic_strain) const {
    if (exponent == 0.0) return 0.0;
    return strength * exponent * scale * std::pow(offset + scale * equivalent_plastic_strain, exponent - 1.0);
}

SamSolver::SamSolver(const Grid& grid, const ElasticPair& materials, int plastic_body, const SwiftHardening& hardening,
                     std::function<double(double)> yield_profile, int layers, double max_depth)
    : grid_(grid),
      materials_(materials),
      plastic_body_(plastic_body),
      youngs_modulus_(plastic_body == 0 ? materials.youngs_modulus_1 : materials.youngs_modulus_2),
      poisson_ratio_(plastic_body == 0 ? materials.poisson_ratio_1 : materials.poisson_ratio_2),
      shear_modulus_(youngs_modulus_ / (2.0 * (1.0 + poisson_ratio_))),
      hardening_(hardening),
      layers_(layers),
      layer_thickness_(max_depth / layers),
      hardening_reference_(hardening.exponent == 0.0 ? 1.0 : std::pow(hardening.offset, hardening.exponent)),
      contact_(grid, materials),
      eigenstrain_(grid, layers, max_depth / layers, youngs_modulus_, poisson_ratio_,
                   [a = 0.5 * grid.dx, b = 0.5 * grid.dy, nu = poisson_ratio_](double x, double y, double z) {
                       const StressTensor s = patch_stress(SurfaceLoad::pressure, x, y, z, a, b, nu);
                       return SymmetricTensor{s.xx, s.yy, s.zz, s.xy, s.xz, s.yz};
                   }),
      love_(
          grid,
          [&] {
              std::vector<double> depths;
              for (int k = 0; k < layers; ++k) depths.push_back((k + 0.5) * max_depth / layers);
              return depths;
          }(),
          plastic_body == 0 ? materials.poisson_ratio_1 : materials.poisson_ratio_2, true) {
    if (plastic_body != 0 && plastic_body != 1) throw std::invalid_argument("SamSolver: plastic body must be 0 or 1");
    if (!(hardening.strength > 0.0) || hardening.exponent < 0.0 ||
        (hardening.exponent > 0.0 && !(hardening.offset > 0.0)))
        throw std::invalid_argument("SamSolver: bad Swift constants");
    for (int k = 0; k < layers; ++k) {
        const double base = yield_profile ? yield_profile(depth(k)) : hardening.yield_stress(0.0);
        if (!(base > 0.0) || !std::isfinite(base)) throw std::invalid_argument("SamSolver: yield stress must be > 0");
        initial_yield_.push_back(base);
    }
    residual_stress_ = zero_tensor_layers(grid, layers);
    surface_pressure_ = grid.zeros();
    von_mises_.assign(static_cast<std::size_t>(layers), grid.zeros());
    plastic_displacement_ = grid.zeros();
    body_plastic_displacement_ = grid.zeros();
}

double SamSolver::yield_stress(int layer, double equivalent_plastic_strain) const {
    // Swift law scaled to the layer's initial yield stress
    return initial_yield_[static_cast<std::size_t>(layer)] * hardening_.yield_stress(equivalent_plastic_strain) /
           (hardening_.strength * hardening_reference_);
}

PlasticState SamSolver::zero_state() const {
    PlasticState state;
    state.plastic_strain = zero_tensor_layers(grid_, layers_);
    state.equivalent_plastic_strain.assign(static_cast<std::size_t>(layers_), grid_.zeros());
    return state;
}

double SamSolver::evaluate_stress(const Field& pressure, const SamSettings& settings, const PlasticState& state) {
    bool any_plastic = false;
    for (const auto& layer : state.equivalent_plastic_strain)
        if (layer.maxCoeff() > 0.0) any_plastic = true;
    if (any_plastic) {
        eigenstrain_.apply(state.plastic_strain, residual_stress_, surface_pressure_);
    } else {
        for (auto& component : residual_stress_)
            for (auto& layer : component) layer.setZero();
        surface_pressure_.setZero();
    }
    load_pressure_ = pressure + surface_pressure_;
    const bool with_shear = settings.friction != 0.0 || settings.friction_field != nullptr;
    if (settings.friction_field)
        shear_ = settings.traction_sign * (*settings.friction_field) * pressure;
    else if (with_shear)
        shear_ = (settings.traction_sign * settings.friction) * pressure;
    love_.compute(load_pressure_, with_shear ? &shear_ : nullptr, love_stress_);
    double overshoot = -1.0;
    for (int c = 0; c < 6; ++c) {
        stress_[static_cast<std::size_t>(c)].depths = love_stress_[static_cast<std::size_t>(c)].depths;
        stress_[static_cast<std::size_t>(c)].layers.resize(static_cast<std::size_t>(layers_));
    }
    for (int k = 0; k < layers_; ++k) {
        for (int c = 0; c < 6; ++c)
            stress_[static_cast<std::size_t>(c)].layers[static_cast<std::size_t>(k)] =
                love_stress_[static_cast<std::size_t>(c)].layers[static_cast<std::size_t>(k)] +
                residual_stress_[static_cast<std::size_t>(c)][static_cast<std::size_t>(k)];
        Field& vm = von_mises_[static_cast<std::size_t>(k)];
        const Field& eq = state.equivalent_plastic_strain[static_cast<std::size_t>(k)];
        for (int i = 0; i < grid_.nx; ++i)
            for (int j = 0; j < grid_.ny; ++j) {
                double s[6];
                for (int c = 0; c < 6; ++c)
                    s[c] = stress_[static_cast<std::size_t>(c)].layers[static_cast<std::size_t>(k)](i, j);
                vm(i, j) = von_mises_of(s);
                const double yield = yield_stress(k, eq(i, j));
                overshoot = std::max(overshoot, (vm(i, j) - yield) / yield);
            }
    }
    return overshoot;
}

long SamSolver::return_mapping(PlasticState& state) {
    long returned = 0;
    const double three_g = 3.0 * shear_modulus_;
    for (int k = 0; k < layers_; ++k) {
        Field& eq = state.equivalent_plastic_strain[static_cast<std::size_t>(k)];
        const Field& vm = von_mises_[static_cast<std::size_t>(k)];
        for (int i = 0; i < grid_.nx; ++i)
            for (int j = 0; j < grid_.ny; ++j) {
                const double trial = vm(i, j);
                const double e0 = eq(i, j);
                if (!(trial > yield_stress(k, e0))) continue;
                // sigma_vm - 3 G dl = sigma_y(e0 + dl): g convex and decreasing, Newton from 0
                // approaches the root from below without overshoot.
                double increment = 0.0;
                const double scale_profile =
                    initial_yield_[static_cast<std::size_t>(k)] / (hardening_.strength * hardening_reference_);
                for (int n = 0; n < 30; ++n) {
                    const double g = trial - three_g * increment - yield_stress(k, e0 + increment);
                    const double derivative = three_g + scale_profile * hardening_.slope(e0 + increment);
                    const double step = g / derivative;
                    increment += step;
                    if (std::abs(step) <= 1e-14 * (increment + 1e-30)) break;
                }
                if (!(increment > 0.0)) continue;
                double s[6];
                for (int c = 0; c < 6; ++c)
                    s[c] = stress_[static_cast<std::size_t>(c)].layers[static_cast<std::size_t>(k)](i, j);
                const double mean = (s[0] + s[1] + s[2]) / 3.0;
                for (int c = 0; c < 3; ++c) s[c] -= mean;
                const double factor = 1.5 * increment / trial;
                for (int c = 0; c < 6; ++c)
                    state.plastic_strain[static_cast<std::size_t>(c)][static_cast<std::size_t>(k)](i, j) +=
                        factor * s[c];
                eq(i, j) = e0 + increment;
                ++returned;
            }
    }
    return returned;
}

void SamSolver::update_plastic_displacement(const PlasticState& state, const SamSettings& settings) {
    eigenstrain_.surface_displacement(state.plastic_strain, body_plastic_displacement_);
    plastic_displacement_ = body_plastic_displacement_;
    if (settings.counter_body_plastic) {
        if (settings.friction == 0.0 && settings.friction_field == nullptr) {
            plastic_displacement_ *= 2.0;
        } else {
            // the counter body carries -q: its field is the x-mirror (exact for p even in x)
            for (int i = 0; i < grid_.nx; ++i)
                plastic_displacement_.row(i) += body_plastic_displacement_.row(grid_.nx - 1 - i);
        }
    }
}

bool SamSolver::check_limits(const PlasticState& state, const SamSettings& settings, double overshoot,
                             SamResult& result) const {
    double maximum = 0.0;
    for (const auto& layer : state.equivalent_plastic_strain) maximum = std::max(maximum, layer.maxCoeff());
    if (maximum > settings.strain_limit) {
        result.strain_limit_exceeded = true;
        result.yield_residual = overshoot;
        result.failure = "the equivalent plastic strain exceeded " + std::to_string(settings.strain_limit) +
                         " in the plasticity loop (beyond the small-strain validity of the SAM)";
        summarise(state, result);
        return false;
    }
    if (!std::isfinite(maximum) || overshoot > 1e3) {
        result.yield_residual = overshoot;
        result.failure = "the plasticity loop diverges";
        summarise(state, result);
        return false;
    }
    return true;
}

void SamSolver::summarise(const PlasticState& state, SamResult& result) const {
    result.max_equivalent_plastic_strain = 0.0;
    result.depth_of_max = 0.0;
    for (int k = 0; k < layers_; ++k) {
        const double m = state.equivalent_plastic_strain[static_cast<std::size_t>(k)].maxCoeff();
        if (m > result.max_equivalent_plastic_strain) {
            result.max_equivalent_plastic_strain = m;
            result.depth_of_max = depth(k);
        }
    }
    result.plastic = result.max_equivalent_plastic_strain > 0.0;
    result.residual_depth = plastic_displacement_.maxCoeff();
    const double threshold = 0.1 * result.max_equivalent_plastic_strain;
    result.zone_at_bottom = result.plastic && state.equivalent_plastic_strain.back().maxCoeff() > threshold;
    result.zone_at_edge = false;
    if (result.plastic)
        for (const auto& layer : state.equivalent_plastic_strain) {
            const int nx = grid_.nx, ny = grid_.ny;
            if (layer.row(0).maxCoeff() > threshold || layer.row(nx - 1).maxCoeff() > threshold ||
                layer.col(0).maxCoeff() > threshold || layer.col(ny - 1).maxCoeff() > threshold)
                result.zone_at_edge = true;
        }
}

bool SamSolver::solve_contact(const Field& separation, ContactSettings& contact_settings, const PlasticState& state,
                              Field& pressure, SamResult& result) {
    effective_separation_ = separation + plastic_displacement_;
    if (pressure.rows() != grid_.nx || pressure.cols() != grid_.ny) pressure = grid_.zeros();
    contact_settings.warm_start = pressure.allFinite() && pressure.sum() > 0.0;
    const auto clock = std::chrono::steady_clock::now();
    result.contact = contact_.solve(effective_separation_, contact_settings, pressure);
    contact_seconds_ += seconds_since(clock);
    ++result.contact_iterations;
    if (result.contact.converged) return true;
    result.failure = "the contact solver did not converge";
    summarise(state, result);
    return false;
}

bool SamSolver::interleaved_step(const Field& separation, const SamSettings& settings,
                                 ContactSettings& contact_settings, PlasticState& state, Field& pressure,
                                 bool& first_solve, SamResult& result) {
    for (int iteration = 0;; ++iteration) {
        if (!solve_contact(separation, contact_settings, state, pressure, result)) return false;
        auto clock = std::chrono::steady_clock::now();
        const double overshoot = evaluate_stress(pressure, settings, state);
        if (first_solve) elastic_yield_ratio_ = overshoot + 1.0;
        first_solve = false;
        result.yield_residual = overshoot;
        if (!std::isfinite(overshoot)) {
            plastic_seconds_ += seconds_since(clock);
            result.failure = "non-finite stress in the plasticity loop";
            summarise(state, result);
            return false;
        }
        // converged: the stress of the contact solved with the current plastic displacement is
        // on or inside the yield surface everywhere
        if (overshoot <= settings.yield_tolerance) {
            plastic_seconds_ += seconds_since(clock);
            result.contact_change = 0.0;
            return true;
        }
        if (iteration >= settings.max_plastic_iterations) {
            plastic_seconds_ += seconds_since(clock);
            result.failure = "the plasticity loop did not reach the yield surface";
            summarise(state, result);
            return false;
        }
        return_mapping(state);
        ++result.plastic_iterations;
        if (!check_limits(state, settings, overshoot, result)) {
            plastic_seconds_ += seconds_since(clock);
            return false;
        }
        update_plastic_displacement(state, settings);
        plastic_seconds_ += seconds_since(clock);
    }
}

SamResult SamSolver::solve(const Field& separation, double previous_load, double load, const SamSettings& settings,
                           PlasticState& state, Field& pressure) {
    if (state.empty()) state = zero_state();
    if (static_cast<int>(state.equivalent_plastic_strain.size()) != layers_)
        throw std::invalid_argument("SamSolver: plastic state has the wrong number of layers");
    SamResult result;
    contact_seconds_ = 0.0;
    plastic_seconds_ = 0.0;
    const int steps = std::max(1, settings.load_steps);
    ContactSettings contact_settings = settings.contact;
    contact_settings.control = ContactControl::load;
    update_plastic_displacement(state, settings);
    bool first_solve = true;
    for (int step = 1; step <= steps; ++step) {
        contact_settings.load = previous_load + (load - previous_load) * step / steps;
        if (!settings.nested_loops) {
            if (!interleaved_step(separation, settings, contact_settings, state, pressure, first_solve, result))
                return result;
            continue;
        }
        const PlasticState start = state;
        bool step_converged = false;
        double relaxation = 0.5;
        Field previous_residual = grid_.zeros();
        for (int iteration = 0; iteration < settings.max_contact_iterations; ++iteration) {
            state = start;
            if (!solve_contact(separation, contact_settings, state, pressure, result)) return result;
            auto clock = std::chrono::steady_clock::now();
            double overshoot = evaluate_stress(pressure, settings, state);
            if (first_solve) elastic_yield_ratio_ = overshoot + 1.0;
            first_solve = false;
            int iterations = 0;
            while (overshoot > settings.yield_tolerance) {
                if (iterations >= settings.max_plastic_iterations) {
                    plastic_seconds_ += seconds_since(clock);
                    result.yield_residual = overshoot;
                    result.failure = "the plasticity loop did not reach the yield surface";
                    summarise(state, result);
                    return result;
                }
                return_mapping(state);
                if (!check_limits(state, settings, overshoot, result)) {
                    plastic_seconds_ += seconds_since(clock);
                    return result;
                }
                overshoot = evaluate_stress(pressure, settings, state);
                ++iterations;
                ++result.plastic_iterations;
                if (!std::isfinite(overshoot)) {
                    plastic_seconds_ += seconds_since(clock);
                    result.yield_residual = overshoot;
                    result.failure = "non-finite stress in the plasticity loop";
                    summarise(state, result);
                    return result;
                }
            }
            plastic_seconds_ += seconds_since(clock);
            result.yield_residual = overshoot;
            const Field previous = plastic_displacement_;
            update_plastic_displacement(state, settings);
            Field residual = plastic_displacement_ - previous;
            const double scale = plastic_displacement_.abs().maxCoeff();
            result.contact_change = scale > 0.0 ? residual.abs().maxCoeff() / scale : 0.0;
            if (result.contact_change <= settings.contact_tolerance) {
                step_converged = true;
                break;
            }
            // The map u_pl -> p -> e_p -> u_pl over-corrects at large plastic loads; relax it
            // with Aitken's factor (Irons & Tuck 1969) from the last two residuals.
            if (iteration > 0) {
                const Field difference = residual - previous_residual;
                const double denominator = (difference * difference).sum();
                if (denominator > 0.0)
                    relaxation =
                        std::clamp(-relaxation * (previous_residual * difference).sum() / denominator, 0.05, 1.0);
            }
            previous_residual = residual;
            plastic_displacement_ = previous + relaxation * residual;
        }
        if (!step_converged) {
            result.failure = "the contact and plasticity loops did not settle";
            summarise(state, result);
            return result;
        }
    }
    contact_.surface_fields(effective_separation_, pressure, &gap_, &elastic_displacement_, nullptr);
    result.converged = true;
    summarise(state, result);
    return result;
}

void SamSolver::surface_stress(const Field& pressure, const SamSettings& settings, std::array<Field, 6>& stress) {
    if (!surface_love_)
        surface_love_ = std::make_unique<SubsurfaceStress>(grid_, std::vector<double>{0.0, depth(0)}, poisson_ratio_);
    const bool with_shear = settings.friction != 0.0 || settings.friction_field != nullptr;
    if (settings.friction_field)
        shear_ = settings.traction_sign * (*settings.friction_field) * pressure;
    else if (with_shear)
        shear_ = (settings.traction_sign * settings.friction) * pressure;
    surface_love_->compute_layer(0, pressure, with_shear ? &shear_ : nullptr, surface_elastic_);
    // residual stress at the top-layer centre = terms (1) + (2) + Boussinesq(p_s) of the last
    // evaluation, which the converged loops make with the final state
    surface_love_->compute_layer(1, surface_pressure_, nullptr, top_layer_boussinesq_);
    for (int c = 0; c < 6; ++c) stress[static_cast<std::size_t>(c)] = surface_elastic_[static_cast<std::size_t>(c)];
    for (const StressComponent in_plane : {StressComponent::xx, StressComponent::yy, StressComponent::xy}) {
        const auto c = static_cast<std::size_t>(in_plane);
        stress[c] += residual_stress_[c][0] + top_layer_boussinesq_[c];
    }
}

std::size_t SamSolver::memory_bytes() const {
    const std::size_t cells = grid_.size() * static_cast<std::size_t>(layers_);
    // state (7), residual (6), Love (6), total stress (6), von Mises (1) per cell; Love kernel
    // spectra: 12 per layer of the padded r2c size
    const std::size_t fields = 26 * cells * sizeof(double);
    const std::size_t love_kernels = 12 * static_cast<std::size_t>(layers_) * static_cast<std::size_t>(2 * grid_.nx) *
                                     static_cast<std::size_t>(grid_.ny + 1) * 16;
    return eigenstrain_.memory_bytes() + fields + love_kernels;
}

}  // namespace tribosim::numerics
