#pragma once
// Elastic-plastic contact by the semi-analytical method (SAM): Polonsky-Keer contact of the two
// surfaces (polonsky_keer.hpp), a plastic zone of nx x ny x nz cuboids below the surface of one
// body (eigenstrain.hpp), von Mises plasticity with isotropic hardening and radial return, and
// the stress-based plasticity loop of the thesis (Bosman 2011, sec. 3.1, Fig. 3-2 ... 3-4):
//
//   repeat (contact loop, from the plastic state at the start of the step):
//     p      <- contact of the separation h + u_pl                        (PK, warm start)
//     repeat (plasticity loop):
//       sigma = Love(p + p_s, q) + S(e_p)     elastic + residual stress at the cell centres
//       stop when every cell has sigma_vm - sigma_y(e_eq, z) <= tol sigma_y   (eq. 3-8)
//       radial return of every cell outside the yield surface:
//         sigma_vm - 3 G dlambda = sigma_y(e_eq + dlambda),   d e_p = 3/2 dlambda s / sigma_vm
//     u_pl   <- surface displacement of e_p                               (eq. 3-6, by Betti)
//   until u_pl changes by less than the coupling tolerance.
//
// Hardening: Swift, sigma_y = B (C + alpha e_eq)^n (thesis eq. 3-9 / 4-1; alpha converts e_eq to
// micro-strain), optionally scaled by a depth profile: sigma_y(z, e) = Y(z) (C + alpha e)^n / C^n.
// n = 0 gives perfect plasticity at sigma_y = B.
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "tribosim/grid.hpp"
#include "tribosim/numerics/eigenstrain.hpp"
#include "tribosim/numerics/love_stress.hpp"
#include "tribosim/numerics/polonsky_keer.hpp"

namespace tribosim::numerics {

struct SwiftHardening {
    double strength = 1750e6;  // B, Pa
    double offset = 16.0;      // C, in units of e_eq / alpha (micro-strain for alpha = 1e6)
    double exponent = 0.067;   // n
    double scale = 1e6;        // alpha
    double yield_stress(double equivalent_plastic_strain) const;  // Pa
    double slope(double equivalent_plastic_strain) const;         // d sigma_y / d e_eq, Pa
};

struct SamSettings {
    int layers = 16;                // cuboids in depth
    double max_depth = 0.0;         // m, depth of the plastic zone (layer thickness max_depth / layers)
    double yield_tolerance = 1e-3;  // relative overshoot of the yield surface accepted (eq. 3-8)
    int max_plastic_iterations = 300;
    int max_contact_iterations = 30;
    double contact_tolerance = 1e-4;  // relative change of the plastic displacement (max norm)
    int load_steps = 1;               // sub-steps from the previous load to this one
    // true: the thesis's nested loops (Fig. 3-2), a full plasticity loop per contact solve, each
    // restarted from the step's initial state; false: one loop in which every return-mapping pass
    // is followed by a contact solve with the updated plastic displacement (plastic strain
    // accumulates within the step).
    bool nested_loops = false;
    // Stop (failure) when the equivalent plastic strain exceeds this during the loops (the SAM's
    // small-strain validity; beyond it a surface plastic zone may collapse and the loop diverge).
    double strain_limit = 1.0;
    double friction = 0.0;                  // mu, shear traction q = mu p on the plastic body
    const Field* friction_field = nullptr;  // local mu (nx-by-ny); overrides `friction` when given
    double traction_sign = 1.0;             // direction of q along x on the plastic body (+1 or -1)
    bool counter_body_plastic = false;      // the other body has the same plastic displacement (identical bodies)
    ContactSettings contact;                // tolerance, iterations; the load is set per step
};

// Plastic state of the cuboids (carried between increments).
struct PlasticState {
    TensorLayers plastic_strain;                   // [component][layer], tensor strains
    std::vector<Field> equivalent_plastic_strain;  // [layer]
    bool empty() const { return equivalent_plastic_strain.empty(); }
};

struct SamResult {
    ContactResult contact;  // of the last contact solve
    bool converged = false;
    bool plastic = false;         // any cell yielded (now or before)
    int plastic_iterations = 0;   // return-mapping passes, all steps and contact iterations
    int contact_iterations = 0;   // contact solves
    double yield_residual = 0.0;  // max (sigma_vm - sigma_y) / sigma_y at the end (<= tol when converged)
    double contact_change = 0.0;  // last relative change of the plastic displacement
    std::string failure;          // why it did not converge
    double max_equivalent_plastic_strain = 0.0;
    double depth_of_max = 0.0;    // m, centre depth of that cell
    double residual_depth = 0.0;  // m, max plastic surface displacement (both bodies)
    bool strain_limit_exceeded = false;
    // the plastic zone touches the deepest layer / the lateral grid edge (> 10 % of the maximum)
    bool zone_at_bottom = false;
    bool zone_at_edge = false;
};

class SamSolver {
public:
    // `yield_profile`: optional initial yield stress against depth (Pa at m); empty: Swift B C^n.
    SamSolver(const Grid& grid, const ElasticPair& materials, int plastic_body, const SwiftHardening& hardening,
              std::function<double(double)> yield_profile, int layers, double max_depth);
    SamSolver(const SamSolver&) = delete;
    SamSolver& operator=(const SamSolver&) = delete;

    // Contact at `load` (N) from the state `state` (updated), stepping from `previous_load`.
    // `pressure` is the warm start and the result. Never throws for non-convergence: see result.
    SamResult solve(const Field& separation, double previous_load, double load, const SamSettings& settings,
                    PlasticState& state, Field& pressure);

    PlasticState zero_state() const;
    const Grid& grid() const { return grid_; }
    int layers() const { return layers_; }
    double layer_thickness() const { return layer_thickness_; }
    double depth(int layer) const { return (layer + 0.5) * layer_thickness_; }
    double initial_yield_stress(int layer) const { return initial_yield_[static_cast<std::size_t>(layer)]; }
    double yield_stress(int layer, double equivalent_plastic_strain) const;

    // Fields of the last solve.
    const Field& plastic_displacement() const { return plastic_displacement_; }  // m, total gap increase
    const Field& gap() const { return gap_; }
    const Field& elastic_displacement() const { return elastic_displacement_; }
    const std::vector<Field>& von_mises() const { return von_mises_; }    // [layer], Pa
    const std::array<VolumeField, 6>& stress() const { return stress_; }  // total stress, Pa
    // Stress tensor at the surface (z = 0) after the last solve (xx, yy, zz, xy, xz, yz; Pa): the
    // Love stress of the contact pressure and traction at z = 0 plus the in-plane residual stress
    // (xx, yy, xy) of the top cuboid layer, taken as uniform over it as the SAM discretisation does;
    // the residual sigma_zz, sigma_xz, sigma_yz vanish on the free surface. `pressure` is the
    // solved pressure, `settings` give the traction as in the solve.
    void surface_stress(const Field& pressure, const SamSettings& settings, std::array<Field, 6>& stress);
    // Largest elastic von Mises stress / yield stress of the last contact solve before plasticity.
    double elastic_yield_ratio() const { return elastic_yield_ratio_; }
    std::size_t memory_bytes() const;
    // Seconds spent in the last solve: contact solves, plastic iterations (stress evaluation + return).
    double contact_seconds() const { return contact_seconds_; }
    double plastic_seconds() const { return plastic_seconds_; }

private:
    // sigma = Love(p + p_s, q) + S(e_p), von Mises, and the largest relative overshoot
    double evaluate_stress(const Field& pressure, const SamSettings& settings, const PlasticState& state);
    // one radial-return pass; returns the number of cells returned
    long return_mapping(PlasticState& state);
    void update_plastic_displacement(const PlasticState& state, const SamSettings& settings);
    void summarise(const PlasticState& state, SamResult& result) const;
    bool check_limits(const PlasticState& state, const SamSettings& settings, double overshoot,
                      SamResult& result) const;
    // contact of the separation plus the plastic displacement, warm-started from `pressure`;
    // false (failure recorded) when it does not converge
    bool solve_contact(const Field& separation, ContactSettings& contact_settings, const PlasticState& state,
                       Field& pressure, SamResult& result);
    bool interleaved_step(const Field& separation, const SamSettings& settings, ContactSettings& contact_settings,
                          PlasticState& state, Field& pressure, bool& first_solve, SamResult& result);

    Grid grid_;
    ElasticPair materials_;
    int plastic_body_;
    double youngs_modulus_, poisson_ratio_, shear_modulus_;
    SwiftHardening hardening_;
    int layers_;
    double layer_thickness_;
    std::vector<double> initial_yield_;  // per layer, Pa
    double hardening_reference_;         // C^n (or 1 for n = 0)
    PolonskyKeerSolver contact_;
    EigenstrainHalfSpace eigenstrain_;
    SubsurfaceStress love_;
    std::unique_ptr<SubsurfaceStress> surface_love_;  // depths 0 and the top layer centre, made on first use
    std::array<Field, 6> surface_elastic_, top_layer_boussinesq_;
    // work fields
    TensorLayers residual_stress_;  // terms (1) + (2)
    Field surface_pressure_;        // p_s
    Field load_pressure_;           // p + p_s
    Field shear_;
    std::array<VolumeField, 6> love_stress_;
    std::array<VolumeField, 6> stress_;
    std::vector<Field> von_mises_;
    Field plastic_displacement_, body_plastic_displacement_, gap_, elastic_displacement_, effective_separation_;
    double elastic_yield_ratio_ = 0.0;
    double contact_seconds_ = 0.0, plastic_seconds_ = 0.0;
};

}  // namespace tribosim::numerics
