#pragma once
// Matrix-free Krylov solvers for non-symmetric linear systems A x = b.
//
// Restarted GMRES(m) (Saad & Schultz 1986) with modified Gram-Schmidt and Givens rotations,
// and BiCGSTAB (van der Vorst 1992). The operator is applied through a callback, so A may be an
// FFT convolution. Each solver object owns its work vectors; solve() does not allocate once
// the object has seen a system of that size. Convergence is judged on the true relative
// residual ||b - A x|| / ||b|| (recomputed at the end, never only the recurrence estimate).
#include <Eigen/Core>
#include <functional>
#include <vector>

namespace tribosim::numerics {

// out = A in. `out` has the size of `in` on entry.
using LinearOperator = std::function<void(const Eigen::VectorXd& in, Eigen::VectorXd& out)>;

struct KrylovOptions {
    double tolerance = 1e-10;   // relative residual ||b - A x|| / ||b|| to reach
    int max_iterations = 1000;  // operator applications at most (restarts included)
};

struct KrylovResult {
    int iterations = 0;     // operator applications
    double residual = 0.0;  // final true relative residual
    bool converged = false;
};

class Gmres {
public:
    explicit Gmres(int restart = 40);
    // x holds the initial guess on entry and the solution on return.
    KrylovResult solve(const LinearOperator& apply, const Eigen::VectorXd& rhs, Eigen::VectorXd& x,
                       const KrylovOptions& options = {});
    int restart() const { return restart_; }

private:
    void reserve(Eigen::Index size);
    int restart_;
    std::vector<Eigen::VectorXd> basis_;  // m + 1 Arnoldi vectors
    Eigen::MatrixXd hessenberg_;          // (m + 1) x m
    Eigen::VectorXd cosines_, sines_, projected_, coefficients_;
    Eigen::VectorXd work_, residual_;
};

class Bicgstab {
public:
    KrylovResult solve(const LinearOperator& apply, const Eigen::VectorXd& rhs, Eigen::VectorXd& x,
                       const KrylovOptions& options = {});

private:
    void reserve(Eigen::Index size);
    Eigen::VectorXd residual_, shadow_, direction_, image_, half_, half_image_;
};

}  // namespace tribosim::numerics
