// thermal.multiscale: the multi-scale surface temperature of Paper B (eqs 8-15),
//   Theta = Theta_bulk + Theta_macro + Theta_micro,self + Theta_micro,neighbours,
// on the summit tables of contact.asperity, with the Paper A kernels (numerics/flash_temperature,
// numerics/moving_heat_source). See README.md.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <memory>
#include <numbers>
#include <string>
#include <vector>

#include "tribosim/numerics/chebyshev.hpp"
#include "tribosim/numerics/flash_temperature.hpp"
#include "tribosim/numerics/moving_heat_source.hpp"
#include "tribosim/numerics/shared_tables.hpp"
#include "tribosim/sdk.hpp"

namespace {

using namespace tribosim;
using numerics::FlashBody;
using numerics::HeatedBody;

constexpr double kInfinity = std::numeric_limits<double>::infinity();
constexpr double kPi = std::numbers::pi;

struct HertzWorkspace {
    Eigen::VectorXd centres_x, centres_y;
    Eigen::MatrixXd weights;
};

// rise (K per W) at the centre of an elliptic Hertz source q ~ sqrt(1 - (x/a_x)^2 - (y/a_y)^2),
// as m x m uniform sub-rectangles of its bounding box weighted by the Hertz shape at their
// centres, summed in one shared quadrature (the sub-rectangles lie on a tensor grid)
double hertz_centre_rise(double semi_x, double semi_y, const HeatedBody& body, int m, double tolerance,
                         HertzWorkspace& work) {
    const int rows = (m + 1) / 2;                   // the kernel is even in y: mirror the lower half
    const double hx = semi_x / m, hy = semi_y / m;  // half-widths of a sub-rectangle
    work.centres_x.resize(m);
    work.centres_y.resize(rows);
    work.weights.resize(m, rows);
    for (int a = 0; a < m; ++a) work.centres_x[a] = -semi_x + (2 * a + 1) * hx;
    for (int b = 0; b < rows; ++b) work.centres_y[b] = -semi_y + (2 * b + 1) * hy;
    double weight_sum = 0.0;
    for (int a = 0; a < m; ++a)
        for (int b = 0; b < rows; ++b) {
            const double u = work.centres_x[a] / semi_x, v = work.centres_y[b] / semi_y;
            const double q = 1.0 - u * u - v * v;
            const double mirror = (m % 2 == 1 && b == m / 2) ? 1.0 : 2.0;
            work.weights(a, b) = q > 0.0 ? std::sqrt(q) * mirror : 0.0;
            weight_sum += work.weights(a, b);
        }
    const double rise = numerics::rectangle_grid_surface_temperature(0.0, 0.0, hx, hy, work.centres_x, work.centres_y,
                                                                     work.weights, body, tolerance);
    return rise / (weight_sum * 4.0 * hx * hy);  // the weights carry 1 W in all
}

// The self-heating table. For a body of conductivity K, diffusivity kappa and speed V = s U
// under a micro contact of semi-axes a_x, a_y heated for dt = 2 a_x / U, hertz_centre_rise is
// Phi(r, F) / (K a_x), r = a_y / a_x, F = kappa dt / a_x^2 (lengths in a_x, times in a_x^2 / kappa:
// a body of unit K and kappa, speed 2 s / F, heated for F, under semi-axes 1 and r). ln Phi is
// tabulated over ln r and ln F on fixed patches (three octaves of r by a decade of F), each a
// kRatioNodes x kFourierNodes Chebyshev interpolant of values computed on first use and kept in
// the run's shared tables (numerics/shared_tables.hpp), so that later evaluations of a sweep
// reuse them. A patch does not depend on which evaluation asked for it first.
constexpr int kRatioNodes = 10, kFourierNodes = 10;
constexpr double kTableRatioLow = 1.0 / 64.0, kTableRatioHigh = 64.0;  // r
constexpr double kTableFourierLow = 1e-4, kTableFourierHigh = 1e4;    // F
const double kRatioPatch = std::log(8.0), kFourierPatch = std::log(10.0);
const int kRatioPatches = static_cast<int>(std::lround(std::log(kTableRatioHigh / kTableRatioLow) / kRatioPatch));
const int kFourierPatches =
    static_cast<int>(std::lround(std::log(kTableFourierHigh / kTableFourierLow) / kFourierPatch));

// the patch (ratio_patch, fourier_patch) of the table of ln Phi for body speed ratio s
std::shared_ptr<const numerics::ChebyshevInterpolant2D> self_heating_patch(double speed_ratio, int subdivisions,
                                                                           double tolerance, int ratio_patch,
                                                                           int fourier_patch) {
    const double u0 = std::log(kTableRatioLow) + ratio_patch * kRatioPatch;
    const double v0 = std::log(kTableFourierLow) + fourier_patch * kFourierPatch;
    const double u1 = u0 + kRatioPatch, v1 = v0 + kFourierPatch;
    char key[256];
    std::snprintf(key, sizeof key,
                  "thermal.multiscale hertz centre rise: s %.17g, m %d, tolerance %.17g, patch %d %d of %d x %d "
                  "nodes",
                  speed_ratio, subdivisions, tolerance, ratio_patch, fourier_patch, kRatioNodes, kFourierNodes);
    const numerics::SharedTable table = numerics::shared_table(key, [&] {
        const Eigen::VectorXd log_ratio = numerics::ChebyshevInterpolant2D::nodes(u0, u1, kRatioNodes);
        const Eigen::VectorXd log_fourier = numerics::ChebyshevInterpolant2D::nodes(v0, v1, kFourierNodes);
        std::vector<double> values(static_cast<std::size_t>(kRatioNodes * kFourierNodes));
        HertzWorkspace work;
        for (int a = 0; a < kRatioNodes; ++a)
            for (int b = 0; b < kFourierNodes; ++b) {
                const double fourier = std::exp(log_fourier[b]);
                const HeatedBody body{
                    .speed = 2.0 * speed_ratio / fourier, .conductivity = 1.0, .diffusivity = 1.0, .heating_time = fourier};
                values[static_cast<std::size_t>(a + kRatioNodes * b)] =
                    std::log(hertz_centre_rise(1.0, std::exp(log_ratio[a]), body, subdivisions, tolerance, work));
            }
        return values;
    });
    const Eigen::Map<const Eigen::MatrixXd> values(table->data(), kRatioNodes, kFourierNodes);
    return std::make_shared<const numerics::ChebyshevInterpolant2D>(values, u0, u1, v0, v1);
}

class Multiscale : public ThermalModel {
public:
    static ParameterSchema schema() {
        return ParameterSchema()
            .number("friction", "1", "friction coefficient where no friction_coefficient field is produced", 0.1,
                    {0.0, kInfinity})
            .number("macro_heating_time", "s",
                    "time t since the macroscopic heat source was switched on; 0: steady state (needs every body "
                    "to have one on this grid)",
                    0.0, {0.0, kInfinity})
            .boolean("loop_time", "macro heating time = time since the start of the loop (an increments loop)", false)
            .integer("hertz_subdivisions", "sub-rectangles per axis of an elastic summit's Hertz heat source", 8,
                     {2, 64})
            .number("neighbour_cutoff", "m",
                    "neighbours farther than this along x or y are left out; 0: 6 sqrt(kappa dt) + |V| dt + 4 a of "
                    "the longest contact time",
                    0.0, {0.0, kInfinity})
            .number("neighbour_tolerance", "1",
                    "a neighbour whose point-source bound is below this fraction of the target's self-heating rise "
                    "is left out",
                    1e-5, {0.0, 1.0})
            .number("neighbour_far_tolerance", "1",
                    "a neighbour well outside its rectangle is summed as n x n Gauss point sources (closed form, n "
                    "= 2, 3 or 4) when they differ from (n-1) x (n-1) by less than this fraction of the target's "
                    "self-heating rise; 0: the adaptive quadrature for every neighbour",
                    1e-5, {0.0, 1.0})
            .number("critical_temperature", "K", "report the fraction of summits in contact above it; 0: not reported",
                    0.0, {0.0, kInfinity})
            .number("tolerance", "1", "relative residual of the macroscopic local partition", 1e-8, {0.0, 0.1, true})
            .number("quadrature_tolerance", "1", "relative error of the micro-contact heat-source integrals", 1e-6,
                    {0.0, 0.1, true})
            .boolean("self_heating_table", "the Hertz self-heating from the shared dimensionless table (false: one "
                     "quadrature per micro contact and body)", true)
            .boolean("share_kernels", "the line-contact row kernels of the macroscopic source are kept for the "
                     "later evaluations of a sweep (false: built in every evaluation)", true);
    }

    void configure(const Params& params, const Scene& scene) override {
        grid_ = scene.grid;
        friction_ = params.number("friction");
        macro_time_ = params.number("macro_heating_time");
        loop_time_ = params.boolean("loop_time");
        subdivisions_ = static_cast<int>(params.integer("hertz_subdivisions"));
        cutoff_ = params.number("neighbour_cutoff");
        critical_temperature_ = params.number("critical_temperature");
        quadrature_tolerance_ = params.number("quadrature_tolerance");
        neighbour_tolerance_ = params.number("neighbour_tolerance");
        far_tolerance_ = params.number("neighbour_far_tolerance");
        use_table_ = params.boolean("self_heating_table");
        share_kernels_ = params.boolean("share_kernels");
        options_.partition = numerics::HeatPartition::local;
        options_.krylov.tolerance = params.number("tolerance");
        if (loop_time_ && macro_time_ > 0.0)
            throw ParameterError("loop_time", "give either macro_heating_time or loop_time, not both");
        sliding_speed_ = std::abs(scene.sliding_speed());
        if (sliding_speed_ == 0.0)
            throw InputError("scene.bodies", "thermal.multiscale needs a sliding speed (the contact time 2 a_x / U)");
        for (int b = 0; b < 2; ++b) {
            const Body& body = scene.bodies[b];
            const Material& m = body.material;
            const std::string where = "scene.materials." + m.name;
            if (!(m.conductivity > 0.0))
                throw InputError(where + ".conductivity", "thermal.multiscale needs a conductivity");
            if (!(m.density > 0.0)) throw InputError(where + ".density", "thermal.multiscale needs a density");
            if (!(m.specific_heat > 0.0))
                throw InputError(where + ".specific_heat", "thermal.multiscale needs a specific heat");
            bodies_[b].heated = {.speed = body.speed,
                                 .conductivity = m.conductivity,
                                 .diffusivity = m.thermal_diffusivity(),
                                 .heating_time = macro_time_ > 0.0 ? macro_time_ : kInfinity};
            bodies_[b].bulk_temperature = body.bulk_temperature;
            speed_ratio_[b] = body.speed / sliding_speed_;
            patches_[b].assign(static_cast<std::size_t>(kRatioPatches * kFourierPatches), nullptr);
            names_[b] = body.name;
            if (!loop_time_ && macro_time_ == 0.0) {
                const std::string problem = numerics::steady_state_problem(grid_, bodies_[b].heated);
                if (!problem.empty())
                    throw ParameterError("macro_heating_time", "body '" + body.name + "': " + problem);
            }
        }
        solver_.reset();
        row_solver_.reset();
    }

    NodeIo io() const override {
        return {.reads = {"pressure", "macro_pressure", "summit.load", "summit.semi_axis_x", "summit.semi_axis_y",
                          "summit.plastic_fraction"},
                .optional_reads = {"friction_coefficient"},
                .writes = {"heat_flux", "temperature." + names_[0], "temperature." + names_[1], "partition_factor",
                           "summit.max_temperature"}};
    }

    void run(NodeContext& context) override {
        const Field* mu = context.has_field("friction_coefficient") ? &context.field("friction_coefficient") : nullptr;
        const auto friction_at = [&](Eigen::Index n) { return mu ? mu->data()[n] : friction_; };
        const Field& pressure = context.field("pressure");
        Field& heat = context.output("heat_flux");
        heat.resize(grid_.nx, grid_.ny);
        for (Eigen::Index n = 0; n < heat.size(); ++n)
            heat.data()[n] = friction_at(n) * pressure.data()[n] * sliding_speed_;

        // macroscopic part (eq. 15): the Hertz pressure with R_eq, local partition (Paper A). On a
        // line-contact grid a source uniform along y (the Hertz strip with a uniform friction
        // coefficient) has a temperature uniform along y: it is solved on one row of cells spanning
        // the period L_y (its periodic images summed by the kernel), a kernel ny times smaller to
        // build; otherwise on the whole grid.
        const Field& macro = context.field("macro_pressure");
        const auto macro_heat_at = [&](Eigen::Index n) { return friction_at(n) * macro.data()[n] * sliding_speed_; };
        bool uniform_along_y = grid_.boundary == Boundary::line_contact;
        for (int i = 0; i < grid_.nx && uniform_along_y; ++i) {
            const Eigen::Index first = static_cast<Eigen::Index>(i) * grid_.ny;
            for (int j = 1; j < grid_.ny && uniform_along_y; ++j)
                uniform_along_y = macro_heat_at(first + j) == macro_heat_at(first);
        }
        if (uniform_along_y) {
            row_heat_.resize(grid_.nx, 1);
            row_contact_.resize(grid_.nx, 1);
            for (int i = 0; i < grid_.nx; ++i) {
                const Eigen::Index first = static_cast<Eigen::Index>(i) * grid_.ny;
                row_heat_(i, 0) = macro_heat_at(first);
                row_contact_(i, 0) = macro.data()[first] > 0.0 ? 1.0 : 0.0;
            }
        } else {
            macro_heat_.resize(grid_.nx, grid_.ny);
            macro_contact_.resize(grid_.nx, grid_.ny);
            for (Eigen::Index n = 0; n < macro.size(); ++n) {
                macro_heat_.data()[n] = macro_heat_at(n);
                macro_contact_.data()[n] = macro.data()[n] > 0.0 ? 1.0 : 0.0;
            }
        }
        double heating_time = macro_time_ > 0.0 ? macro_time_ : kInfinity;
        if (loop_time_) {
            if (!(context.time() > 0.0))
                throw InputError("loop_time",
                                 "thermal.multiscale loop_time needs an increments loop (loop time > 0 s)");
            heating_time = context.time();
        }
        for (auto& body : bodies_) body.heated.heating_time = heating_time;
        Field& temperature1 = context.output("temperature." + names_[0]);
        Field& temperature2 = context.output("temperature." + names_[1]);
        Field& partition = context.output("partition_factor");
        const numerics::FlashResult result = solve_macro(uniform_along_y, temperature1, temperature2, partition);
        context.report_convergence(result.iterations, result.residual, result.converged);
        if (!result.converged)
            throw ConvergenceError("thermal.multiscale: the macroscopic local partition did not reach the tolerance",
                                   result.iterations, result.residual);
        const double macro_max = std::max(temperature1.maxCoeff(), temperature2.maxCoeff());

        collect_summits(context, friction_at, temperature1, temperature2, partition);
        table_rises_ = direct_rises_ = 0;
        heat_summits();
        heat_neighbours();

        // the summit temperatures at their centre cells
        Field& summit_temperature = context.output("summit.max_temperature");
        summit_temperature.setZero();
        double hottest = 0.0, sum = 0.0, micro_max = 0.0, neighbour_max = 0.0, peclet = 0.0, longest = 0.0;
        long above = 0;
        for (const MicroContact& c : contacts_) {
            const double t1 = c.base[0] + c.self[0] + c.neighbours[0];
            const double t2 = c.base[1] + c.self[1] + c.neighbours[1];
            temperature1(c.cell) = t1;
            temperature2(c.cell) = t2;
            partition(c.cell) = c.share1;
            const double t = std::max(t1, t2);
            summit_temperature(c.cell) = t;
            hottest = std::max(hottest, t);
            sum += t;
            if (critical_temperature_ > 0.0 && t > critical_temperature_) ++above;
            micro_max = std::max({micro_max, c.self[0] + c.neighbours[0], c.self[1] + c.neighbours[1]});
            neighbour_max = std::max({neighbour_max, c.neighbours[0], c.neighbours[1]});
            longest = std::max(longest, c.contact_time);
            for (const FlashBody& body : bodies_)
                peclet = std::max(peclet, std::abs(body.heated.speed) * c.semi_x / (2.0 * body.heated.diffusivity));
        }
        const double n = static_cast<double>(contacts_.size());
        context.set_scalar("max_temperature", std::max(macro_max, hottest));
        context.set_scalar("max_macro_temperature", macro_max);
        context.set_scalar("max_summit_temperature", hottest);
        context.set_scalar("mean_summit_temperature", n > 0 ? sum / n : 0.0);
        context.set_scalar("max_micro_rise", micro_max);
        context.set_scalar("max_neighbour_rise", neighbour_max);
        context.set_scalar("summits_heated", n);
        context.set_scalar("tabulated_self_heating", static_cast<double>(table_rises_));
        context.set_scalar("direct_self_heating", static_cast<double>(direct_rises_));
        context.set_scalar("max_contact_time", longest);
        context.set_scalar("micro_peclet", peclet);
        context.set_scalar("macro_heating_time", std::isinf(heating_time) ? 0.0 : heating_time);
        context.set_scalar("partition_to_body1", result.partition_to_body1);
        context.set_scalar("total_heat", heat.sum() * grid_.cell_area());
        if (critical_temperature_ > 0.0) context.set_scalar("summit_fraction_above", n > 0 ? above / n : 0.0);
    }

private:
    struct MicroContact {
        Eigen::Index cell = 0;
        int i = 0, j = 0;
        double heat = 0.0;  // W, mu F U
        double semi_x = 0.0, semi_y = 0.0;
        bool hertzian = true;       // Hertz heat source (plastic fraction <= 0.5), else uniform
        double contact_time = 0.0;  // s, 2 a_x / U
        double base[2] = {0, 0};    // K, bulk + macro less the macro heat of the last contact time
        double self[2] = {0, 0};    // K
        double neighbours[2] = {0, 0};
        double share1 = 0.5;  // micro partition: fraction of `heat` into body 1
        double skip_distance[2] = {kInfinity, kInfinity};  // m, beyond it this source is left out
    };

    template <class Friction>
    void collect_summits(NodeContext& context, const Friction& friction_at, const Field& temperature1,
                         const Field& temperature2, const Field& partition) {
        const Field& load = context.field("summit.load");
        const Field& semi_x = context.field("summit.semi_axis_x");
        const Field& semi_y = context.field("summit.semi_axis_y");
        const Field& plastic = context.field("summit.plastic_fraction");
        const Field& macro = context.field("macro_pressure");
        contacts_.clear();
        for (int i = 0; i < grid_.nx; ++i)
            for (int j = 0; j < grid_.ny; ++j) {
                const Eigen::Index cell = static_cast<Eigen::Index>(i) * grid_.ny + j;
                if (!(load(cell) > 0.0)) continue;
                if (!(semi_x(cell) > 0.0 && semi_y(cell) > 0.0))
                    throw InputError("summit.semi_axis_x", "a summit in contact has no contact ellipse");
                MicroContact c;
                c.cell = cell;
                c.i = i;
                c.j = j;
                c.heat = friction_at(cell) * load(cell) * sliding_speed_;  // eq. 8 integrated
                c.semi_x = semi_x(cell);
                c.semi_y = semi_y(cell);
                c.hertzian = plastic(cell) <= 0.5;  // Paper B l.1432
                c.contact_time = 2.0 * c.semi_x / sliding_speed_;
                // the macro source of the last contact time is the micro contact's (eq. 15): remove its
                // short-time rise, 2 q_b sqrt(kappa_b dt / pi) / K_b (a source wide compared with
                // sqrt(kappa dt) and |V| dt), q_b the macro flux into body b
                const double macro_flux = friction_at(cell) * macro(cell) * sliding_speed_;
                const double shares[2] = {partition(cell), 1.0 - partition(cell)};
                const double base[2] = {temperature1(cell), temperature2(cell)};
                for (int b = 0; b < 2; ++b) {
                    const HeatedBody& h = bodies_[b].heated;
                    c.base[b] = base[b] - 2.0 * shares[b] * macro_flux *
                                              std::sqrt(h.diffusivity * c.contact_time / kPi) / h.conductivity;
                }
                contacts_.push_back(c);
            }
    }

    // The macroscopic flash temperature, on one row (row_heat_, row_contact_) or on the whole grid
    // (macro_heat_, macro_contact_)
    numerics::FlashResult solve_macro(bool uniform_along_y, Field& temperature1, Field& temperature2,
                                      Field& partition) {
        if (!uniform_along_y) {
            if (!solver_) solver_ = std::make_unique<numerics::FlashTemperature>(grid_);
            return solver_->solve(bodies_[0], bodies_[1], macro_heat_, macro_contact_, options_, temperature1,
                                  temperature2, partition);
        }
        if (!row_solver_) {
            const Grid row{.nx = grid_.nx, .ny = 1, .dx = grid_.dx, .dy = grid_.length_y(), .boundary = grid_.boundary};
            row_solver_ = std::make_unique<numerics::FlashTemperature>(row);
        }
        // the row kernels of the macroscopic source: the same for every evaluation of a sweep at
        // this heating time and speed (the stationary body's at every speed), so shared by them
        if (share_kernels_)
            for (const FlashBody& body : bodies_)
                row_solver_->use_kernel(numerics::MovingHeatSourceKernel::shared(row_solver_->grid(), body.heated,
                                                                                 options_.quadrature));
        const numerics::FlashResult result = row_solver_->solve(bodies_[0], bodies_[1], row_heat_, row_contact_,
                                                                options_, row_t1_, row_t2_, row_partition_);
        temperature1 = row_t1_.col(0).replicate(1, grid_.ny);
        temperature2 = row_t2_.col(0).replicate(1, grid_.ny);
        partition = row_partition_.col(0).replicate(1, grid_.ny);
        return result;
    }

    // micro self-heating: the rise at the centre of each micro contact per unit heat (W) in each
    // body, heated for its contact time; the heat split so that both surfaces have the same
    // temperature there (the local continuity of eqs 12-14 at the micro contact's centre)
    void heat_summits() {
        for (MicroContact& c : contacts_) {
            double rise_per_watt[2];
            for (int b = 0; b < 2; ++b) {
                HeatedBody body = bodies_[b].heated;
                body.heating_time = c.contact_time;
                rise_per_watt[b] = c.hertzian ? hertz_rise(c, b, body) : uniform_rise(c, 0.0, 0.0, body);
            }
            const double r1 = rise_per_watt[0], r2 = rise_per_watt[1];
            if (!(c.heat > 0.0)) {  // no friction: no micro heat
                c.share1 = r2 / (r1 + r2);
                continue;
            }
            c.share1 = (c.heat * r2 + c.base[1] - c.base[0]) / (c.heat * (r1 + r2));
            c.self[0] = c.share1 * c.heat * r1;
            c.self[1] = (1.0 - c.share1) * c.heat * r2;
        }
    }

    // the Hertz centre rise (K per W) of micro contact c on body b: from the shared table inside its
    // range, else (and with self_heating_table false) by quadrature
    double hertz_rise(const MicroContact& c, int b, const HeatedBody& body) {
        const double log_ratio = std::log(c.semi_y / c.semi_x);
        const double log_fourier = std::log(body.diffusivity * c.contact_time / (c.semi_x * c.semi_x));
        const double u = (log_ratio - std::log(kTableRatioLow)) / kRatioPatch;
        const double v = (log_fourier - std::log(kTableFourierLow)) / kFourierPatch;
        if (use_table_ && u >= 0.0 && u < kRatioPatches && v >= 0.0 && v < kFourierPatches) {
            const int ratio_patch = static_cast<int>(u), fourier_patch = static_cast<int>(v);
            auto& patch = patches_[b][static_cast<std::size_t>(ratio_patch * kFourierPatches + fourier_patch)];
            if (!patch)
                patch = self_heating_patch(speed_ratio_[b], subdivisions_, table_tolerance(), ratio_patch,
                                           fourier_patch);
            ++table_rises_;
            return std::exp((*patch)(log_ratio, log_fourier)) / (body.conductivity * c.semi_x);
        }
        ++direct_rises_;
        return hertz_centre_rise(c.semi_x, c.semi_y, body, subdivisions_, quadrature_tolerance_, hertz_workspace_);
    }
    // the table's nodes are computed 100 times more accurately than a direct rise
    double table_tolerance() const { return 0.01 * quadrature_tolerance_; }

    // rise (K per W) at (x, y) from the centre of a micro contact modelled as a uniform rectangle of
    // the ellipse's area and aspect, sqrt(pi) a_x by sqrt(pi) a_y (Paper B, l.1434)
    double uniform_rise(const MicroContact& c, double x, double y, const HeatedBody& body) const {
        const double half_x = 0.5 * std::sqrt(kPi) * c.semi_x, half_y = 0.5 * std::sqrt(kPi) * c.semi_y;
        const double flux_per_watt = 1.0 / (kPi * c.semi_x * c.semi_y);
        return flux_per_watt *
               numerics::rectangle_surface_temperature(x, y, half_x, half_y, body, quadrature_tolerance_);
    }

    // rise (K per W) at (x, y) from a neighbour's uniform rectangle: the Gauss point sources of
    // rectangle_surface_temperature_far when the target lies a rectangle width outside it and two
    // successive orders agree to far_tolerance of the target's self-heating (so that the error of
    // all neighbours together stays a small fraction of the micro rise), else the quadrature
    double neighbour_rise(const MicroContact& s, double x, double y, const HeatedBody& body,
                          const MicroContact& target) const {
        const double half_x = 0.5 * std::sqrt(kPi) * s.semi_x, half_y = 0.5 * std::sqrt(kPi) * s.semi_y;
        const double flux_per_watt = 1.0 / (kPi * s.semi_x * s.semi_y);
        const double allowed = far_tolerance_ * std::max(target.self[0], target.self[1]);
        if (allowed > 0.0 && (std::abs(x) >= 3.0 * half_x || std::abs(y) >= 3.0 * half_y)) {
            const double heat = std::max(s.share1, 1.0 - s.share1) * s.heat;  // W, the larger share
            // orders 1 (the centre), 2, 3, 4 in turn: accept the higher of two that agree (cheapest first)
            double coarse = numerics::rectangle_surface_temperature_far(x, y, half_x, half_y, body, 1);
            for (int points = 2; points <= 4; ++points) {
                const double fine = numerics::rectangle_surface_temperature_far(x, y, half_x, half_y, body, points);
                if (heat * flux_per_watt * std::abs(fine - coarse) <= allowed) return flux_per_watt * fine;
                coarse = fine;
            }
        }
        return uniform_rise(s, x, y, body);
    }

    // the other micro contacts as uniform rectangles heated for their own contact times (Paper B,
    // l.1434), within the cut-off; the line-contact grid wraps along y. The pairs are found in the
    // contact list (sorted by row i), not by scanning the cells around each target: the contacts
    // are sparse on the grid.
    void heat_neighbours() {
        if (contacts_.size() < 2) return;
        double reach = cutoff_;
        if (reach == 0.0) {
            double longest = 0.0, widest = 0.0;
            for (const MicroContact& c : contacts_) {
                longest = std::max(longest, c.contact_time);
                widest = std::max({widest, c.semi_x, c.semi_y});
            }
            for (const FlashBody& b : bodies_)
                reach = std::max(reach, 6.0 * std::sqrt(b.heated.diffusivity * longest) +
                                            std::abs(b.heated.speed) * longest + 4.0 * widest);
        }
        const int reach_i = static_cast<int>(std::ceil(reach / grid_.dx));
        const int reach_j = static_cast<int>(std::ceil(reach / grid_.dy));
        set_skip_distances();
        const auto by_row = [](const MicroContact& c, int row) { return c.i < row; };
        for (MicroContact& target : contacts_) {
            const auto first = std::lower_bound(contacts_.begin(), contacts_.end(), target.i - reach_i, by_row);
            const auto last = std::lower_bound(first, contacts_.end(), target.i + reach_i + 1, by_row);
            for (auto source = first; source != last; ++source) {
                const MicroContact& s = *source;
                if (&s == &target) continue;
                const int di = target.i - s.i;  // the target relative to the source, in cells
                const int raw_dj = target.j - s.j;
                // the y offsets of the source's images within reach: the nearer image on a periodic
                // grid, both when they are equally near (half a period)
                int offsets_j[2], count = 0;
                if (grid_.periodic_y()) {
                    for (const int dj : {raw_dj - grid_.ny, raw_dj, raw_dj + grid_.ny})
                        if (2 * std::abs(dj) <= grid_.ny && std::abs(dj) <= reach_j && count < 2)
                            offsets_j[count++] = dj;
                } else if (std::abs(raw_dj) <= reach_j) {
                    offsets_j[count++] = raw_dj;
                }
                for (int k = 0; k < count; ++k) add_neighbour(target, s, di * grid_.dx, offsets_j[k] * grid_.dy);
            }
        }
    }

    // A distance beyond which each source's bound (add_neighbour) is below the tolerance for every
    // target, from erfc(z) <= exp(-z^2): a pair farther apart is left out without evaluating it.
    void set_skip_distances() {
        double lowest_self = kInfinity;
        for (const MicroContact& c : contacts_) lowest_self = std::min(lowest_self, std::max(c.self[0], c.self[1]));
        const double threshold = neighbour_tolerance_ * lowest_self;
        for (MicroContact& c : contacts_)
            for (int b = 0; b < 2; ++b) {
                const HeatedBody& body = bodies_[b].heated;
                const double watts = std::abs(b == 0 ? c.share1 * c.heat : (1.0 - c.share1) * c.heat);
                // bound(near) <= watts / (2 pi K length) exp(-(near / length)^2) for near >= length
                const double length = 2.0 * std::sqrt(body.diffusivity * c.contact_time);
                const double ratio = watts / (2.0 * kPi * body.conductivity * length * threshold);
                const double near = threshold > 0.0 && std::isfinite(ratio)
                                        ? length * std::max(1.0, std::sqrt(std::max(0.0, std::log(ratio))))
                                        : kInfinity;
                c.skip_distance[b] = near + 2.0 * std::max(c.semi_x, c.semi_y) + std::abs(body.speed) * c.contact_time;
            }
    }

    // the rise that source s adds at the centre of `target`, (x, y) from the centre of s
    void add_neighbour(MicroContact& target, const MicroContact& s, double x, double y) const {
        const double squared = x * x + y * y;
        if (squared > s.skip_distance[0] * s.skip_distance[0] && squared > s.skip_distance[1] * s.skip_distance[1])
            return;
        const double distance = std::hypot(x, y);
        for (int b = 0; b < 2; ++b) {
            if (distance > s.skip_distance[b]) continue;
            HeatedBody body = bodies_[b].heated;
            body.heating_time = s.contact_time;
            const double watts = b == 0 ? s.share1 * s.heat : (1.0 - s.share1) * s.heat;
            // a bound of the rise, the point source P / (2 pi K r) erfc(r / (2 sqrt(kappa dt))) at
            // the distance less the source size and its drift |V| dt; far sources are left out
            const double near = distance - 2.0 * std::max(s.semi_x, s.semi_y) - std::abs(body.speed) * s.contact_time;
            if (near > 0.0) {
                const double bound = std::abs(watts) / (2.0 * kPi * body.conductivity * near) *
                                     std::erfc(near / (2.0 * std::sqrt(body.diffusivity * s.contact_time)));
                if (bound < neighbour_tolerance_ * std::max(target.self[0], target.self[1])) continue;
            }
            target.neighbours[b] += watts * neighbour_rise(s, x, y, body, target);
        }
    }

    numerics::FlashOptions options_;
    Grid grid_;
    double friction_ = 0.1, macro_time_ = 0.0, cutoff_ = 0.0, critical_temperature_ = 0.0;
    double quadrature_tolerance_ = 1e-6, sliding_speed_ = 0.0, neighbour_tolerance_ = 1e-5, far_tolerance_ = 1e-5;
    bool loop_time_ = false;
    int subdivisions_ = 8;
    FlashBody bodies_[2];
    std::string names_[2];
    std::unique_ptr<numerics::FlashTemperature> solver_, row_solver_;  // whole grid; one row (line contact)
    Field macro_heat_, macro_contact_, row_heat_, row_contact_, row_t1_, row_t2_, row_partition_;
    std::vector<MicroContact> contacts_;  // sorted by row i (collect_summits)
    HertzWorkspace hertz_workspace_;
    bool use_table_ = true, share_kernels_ = true;
    // the patches of the shared self-heating table this instance has used, per body
    std::vector<std::shared_ptr<const numerics::ChebyshevInterpolant2D>> patches_[2];
    double speed_ratio_[2] = {0, 0};  // V_b / U
    long table_rises_ = 0, direct_rises_ = 0;
};

}  // namespace

TRIBOSIM_PLUGIN(Multiscale, "multiscale", "1.0.0",
                "multi-scale surface temperature (Paper B): bulk + macroscopic Hertz flash + micro-contact self "
                "heating + neighbouring micro contacts")
