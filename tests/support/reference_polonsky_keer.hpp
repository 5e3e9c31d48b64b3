#pragma once
// The textbook single-loop conjugate gradient of Polonsky & Keer (1999), load control, as the
// reference of numerics::PolonskyKeerSolver: the sdk tests check that the fused solver reaches
// the same pressure, `tribosim bench contact` times both on the same surface (plain_* and
// preconditioned_* fields). Every iteration recomputes u = K * p and convolves the direction
// (two convolutions, three preconditioned); the free set is {0 < p < H}; the conjugate
// gradient restarts when nodes enter; it stops on the solver's rule
// dx dy sum |p - p_old| / F <= tolerance (B-20). Gap g = h + u - (its free-set mean).
// Under a hardness cap, nodes at p = H with an opening gap leave the cap with the gap step,
// the free nodes carry the load the capped ones leave, and convergence also needs the load
// carried; the loop stops unconverged if the free set empties (seen preconditioned with most
// of the contact capped).
#include <limits>

#include "tribosim/grid.hpp"
#include "tribosim/numerics/convolution.hpp"

namespace tribosim::testing {

struct ReferenceContactSettings {
    double pressure_sum = 0.0;                                  // sum of p over the cells: load / (dx dy)
    double hardness = std::numeric_limits<double>::infinity();  // Pa, upper bound of p
    double tolerance = 1e-8;
    int max_iterations = 10000;
    // The spectrum of an approximate inverse of K: z = M * g on the free set, its free-set
    // mean removed, t = z + delta t, delta = (g . z) / (g . z)_old (Vollebregt 2014, J. Comput.
    // Phys. 257). Null: the plain iteration.
    const numerics::KernelSpectrum* preconditioner = nullptr;
    bool warm_start = false;  // start from `pressure` rescaled to the load (else uniform)
};

struct ReferenceContactResult {
    bool converged = false;
    int iterations = 0;
    int convolutions = 0;
};

// Solves for `pressure` (nx-by-ny) on the separation h (>= 0) with the displacement kernel K.
ReferenceContactResult reference_polonsky_keer(numerics::Convolution& convolution,
                                               const numerics::KernelSpectrum& kernel, const Field& separation,
                                               const ReferenceContactSettings& settings, Field& pressure);

// M = E* |k| / 2, the inverse of the Boussinesq operator 2 / (E* |k|), with the lowest
// frequency of the padded grid for k = 0: the preconditioner of the solver's preconditioned mode.
numerics::KernelSpectrum boussinesq_inverse(const numerics::Convolution& convolution, double composite_modulus);

}  // namespace tribosim::testing
