#include "tribosim/numerics/moving_heat_source.hpp"

#include <Eigen/Dense>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <queue>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "tribosim/numerics/shared_tables.hpp"

namespace tribosim::numerics {
namespace {

// 15-point Kronrod nodes on [-1, 1] with the embedded 7-point Gauss rule (QUADPACK qk15).
constexpr double kKronrodNodes[8] = {0.991455371120812639206854697526329, 0.949107912342758524526189684047851,
                                     0.864864423359769072789712788640926, 0.741531185599394439863864773280788,
                                     0.586087235467691130294144845693013, 0.405845151377397166906606412076961,
                                     0.207784955007898467600689403773245, 0.0};
constexpr double kKronrodWeights[8] = {0.022935322010529224963732008058970, 0.063092092629978553290700663189204,
                                       0.104790010322250183839876322541518, 0.140653259715525918745189590510238,
                                       0.169004726639267902826583426598550, 0.190350578064785409913256402421014,
                                       0.204432940075298892414161999234649, 0.209482141084727828012999174891714};
constexpr double kGaussWeights[4] = {0.129484966168869693270611432679082, 0.279705391489276667901467771423780,
                                     0.381830050505118944950369775488975, 0.417959183673469387755102040816327};
constexpr int kNodes = 15;

// The 15 nodes of [-1, 1] in a fixed order with their Kronrod and Gauss weights (Gauss weight
// zero at the Kronrod-only nodes).
struct ReferenceRule {
    double node[kNodes];
    double kronrod[kNodes];
    double gauss[kNodes];
    ReferenceRule() {
        int k = 0;
        for (int j = 0; j < 7; ++j) {
            const double gauss_weight = (j % 2 == 1) ? kGaussWeights[j / 2] : 0.0;
            for (double sign : {-1.0, 1.0}) {
                node[k] = sign * kKronrodNodes[j];
                kronrod[k] = kKronrodWeights[j];
                gauss[k] = gauss_weight;
                ++k;
            }
        }
        node[k] = 0.0;
        kronrod[k] = kKronrodWeights[7];
        gauss[k] = kGaussWeights[3];
    }
};
const ReferenceRule& rule() {
    static const ReferenceRule instance;
    return instance;
}

// The integration variable is u = 2 sqrt(kappa) omega / h (h a cell length), so that
//   G = h / (4 K sqrt(pi)) int_0^U E_x E_y du,   U = 2 sqrt(kappa t) / h,
// and every erf argument is (xi +- half) / u - drift u with xi = X / h, half = dx / (2 h),
// drift = V h / (4 kappa). The u axis is split into a linear part [0, min(U, 1)] and, beyond 1,
// a reciprocal part in s = 1 / u in [1 / U, 1], where the integrand of a stationary body
// becomes smooth and finite (it decays like 1 / u^2).
struct Span {
    double a, b;  // in u (linear) or s = 1 / u (reciprocal)
    bool reciprocal;
};

// Node values u_k and the Jacobian factors du = jacobian_k ds of a span.
void span_nodes(const Span& span, double* u, double* jacobian) {
    const ReferenceRule& r = rule();
    const double centre = 0.5 * (span.a + span.b), half_width = 0.5 * (span.b - span.a);
    for (int k = 0; k < kNodes; ++k) {
        const double s = centre + half_width * r.node[k];
        if (span.reciprocal) {
            u[k] = 1.0 / s;
            jacobian[k] = half_width / (s * s);
        } else {
            u[k] = s;
            jacobian[k] = half_width;
        }
    }
}

// One direction of the grid in units of h.
struct Direction {
    double half = 0.5;   // half cell width / h
    double drift = 0.0;  // V h / (4 kappa) along x, 0 along y
    bool periodic = false;
    double period = 0.0;  // n d / h
};

// erf difference of one cell seen from offset xi at u, with the images of all periods.
double cell_edge_difference(double xi, double u, const Direction& d) {
    const double centre = xi - d.drift * u * u;  // source centre carried downstream
    if (!d.periodic) return erf_difference((centre + d.half) / u, (centre - d.half) / u);
    const double period = d.period;
    if (u < 0.5 * period) {
        // images within 9 u (erfc(9) ~ 4e-37) of the target contribute
        const long long first = static_cast<long long>(std::ceil((-centre - d.half - 9.0 * u) / period));
        const long long last = static_cast<long long>(std::floor((-centre + d.half + 9.0 * u) / period));
        double sum = 0.0;
        for (long long m = first; m <= last; ++m) {
            const double c = centre + static_cast<double>(m) * period;
            sum += erf_difference((c + d.half) / u, (c - d.half) / u);
        }
        return sum;
    }
    // Poisson summation: the Fourier series of the periodised cell-times-Gaussian,
    // (4 half / L) [1 + 2 sum_n exp(-(pi n u / L)^2) sinc(2 pi n half / L) cos(2 pi n centre / L)].
    constexpr double pi = std::numbers::pi;
    double series = 1.0;
    for (int n = 1;; ++n) {
        const double damping = std::exp(-std::pow(pi * n * u / period, 2));
        if (damping < 1e-18) break;
        const double z = 2.0 * pi * n * d.half / period;
        series += 2.0 * damping * (std::sin(z) / z) * std::cos(2.0 * pi * n * centre / period);
    }
    return 4.0 * d.half / period * series;
}

// One edge t of a cell at u, kept as erf(t) near 0 and as erfc(|t|) in the tails, so that the
// difference of two edges has the accuracy of erf_difference.
struct Edge {
    double t, value;
    bool near_zero;
};
Edge edge_at(double t) {
    if (std::abs(t) < 0.5) return {t, std::erf(t), true};
    return {t, std::erfc(std::abs(t)), false};
}
// erf(upper) - erf(lower)
double edge_difference(const Edge& upper, const Edge& lower) {
    if (upper.near_zero && lower.near_zero) return upper.value - lower.value;
    if (!upper.near_zero && !lower.near_zero && (upper.t > 0.0) == (lower.t > 0.0))
        return upper.t > 0.0 ? lower.value - upper.value : upper.value - lower.value;
    const auto erf_of = [](const Edge& e) { return e.near_zero ? e.value : std::copysign(1.0 - e.value, e.t); };
    return erf_of(upper) - erf_of(lower);
}

// Whether the offsets xi[0..n) of a non-periodic direction belong to adjacent cells, stepping by
// +-2 half (to 1e-12 of the cell): their cells share edges.
bool adjacent_cells(const double* xi, Eigen::Index n, const Direction& d) {
    if (d.periodic || n < 2) return false;
    const double step = xi[1] - xi[0];
    if (!(std::abs(std::abs(step) - 2.0 * d.half) <= 1e-12 * d.half)) return false;
    for (Eigen::Index k = 1; k + 1 < n; ++k)
        if (!(std::abs(xi[k + 1] - xi[k] - step) <= 1e-12 * d.half)) return false;
    return true;
}

// cell_edge_difference of adjacent cells (adjacent_cells), out[k] for xi[k]: n + 1 edges of one
// erf or erfc each instead of two per cell. edges: work space of n + 1.
void adjacent_cell_differences(const double* xi, Eigen::Index n, double u, const Direction& d, Edge* edges,
                               double* out) {
    const double carried = d.drift * u * u;
    const bool ascending = xi[1] > xi[0];
    // ascending: the lower edge of cell 0, then the upper edge of each cell; descending: the upper
    // edge of cell 0, then the lower edge of each cell
    edges[0] = edge_at((xi[0] - carried + (ascending ? -d.half : d.half)) / u);
    for (Eigen::Index k = 0; k < n; ++k) edges[k + 1] = edge_at((xi[k] - carried + (ascending ? d.half : -d.half)) / u);
    for (Eigen::Index k = 0; k < n; ++k)
        out[k] = ascending ? edge_difference(edges[k + 1], edges[k]) : edge_difference(edges[k], edges[k + 1]);
}

// Initial spans of [u_begin, u_end] (u_begin > 0 for a switched-off source): 8 equal ones on
// the linear part [u_begin, min(u_end, 1)], then geometric ones in s = 1/u down to the scale of
// the farthest offset, then the rest down to 1 / u_end.
std::vector<Span> initial_spans(double u_begin, double u_end, double farthest) {
    std::vector<Span> spans;
    const double linear_end = std::min(u_end, 1.0);
    if (u_begin < linear_end)
        for (int k = 0; k < 8; ++k)
            spans.push_back(
                {u_begin + (linear_end - u_begin) * k / 8.0, u_begin + (linear_end - u_begin) * (k + 1) / 8.0, false});
    if (u_end > 1.0) {
        const double s_end = std::isinf(u_end) ? 0.0 : 1.0 / u_end;
        const double s_top = u_begin > 1.0 ? 1.0 / u_begin : 1.0;
        const double s_geometric = std::max(s_end, std::min(s_top, 1.0 / (8.0 * std::max(farthest, 1.0))));
        double s = s_top;
        while (s * 0.5 > s_geometric) {
            spans.push_back({s * 0.5, s, true});
            s *= 0.5;
        }
        if (s > s_geometric) spans.push_back({s_geometric, s, true});
        if (s_geometric > s_end) spans.push_back({s_end, s_geometric, true});
    }
    return spans;
}

// The u range of a body, u = 2 sqrt(kappa tau) / h over the ages tau of the heat still present.
std::pair<double, double> u_range(const HeatedBody& body, double h) {
    const double u_end = body.steady() ? std::numeric_limits<double>::infinity()
                                       : 2.0 * std::sqrt(body.diffusivity * body.heating_time) / h;
    const double u_begin = 2.0 * std::sqrt(body.diffusivity * body.cooling_time()) / h;
    return {u_begin, u_end};
}

// One panel of the u axis: the edge factors at its 15 nodes for every stored offset, and the
// sums the adaptive refinement compares.
struct Panel {
    Span span;
    Eigen::MatrixXd edge_x;  // E_x at (offset, node)
    Eigen::MatrixXd edge_y;  // E_y at (|offset|, node)
    Eigen::VectorXd weight;  // Kronrod weight x Jacobian x scale
    double sum = 0.0;        // sum over all offsets of this panel's contribution
    double self = 0.0;       // its contribution to the self coefficient
    double error_max = 0.0;  // max over offsets of |Kronrod - Gauss|
    double error_sum = 0.0;  // sum over offsets of |Kronrod - Gauss|
    bool splittable = true;
};

// What the panels of one kernel share: the offsets in units of h, the two directions, how often
// each |y offset| occurs, the self offset and the scale h / (4 K sqrt(pi)).
struct PanelSampler {
    const Eigen::VectorXd& xi;
    const Eigen::VectorXd& eta;
    const Eigen::VectorXd& multiplicity;
    Direction along_x, along_y;
    int self_x;
    double scale;
    Eigen::MatrixXd difference;  // work space: Kronrod minus Gauss at every offset
    std::vector<Edge> edges;     // work space of adjacent_cell_differences

    Panel evaluate(const Span& span) {
        const ReferenceRule& r = rule();
        const int count_x = static_cast<int>(xi.size()), count_y = static_cast<int>(eta.size());
        Panel panel;
        panel.span = span;
        double u[kNodes], jacobian[kNodes];
        span_nodes(span, u, jacobian);
        panel.edge_x.resize(count_x, kNodes);
        panel.edge_y.resize(count_y, kNodes);
        panel.weight.resize(kNodes);
        Eigen::VectorXd error_weight(kNodes);
        const bool shared_x = adjacent_cells(xi.data(), count_x, along_x);
        const bool shared_y = adjacent_cells(eta.data(), count_y, along_y);
        edges.resize(static_cast<std::size_t>(std::max(count_x, count_y) + 1));
        for (int k = 0; k < kNodes; ++k) {
            if (shared_x)
                adjacent_cell_differences(xi.data(), count_x, u[k], along_x, edges.data(), &panel.edge_x(0, k));
            else
                for (int i = 0; i < count_x; ++i) panel.edge_x(i, k) = cell_edge_difference(xi[i], u[k], along_x);
            if (shared_y)
                adjacent_cell_differences(eta.data(), count_y, u[k], along_y, edges.data(), &panel.edge_y(0, k));
            else
                for (int j = 0; j < count_y; ++j) panel.edge_y(j, k) = cell_edge_difference(eta[j], u[k], along_y);
            panel.weight[k] = r.kronrod[k] * jacobian[k] * scale;
            error_weight[k] = (r.kronrod[k] - r.gauss[k]) * jacobian[k] * scale;
        }
        const Eigen::VectorXd column_sum_x = panel.edge_x.colwise().sum().transpose();
        const Eigen::VectorXd column_sum_y = (panel.edge_y.transpose() * multiplicity);
        panel.sum = (panel.weight.array() * column_sum_x.array() * column_sum_y.array()).sum();
        panel.self = (panel.weight.array() * panel.edge_x.row(self_x).transpose().array() *
                      panel.edge_y.row(0).transpose().array())
                         .sum();
        difference.noalias() = (panel.edge_x * error_weight.asDiagonal()) * panel.edge_y.transpose();
        panel.error_max = difference.cwiseAbs().maxCoeff();
        panel.error_sum = (difference.cwiseAbs() * multiplicity).sum();
        panel.splittable = (span.b - span.a) > 1e-13 * std::max(1.0, std::abs(span.b));
        return panel;
    }
};

struct Refinement {
    double max_error_estimate = 0.0;  // of the largest coefficient, relative to the self one
    double sum_error_estimate = 0.0;  // of the sum, relative to it
    bool reached_tolerance = false;
};

// Adaptive refinement: halve the panel with the largest error estimate until both estimates
// meet the tolerance, the panel limit is reached or no panel can be split (rounding).
Refinement refine(std::vector<Panel>& panels, PanelSampler& sampler, const KernelQuadrature& quadrature) {
    Refinement refinement;
    for (;;) {
        double total_sum = 0.0, total_self = 0.0, error_max = 0.0, error_sum = 0.0;
        for (const Panel& p : panels) {
            total_sum += p.sum;
            total_self += p.self;
            error_max += p.error_max;
            error_sum += p.error_sum;
        }
        refinement.max_error_estimate = error_max / total_self;
        refinement.sum_error_estimate = error_sum / total_sum;
        if (std::max(refinement.max_error_estimate, refinement.sum_error_estimate) <= quadrature.tolerance) {
            refinement.reached_tolerance = true;
            return refinement;
        }
        if (static_cast<int>(panels.size()) >= quadrature.max_panels) return refinement;
        int worst = -1;
        double worst_error = -1.0;
        for (int p = 0; p < static_cast<int>(panels.size()); ++p) {
            if (!panels[p].splittable) continue;
            const double e = std::max(panels[p].error_max / total_self, panels[p].error_sum / total_sum);
            if (e > worst_error) {
                worst_error = e;
                worst = p;
            }
        }
        if (worst < 0) return refinement;  // rounding limit: no panel can be split further
        const Span span = panels[worst].span;
        const double middle = 0.5 * (span.a + span.b);
        panels[worst] = sampler.evaluate({span.a, middle, span.reciprocal});
        panels.push_back(sampler.evaluate({middle, span.b, span.reciprocal}));
    }
}

// The table: sum over panels of edge_x diag(weight) edge_y^T, in blocks of panels so that the
// products run at matrix-multiply speed.
Eigen::MatrixXd assemble_table(const std::vector<Panel>& panels, int count_x, int count_y) {
    Eigen::MatrixXd table = Eigen::MatrixXd::Zero(count_x, count_y);
    constexpr int block = 32;
    for (std::size_t first = 0; first < panels.size(); first += block) {
        const int count = static_cast<int>(std::min<std::size_t>(block, panels.size() - first));
        Eigen::MatrixXd weighted_x(count_x, kNodes * count), stacked_y(count_y, kNodes * count);
        for (int p = 0; p < count; ++p) {
            const Panel& panel = panels[first + p];
            weighted_x.middleCols(kNodes * p, kNodes) = panel.edge_x * panel.weight.asDiagonal();
            stacked_y.middleCols(kNodes * p, kNodes) = panel.edge_y;
        }
        table.noalias() += weighted_x * stacked_y.transpose();
    }
    return table;
}

void check_body(const HeatedBody& body) {
    if (!(body.conductivity > 0.0) || !std::isfinite(body.conductivity))
        throw std::invalid_argument("moving heat source: conductivity must be positive");
    if (!(body.diffusivity > 0.0) || !std::isfinite(body.diffusivity))
        throw std::invalid_argument("moving heat source: diffusivity must be positive");
    if (!(body.heating_time > 0.0)) throw std::invalid_argument("moving heat source: heating time must be positive");
    if (!(body.switch_off_time > 0.0))
        throw std::invalid_argument("moving heat source: switch-off time must be positive");
    if (body.steady() && body.switched_off())
        throw std::invalid_argument(
            "moving heat source: a source switched off has no steady state (it cools to the bulk temperature); "
            "give a finite heating time");
    if (!std::isfinite(body.speed)) throw std::invalid_argument("moving heat source: speed must be finite");
}

double elapsed_since(std::chrono::steady_clock::time_point start) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace

double erf_difference(double a, double b) {
    if (a >= 0.0 && b >= 0.0) return std::erfc(b) - std::erfc(a);
    if (a <= 0.0 && b <= 0.0) return std::erfc(-a) - std::erfc(-b);
    return std::erf(a) - std::erf(b);
}

const char* steady_state_problem(const Grid& grid, const HeatedBody& body) {
    if (!body.steady()) return "";
    if (grid.periodic_x())
        return "no steady state on a grid periodic in x (the mean flux heats the body without bound); "
               "give a finite heating time";
    if (grid.periodic_y() && body.speed == 0.0)
        return "no steady state for a stationary body on a grid periodic in y (the temperature of a "
               "stationary line source grows without bound); give a finite heating time";
    return "";
}

MovingHeatSourceKernel::MovingHeatSourceKernel(const Grid& grid, const HeatedBody& body,
                                               const KernelQuadrature& quadrature)
    : grid_(grid),
      body_(body),
      quadrature_(quadrature) {
    const auto start = std::chrono::steady_clock::now();
    check_body(body);
    if (grid.nx < 1 || grid.ny < 1 || !(grid.dx > 0.0) || !(grid.dy > 0.0))
        throw std::invalid_argument("moving heat source: empty grid");
    if (const std::string problem = steady_state_problem(grid, body); !problem.empty())
        throw std::invalid_argument("moving heat source: " + problem);
    if (!(quadrature.tolerance > 0.0) || quadrature.max_panels < 1)
        throw std::invalid_argument("moving heat source: quadrature tolerance and panel limit must be positive");

    const double h = std::max(grid.dx, grid.dy);
    Direction along_x{0.5 * grid.dx / h, body.speed * h / (4.0 * body.diffusivity), grid.periodic_x(),
                      grid.nx * grid.dx / h};
    Direction along_y{0.5 * grid.dy / h, 0.0, grid.periodic_y(), grid.ny * grid.dy / h};

    // Offsets stored: the ranges Convolution samples; y only from 0 up (the kernel is even in y).
    first_x_ = grid.periodic_x() ? -(grid.nx / 2) : -(grid.nx - 1);
    count_x_ = grid.periodic_x() ? grid.nx : 2 * grid.nx - 1;
    count_y_ = grid.periodic_y() ? grid.ny / 2 + 1 : grid.ny;
    Eigen::VectorXd xi(count_x_), eta(count_y_), multiplicity(count_y_);
    for (int i = 0; i < count_x_; ++i) xi[i] = (first_x_ + i) * grid.dx / h;
    for (int j = 0; j < count_y_; ++j) {
        eta[j] = j * grid.dy / h;
        // how often |dj| = j occurs among the offsets of the full kernel
        const bool unpaired = j == 0 || (grid.periodic_y() && grid.ny % 2 == 0 && j == grid.ny / 2);
        multiplicity[j] = unpaired ? 1.0 : 2.0;
    }
    const int self_x = -first_x_;
    const auto [u_begin, u_end] = u_range(body, h);
    const double farthest = std::max(xi.cwiseAbs().maxCoeff(), eta.maxCoeff());
    const double scale = h / (4.0 * body.conductivity * std::sqrt(std::numbers::pi));

    PanelSampler sampler{
        xi, eta, multiplicity, along_x, along_y, self_x, scale, Eigen::MatrixXd(count_x_, count_y_), {}};
    std::vector<Panel> panels;
    for (const Span& span : initial_spans(u_begin, u_end, farthest)) panels.push_back(sampler.evaluate(span));
    const Refinement refinement = refine(panels, sampler, quadrature);
    max_error_estimate_ = refinement.max_error_estimate;
    sum_error_estimate_ = refinement.sum_error_estimate;
    reached_tolerance_ = refinement.reached_tolerance;
    panels_ = static_cast<int>(panels.size());
    table_ = assemble_table(panels, count_x_, count_y_);
    build_seconds_ = elapsed_since(start);
}

std::shared_ptr<const MovingHeatSourceKernel> MovingHeatSourceKernel::shared(const Grid& grid, const HeatedBody& body,
                                                                           const KernelQuadrature& quadrature) {
    char key[512];
    std::snprintf(key, sizeof key,
                  "moving heat source kernel: grid %d x %d, %.17g x %.17g m, boundary %d; body %.17g m/s, %.17g W/(m K), "
                  "%.17g m^2/s, on %.17g s, off %.17g s; quadrature %.17g, %d panels",
                  grid.nx, grid.ny, grid.dx, grid.dy, static_cast<int>(grid.boundary), body.speed, body.conductivity,
                  body.diffusivity, body.heating_time, body.switch_off_time, quadrature.tolerance,
                  quadrature.max_panels);
    constexpr std::size_t kHeader = 8;  // first_x, count_x, count_y, two estimates, reached, panels, seconds
    const SharedTable table = shared_table(key, [&] {
        const MovingHeatSourceKernel built(grid, body, quadrature);
        std::vector<double> values(kHeader + static_cast<std::size_t>(built.table_.size()));
        values[0] = built.first_x_;
        values[1] = built.count_x_;
        values[2] = built.count_y_;
        values[3] = built.max_error_estimate_;
        values[4] = built.sum_error_estimate_;
        values[5] = built.reached_tolerance_ ? 1.0 : 0.0;
        values[6] = built.panels_;
        values[7] = built.build_seconds_;
        std::copy(built.table_.data(), built.table_.data() + built.table_.size(), values.begin() + kHeader);
        return values;
    });
    const std::vector<double>& values = *table;
    std::shared_ptr<MovingHeatSourceKernel> kernel(new MovingHeatSourceKernel());
    kernel->grid_ = grid;
    kernel->body_ = body;
    kernel->quadrature_ = quadrature;
    kernel->first_x_ = static_cast<int>(values[0]);
    kernel->count_x_ = static_cast<int>(values[1]);
    kernel->count_y_ = static_cast<int>(values[2]);
    kernel->max_error_estimate_ = values[3];
    kernel->sum_error_estimate_ = values[4];
    kernel->reached_tolerance_ = values[5] != 0.0;
    kernel->panels_ = static_cast<int>(values[6]);
    kernel->build_seconds_ = values[7];
    kernel->table_ = Eigen::Map<const Eigen::MatrixXd>(values.data() + kHeader, kernel->count_x_, kernel->count_y_);
    return kernel;
}

double MovingHeatSourceKernel::coefficient(int di, int dj) const {
    if (grid_.periodic_x()) {
        di %= grid_.nx;
        if (di < 0) di += grid_.nx;
        if (di > (grid_.nx - 1) / 2) di -= grid_.nx;
    }
    if (grid_.periodic_y()) {
        dj %= grid_.ny;
        if (dj < 0) dj += grid_.ny;
        if (dj > grid_.ny / 2) dj = grid_.ny - dj;
    }
    dj = std::abs(dj);
    const int row = di - first_x_;
    if (row < 0 || row >= count_x_ || dj >= count_y_)
        throw std::out_of_range("moving heat source: offset (" + std::to_string(di) + ", " + std::to_string(dj) +
                                ") outside the kernel");
    return table_(row, dj);
}

double rectangle_surface_temperature(double x, double y, double half_x, double half_y, const HeatedBody& body,
                                     double tolerance, double* error) {
    check_body(body);
    if (!(half_x > 0.0) || !(half_y > 0.0))
        throw std::invalid_argument("rectangle source: half widths must be positive");
    const double h = 2.0 * std::max(half_x, half_y);
    const Direction along_x{half_x / h, body.speed * h / (4.0 * body.diffusivity), false, 0.0};
    const Direction along_y{half_y / h, 0.0, false, 0.0};
    const double xi = x / h, eta = y / h;
    const double scale = h / (4.0 * body.conductivity * std::sqrt(std::numbers::pi));
    const auto [u_begin, u_end] = u_range(body, h);
    const ReferenceRule& r = rule();
    struct Piece {
        Span span;
        double value, error;
        bool operator<(const Piece& other) const { return error < other.error; }
    };
    auto evaluate = [&](const Span& span) {
        double u[kNodes], jacobian[kNodes];
        span_nodes(span, u, jacobian);
        double kronrod = 0.0, gauss = 0.0;
        for (int k = 0; k < kNodes; ++k) {
            const double f = cell_edge_difference(xi, u[k], along_x) * cell_edge_difference(eta, u[k], along_y) *
                             jacobian[k] * scale;
            kronrod += r.kronrod[k] * f;
            gauss += r.gauss[k] * f;
        }
        return Piece{span, kronrod, std::abs(kronrod - gauss)};
    };
    std::priority_queue<Piece> pieces;
    double value = 0.0, total_error = 0.0;
    for (const Span& span : initial_spans(u_begin, u_end, std::max(std::abs(xi), std::abs(eta)))) {
        Piece piece = evaluate(span);
        value += piece.value;
        total_error += piece.error;
        pieces.push(piece);
    }
    for (int step = 0; step < 100000 && total_error > tolerance * std::abs(value); ++step) {
        Piece worst = pieces.top();
        const double middle = 0.5 * (worst.span.a + worst.span.b);
        if (!((worst.span.b - worst.span.a) > 1e-14 * std::max(1.0, std::abs(worst.span.b)))) break;
        pieces.pop();
        const Piece left = evaluate({worst.span.a, middle, worst.span.reciprocal});
        const Piece right = evaluate({middle, worst.span.b, worst.span.reciprocal});
        value += left.value + right.value - worst.value;
        total_error += left.error + right.error - worst.error;
        pieces.push(left);
        pieces.push(right);
    }
    // re-sum to shed the rounding of the running updates
    value = 0.0;
    total_error = 0.0;
    while (!pieces.empty()) {
        value += pieces.top().value;
        total_error += pieces.top().error;
        pieces.pop();
    }
    if (error != nullptr) *error = total_error;
    return value;
}

double rectangle_grid_surface_temperature(double x, double y, double half_x, double half_y,
                                          const Eigen::VectorXd& centres_x, const Eigen::VectorXd& centres_y,
                                          const Eigen::MatrixXd& weights, const HeatedBody& body, double tolerance,
                                          double* error) {
    check_body(body);
    if (!(half_x > 0.0) || !(half_y > 0.0))
        throw std::invalid_argument("rectangle grid source: half widths must be positive");
    if (centres_x.size() < 1 || centres_y.size() < 1 || weights.rows() != centres_x.size() ||
        weights.cols() != centres_y.size())
        throw std::invalid_argument("rectangle grid source: weights must be centres_x.size() x centres_y.size()");
    // u scaled by the whole set of rectangles: the summed integrand varies on that scale, so the
    // initial spans follow it (one rectangle at the origin: the scaling of rectangle_surface_temperature)
    const double h = 2.0 * std::max(half_x + centres_x.cwiseAbs().maxCoeff(), half_y + centres_y.cwiseAbs().maxCoeff());
    const Direction along_x{half_x / h, body.speed * h / (4.0 * body.diffusivity), false, 0.0};
    const Direction along_y{half_y / h, 0.0, false, 0.0};
    const Eigen::VectorXd xi = (x - centres_x.array()) / h, eta = (y - centres_y.array()) / h;
    const double scale = h / (4.0 * body.conductivity * std::sqrt(std::numbers::pi));
    const auto [u_begin, u_end] = u_range(body, h);
    const ReferenceRule& r = rule();
    struct Piece {
        Span span;
        double value, error;
        bool operator<(const Piece& other) const { return error < other.error; }
    };
    Eigen::VectorXd edge_x(xi.size()), edge_y(eta.size());  // work space, reused by every node
    // sub-rectangles side by side (a Hertz source's tensor grid) share their edges
    const bool shared_x = adjacent_cells(xi.data(), xi.size(), along_x);
    const bool shared_y = adjacent_cells(eta.data(), eta.size(), along_y);
    std::vector<Edge> edges(static_cast<std::size_t>(std::max(xi.size(), eta.size()) + 1));
    auto evaluate = [&](const Span& span) {
        double u[kNodes], jacobian[kNodes];
        span_nodes(span, u, jacobian);
        double kronrod = 0.0, gauss = 0.0;
        for (int k = 0; k < kNodes; ++k) {
            if (shared_x)
                adjacent_cell_differences(xi.data(), xi.size(), u[k], along_x, edges.data(), edge_x.data());
            else
                for (Eigen::Index a = 0; a < xi.size(); ++a) edge_x[a] = cell_edge_difference(xi[a], u[k], along_x);
            if (shared_y)
                adjacent_cell_differences(eta.data(), eta.size(), u[k], along_y, edges.data(), edge_y.data());
            else
                for (Eigen::Index b = 0; b < eta.size(); ++b) edge_y[b] = cell_edge_difference(eta[b], u[k], along_y);
            const double f = edge_x.dot(weights * edge_y) * jacobian[k] * scale;
            kronrod += r.kronrod[k] * f;
            gauss += r.gauss[k] * f;
        }
        return Piece{span, kronrod, std::abs(kronrod - gauss)};
    };
    std::priority_queue<Piece> pieces;
    double value = 0.0, total_error = 0.0;
    const double farthest = std::max(xi.cwiseAbs().maxCoeff(), eta.cwiseAbs().maxCoeff());
    for (const Span& span : initial_spans(u_begin, u_end, farthest)) {
        Piece piece = evaluate(span);
        value += piece.value;
        total_error += piece.error;
        pieces.push(piece);
    }
    for (int step = 0; step < 100000 && total_error > tolerance * std::abs(value); ++step) {
        Piece worst = pieces.top();
        const double middle = 0.5 * (worst.span.a + worst.span.b);
        if (!((worst.span.b - worst.span.a) > 1e-14 * std::max(1.0, std::abs(worst.span.b)))) break;
        pieces.pop();
        const Piece left = evaluate({worst.span.a, middle, worst.span.reciprocal});
        const Piece right = evaluate({middle, worst.span.b, worst.span.reciprocal});
        value += left.value + right.value - worst.value;
        total_error += left.error + right.error - worst.error;
        pieces.push(left);
        pieces.push(right);
    }
    value = 0.0;
    total_error = 0.0;
    while (!pieces.empty()) {
        value += pieces.top().value;
        total_error += pieces.top().error;
        pieces.pop();
    }
    if (error != nullptr) *error = total_error;
    return value;
}

namespace {
// e^shift erfc(b), finite where e^shift alone overflows (shift <= b^2 + O(b), as in the point source)
double scaled_erfc(double shift, double b) {
    if (b < 10.0) return std::exp(shift) * std::erfc(b);
    // erfc(b) = e^(-b^2) / (b sqrt(pi)) (1 - 1/(2b^2) + 3/(4b^4) - 15/(8b^6)), next term < 1e-7 at b >= 10
    const double inverse2 = 1.0 / (b * b);
    const double series = 1.0 - 0.5 * inverse2 + 0.75 * inverse2 * inverse2 - 1.875 * inverse2 * inverse2 * inverse2;
    return std::exp(shift - b * b) * series / (b * std::sqrt(std::numbers::pi));
}

// the point source heated for `time` (infinity: steady), per unit heat
double point_source_heated(double x, double r, double speed, double conductivity, double diffusivity, double time) {
    const double pe = speed * r / (2.0 * diffusivity), along = speed * x / (2.0 * diffusivity);
    const double prefactor = 1.0 / (4.0 * std::numbers::pi * conductivity * r);
    if (std::isinf(time)) return 2.0 * prefactor * std::exp(along - std::abs(pe));
    const double root = 2.0 * std::sqrt(diffusivity * time);
    if (speed == 0.0) return 2.0 * prefactor * std::erfc(r / root);  // the same two terms, without e^0
    return prefactor *
           (scaled_erfc(along - pe, (r - speed * time) / root) + scaled_erfc(along + pe, (r + speed * time) / root));
}
}  // namespace

double point_source_surface_temperature(double x, double y, const HeatedBody& body) {
    check_body(body);
    const double r = std::hypot(x, y);
    if (!(r > 0.0)) throw std::invalid_argument("point source: the target must not be the source point");
    const double on = point_source_heated(x, r, body.speed, body.conductivity, body.diffusivity, body.heating_time);
    if (!body.switched_off()) return on;
    return on - point_source_heated(x, r, body.speed, body.conductivity, body.diffusivity, body.cooling_time());
}

double rectangle_surface_temperature_far(double x, double y, double half_x, double half_y, const HeatedBody& body,
                                         int points) {
    // Gauss-Legendre nodes and weights on [-1, 1]
    static constexpr double nodes[5][5] = {{0.0},
                                           {0.5773502691896257645},
                                           {0.7745966692414833770, 0.0},
                                           {0.8611363115940525752, 0.3399810435848562648},
                                           {0.9061798459386639928, 0.5384693101056830910, 0.0}};
    static constexpr double weights[5][5] = {{2.0},
                                             {1.0},
                                             {0.5555555555555555556, 0.8888888888888888889},
                                             {0.3478548451374538574, 0.6521451548625461426},
                                             {0.2369268850561890875, 0.4786286704993664680, 0.5688888888888888889}};
    if (points < 1 || points > 5) throw std::invalid_argument("rectangle far field: 1 to 5 points per direction");
    if (!(half_x > 0.0) || !(half_y > 0.0))
        throw std::invalid_argument("rectangle far field: half widths must be positive");
    const int row = points - 1, pairs = points / 2;
    double sum = 0.0;
    // node k < pairs: +-node; k == pairs (odd points): the centre
    for (int a = 0; a < pairs + points % 2; ++a)
        for (int sign_a : {-1, 1}) {
            if (a == pairs && sign_a == 1) continue;
            const double xs = sign_a * nodes[row][a] * half_x;
            for (int b = 0; b < pairs + points % 2; ++b)
                for (int sign_b : {-1, 1}) {
                    if (b == pairs && sign_b == 1) continue;
                    const double ys = sign_b * nodes[row][b] * half_y;
                    sum += weights[row][a] * weights[row][b] * point_source_surface_temperature(x - xs, y - ys, body);
                }
        }
    return sum * half_x * half_y;  // the weights sum to 2 per direction: the area 4 half_x half_y per unit flux
}

std::shared_ptr<const MovingHeatSourceKernel> KernelCache::get(const Grid& grid, const HeatedBody& body,
                                                               const KernelQuadrature& quadrature) {
    std::lock_guard<std::mutex> lock(mutex_);
    for (auto it = entries_.begin(); it != entries_.end(); ++it) {
        const MovingHeatSourceKernel& kernel = **it;
        if (kernel.grid() == grid && kernel.body() == body && kernel.quadrature() == quadrature) {
            entries_.splice(entries_.begin(), entries_, it);
            ++hits_;
            return entries_.front();
        }
    }
    auto kernel = std::make_shared<const MovingHeatSourceKernel>(grid, body, quadrature);
    ++builds_;
    entries_.push_front(kernel);
    while (entries_.size() > std::max<std::size_t>(capacity_, 1)) entries_.pop_back();
    return kernel;
}

void KernelCache::clear() {
    std::lock_guard<std::mutex> lock(mutex_);
    entries_.clear();
}

}  // namespace tribosim::numerics
