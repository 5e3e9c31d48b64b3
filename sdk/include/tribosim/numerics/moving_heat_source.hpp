#pragma once
// Surface temperature of a half-space heated by uniform rectangular surface sources that are
// fixed in the contact frame while the body moves along x (Bosman & de Rooij 2010, Paper A
// eq. 4; Carslaw & Jaeger 1959 sec. 10.7; Tian & Kennedy 1994).
//
// A body of conductivity K and diffusivity kappa whose surface moves with velocity V along x
// receives, from time 0 on, a flux of 1 W/m^2 on the cell [-dx/2, dx/2] x [-dy/2, dy/2]. The
// surface temperature rise at (X, Y) at time t is the time integral of the instantaneous
// point source on an insulated half-space, 2 / (rho c (4 pi kappa tau)^(3/2)) exp(-r^2 / (4 kappa tau)),
// integrated over the cell; with omega = sqrt(tau) it reduces to one integral
//
//   G(X, Y, t) = sqrt(kappa) / (2 K sqrt(pi)) int_0^sqrt(t) E_x(omega) E_y(omega) d omega,
//   E_x = erf((X + dx/2 - V omega^2) / (2 sqrt(kappa) omega)) - erf((X - dx/2 - V omega^2) / (2 sqrt(kappa) omega)),
//   E_y = erf((Y + dy/2) / (2 sqrt(kappa) omega))             - erf((Y - dy/2) / (2 sqrt(kappa) omega)).
//
// Heat released tau ago has since been carried a distance V tau downstream (+x for V > 0).
// Steady state is t -> infinity. A source switched off at t_off < t (contact lost, Paper A
// Fig. 8) released heat only during [0, t_off], i.e. of ages tau in [t - t_off, t]: by
// superposition G_off(t) = G(t) - G(t - t_off), integrated directly over
// omega in [sqrt(t - t_off), sqrt(t)] (no cancellation of two large values). In periodic directions the images of all
// periods are summed (direct sum for short times, Poisson sum for long ones).
//
// The kernel of a whole grid is separable at each quadrature node omega_k:
//   G(di, dj) = sum_k w_k E_x(di dx, omega_k) E_y(dj dy, omega_k),
// so the table of all offsets is one matrix product. The quadrature is a composite 15-point
// Gauss-Kronrod rule whose panels are bisected, globally for all offsets, until the
// Kronrod-minus-Gauss estimate of the error is below the tolerance (see KernelQuadrature).
#include <cstddef>
#include <limits>
#include <list>
#include <memory>
#include <mutex>
#include <vector>

#include "tribosim/grid.hpp"

namespace tribosim::numerics {

// The heated half-space: its thermal properties, its speed in the contact frame, how long ago
// the source was switched on and when it was switched off.
struct HeatedBody {
    double speed = 0.0;         // m/s, velocity of the body surface along x in the contact frame
    double conductivity = 0.0;  // W/(m K)
    double diffusivity = 0.0;   // m^2/s, K / (rho c)
    double heating_time = std::numeric_limits<double>::infinity();  // s since switch-on; infinity: steady state
    // s after switch-on at which the source stops (infinity: never); the temperature is observed
    // at heating_time, so a source with switch_off_time < heating_time is cooling
    double switch_off_time = std::numeric_limits<double>::infinity();

    bool steady() const { return heating_time == std::numeric_limits<double>::infinity(); }
    bool switched_off() const { return switch_off_time < heating_time; }
    // age of the youngest heat, t - t_off (0 while the source is on)
    double cooling_time() const { return switched_off() ? heating_time - switch_off_time : 0.0; }
    // the same body while it is heated, observed at the moment the source stops
    HeatedBody at_switch_off() const {
        HeatedBody on = *this;
        if (switched_off()) on.heating_time = switch_off_time;
        on.switch_off_time = std::numeric_limits<double>::infinity();
        return on;
    }
    bool operator==(const HeatedBody& other) const = default;
};

struct KernelQuadrature {
    // Stop bisecting panels when the summed error estimate, relative both to the self
    // coefficient (largest error of one coefficient) and to the sum of all coefficients
    // (error of the temperature of a uniformly heated grid), is below this.
    double tolerance = 1e-8;
    int max_panels = 20000;
    bool operator==(const KernelQuadrature& other) const = default;
};

// Why a body/grid combination has no finite temperature (empty when it has one): a steady
// state needs the heat to escape, which fails for a stationary body that is periodic in y and
// for any body periodic in x.
const char* steady_state_problem(const Grid& grid, const HeatedBody& body);

// Influence coefficients of one body on one grid: the surface temperature rise (K) at cell
// (i, j) per unit flux (W/m^2) on cell (i - di, j - dj). Offsets cover -(n-1) .. n-1 in
// non-periodic directions and -(n/2) .. (n-1)/2 (images summed) in periodic ones, the ranges
// Convolution samples.
class MovingHeatSourceKernel {
public:
    // Throws std::invalid_argument for non-positive properties or a steady state that does
    // not exist (steady_state_problem).
    MovingHeatSourceKernel(const Grid& grid, const HeatedBody& body, const KernelQuadrature& quadrature = {});

    // The kernel from the run's shared tables (numerics/shared_tables.hpp), built and stored
    // there when it is not: for kernels that many evaluations of a sweep need alike (a fixed
    // heating time and speed). Equal to the constructor's kernel.
    static std::shared_ptr<const MovingHeatSourceKernel> shared(const Grid& grid, const HeatedBody& body,
                                                                const KernelQuadrature& quadrature = {});

    double coefficient(int di, int dj) const;
    double self_coefficient() const { return coefficient(0, 0); }
    const Grid& grid() const { return grid_; }
    const HeatedBody& body() const { return body_; }
    const KernelQuadrature& quadrature() const { return quadrature_; }

    // Kronrod-minus-Gauss estimates, summed over panels: max over offsets of |error| divided by
    // the self coefficient, and sum over offsets of |error| divided by the sum of coefficients.
    double max_error_estimate() const { return max_error_estimate_; }
    double sum_error_estimate() const { return sum_error_estimate_; }
    bool reached_tolerance() const { return reached_tolerance_; }
    int panels() const { return panels_; }
    int nodes() const { return 15 * panels_; }
    double build_seconds() const { return build_seconds_; }

private:
    MovingHeatSourceKernel() = default;  // filled by shared()
    Grid grid_;
    HeatedBody body_;
    KernelQuadrature quadrature_;
    int first_x_ = 0;        // smallest x offset stored
    int count_x_ = 0;        // x offsets stored
    int count_y_ = 0;        // |y| offsets stored (the kernel is even in y)
    Eigen::MatrixXd table_;  // (x offset - first_x, |y offset|)
    double max_error_estimate_ = 0.0;
    double sum_error_estimate_ = 0.0;
    bool reached_tolerance_ = false;
    int panels_ = 0;
    double build_seconds_ = 0.0;
};

// Surface temperature rise (K) at (x, y) per unit flux (W/m^2) on the rectangle
// [-half_x, half_x] x [-half_y, half_y] of a non-periodic half-space, by adaptive Gauss-Kronrod
// quadrature of the same omega integral to a relative tolerance. `error` receives the estimate.
// A switched-off body gives the cooling rise G(t) - G(t - t_off).
double rectangle_surface_temperature(double x, double y, double half_x, double half_y, const HeatedBody& body,
                                     double tolerance = 1e-10, double* error = nullptr);

// Surface temperature rise (K) at (x, y) of equal uniform rectangles [-half_x, half_x] x
// [-half_y, half_y] centred at (centres_x[a], centres_y[b]) with fluxes weights(a, b) (W/m^2),
// sum_ab w_ab G(x - cx_a, y - cy_b), in ONE adaptive quadrature of the summed integrand to a
// relative tolerance: the erf factors E_x, E_y of each node are computed once per column and
// row (na + nb of them instead of 2 na nb), and the panels are shared. Equals the sum of
// rectangle_surface_temperature calls within the tolerance. `error` receives the estimate.
double rectangle_grid_surface_temperature(double x, double y, double half_x, double half_y,
                                          const Eigen::VectorXd& centres_x, const Eigen::VectorXd& centres_y,
                                          const Eigen::MatrixXd& weights, const HeatedBody& body,
                                          double tolerance = 1e-10, double* error = nullptr);

// Surface temperature rise (K) at (x, y) != 0 per unit heat (W) of a point source at the origin
// of a half-space moving with V along x, heated since heating_time t (Carslaw & Jaeger 1959,
// sec. 10.7, doubled for the insulated surface):
//   T = e^(V x / 2 kappa) / (4 pi K r) [e^(-V r / 2 kappa) erfc((r - V t) / 2 sqrt(kappa t))
//                                     + e^( V r / 2 kappa) erfc((r + V t) / 2 sqrt(kappa t))];
// steady: e^(-V (r - x) / 2 kappa) / (2 pi K r). Switched off: T(t) - T(t - t_off).
double point_source_surface_temperature(double x, double y, const HeatedBody& body);

// The rectangle of rectangle_surface_temperature (rise per unit flux) as points x points point
// sources at the Gauss-Legendre nodes of the rectangle (points 1..5): a far-field form for a
// target well outside the rectangle, its error falling like (size / distance)^(2 points); the
// difference between two orders estimates it.
double rectangle_surface_temperature_far(double x, double y, double half_x, double half_y, const HeatedBody& body,
                                         int points);

// erf(a) - erf(b) without cancellation when a and b are both far from 0 on the same side.
double erf_difference(double a, double b);

// Kernels of recent (grid, body, quadrature) combinations; an increment loop at fixed speed
// builds each once. Thread-safe; least recently used entries are dropped beyond `capacity`.
class KernelCache {
public:
    explicit KernelCache(std::size_t capacity = 16) : capacity_(capacity) {}
    std::shared_ptr<const MovingHeatSourceKernel> get(const Grid& grid, const HeatedBody& body,
                                                      const KernelQuadrature& quadrature);
    std::size_t builds() const { return builds_; }
    std::size_t hits() const { return hits_; }
    std::size_t size() const { return entries_.size(); }
    void clear();

private:
    std::size_t capacity_;
    std::list<std::shared_ptr<const MovingHeatSourceKernel>> entries_;  // most recent first
    std::size_t builds_ = 0;
    std::size_t hits_ = 0;
    std::mutex mutex_;
};

}  // namespace tribosim::numerics
