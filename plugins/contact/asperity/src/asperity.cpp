// contact.asperity: deterministic summit contact under a macroscopic Hertz contact (Paper B): the
// nine-point summits of the rough body carry, patch by patch, the Hertz pressure of the macro
// body (radius corrected by zeta), each by the elastic - elasto-plastic - plastic law of
// numerics/asperity_contact.hpp. See README.md.
#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <string>
#include <vector>

#include "tribosim/numerics/asperity_contact.hpp"
#include "tribosim/numerics/field_statistics.hpp"
#include "tribosim/numerics/summits.hpp"
#include "tribosim/sdk.hpp"

namespace tribosim::contact {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr int kSubsamples = 8;  // per cell and direction, for footprints larger than a cell
constexpr double kInfinity = std::numeric_limits<double>::infinity();

class AsperityContact : public ContactModel {
public:
    static ParameterSchema schema() {
        return ParameterSchema()
            .body("rough_body", "body whose height field holds the summits (the counter body is smooth)")
            .string("macro_shape", "macroscopic body: cylinder (line contact, along y) or sphere (point contact)",
                    std::string("cylinder"), {"cylinder", "sphere"})
            .number("radius", "m", "radius of the macroscopic body, R_macro", std::nullopt, {0.0, kInfinity, true})
            .number("radius_correction", "1",
                    "zeta: the Hertz contact uses R_eq = zeta R_macro (Paper B eq. 16, read as R_eq / R_macro; 8 "
                    "for the Paper B/C rig)",
                    8.0, {0.0, kInfinity, true})
            .number("macro_half_width", "m",
                    "half-width (cylinder) or radius (sphere) of the macroscopic contact, e.g. a measured one, "
                    "with the Hertz pressure shape for the load; 0: the Hertz contact of R_eq",
                    0.0, {0.0})
            .number("contact_length", "m",
                    "cylinder: length of the real contact along y; the mesh carries load * L_mesh / "
                    "contact_length. 0: the load is the load on the mesh",
                    0.0, {0.0})
            .number("hardness", "Pa", "hardness H; 0: the smaller hardness of the scene's materials", 0.0, {0.0})
            .number("onset_factor", "1", "k: plastic flow starts at a mean summit pressure k H (Tabor; Paper B)", 0.4,
                    {0.0, 0.99, true})
            .number("plastic_limit_ratio", "1",
                    "omega_p / omega_e, the interference of fully plastic flow (54: Zhao, Maietta & Chang 2000; not "
                    "given in the thesis)",
                    54.0, {1.0, kInfinity, true})
            .number("patch_length", "m",
                    "edge of the load-balance patches along x (and y for a sphere; a cylinder's patches span the "
                    "grid in y): the summits of a patch carry the Hertz load on it",
                    20e-6, {0.0, kInfinity, true})
            .number("tolerance", "1", "relative load error of the separation of each patch", 1e-10, {0.0, 1e-2, true})
            .number("friction", "1", "friction coefficient for shear_traction = mu p", 0.0, {0.0, 10.0});
    }

    void configure(const Params& params, const Scene& scene) override {
        grid_ = scene.grid;
        rough_ = scene.body_index(params.string("rough_body"));
        height_name_ = "height." + scene.bodies[rough_].name;
        cylinder_ = params.string("macro_shape") == "cylinder";
        correction_ = params.number("radius_correction");
        radius_ = params.number("radius") * correction_;
        given_half_width_ = params.number("macro_half_width");
        contact_length_ = params.number("contact_length");
        friction_ = params.number("friction");
        tolerance_ = params.number("tolerance");
        if (cylinder_ && grid_.boundary != Boundary::line_contact)
            throw ParameterError("macro_shape", "cylinder needs a line_contact grid (periodic along the axis y)");
        if (!cylinder_ && grid_.boundary != Boundary::non_periodic)
            throw ParameterError("macro_shape", "sphere needs a non_periodic grid");
        if (contact_length_ > 0.0 && !cylinder_)
            throw ParameterError("contact_length", "applies to a cylinder (line contact) only");
        material_.composite_modulus = scene.composite_modulus();
        double hardness = params.number("hardness");
        if (hardness == 0.0) {
            hardness = kInfinity;
            for (const Body& body : scene.bodies)
                if (body.material.hardness > 0.0) hardness = std::min(hardness, body.material.hardness);
            if (!std::isfinite(hardness))
                throw ParameterError("hardness", "no material of the scene has a hardness; give one here");
        }
        material_.hardness = hardness;
        material_.onset_factor = params.number("onset_factor");
        material_.plastic_limit_ratio = params.number("plastic_limit_ratio");
        const double patch = params.number("patch_length");
        patch_x_ = std::max(1, static_cast<int>(std::lround(patch / grid_.dx)));
        patch_y_ = cylinder_ ? grid_.ny : std::max(1, static_cast<int>(std::lround(patch / grid_.dy)));
        patches_x_ = (grid_.nx + patch_x_ - 1) / patch_x_;
        patches_y_ = (grid_.ny + patch_y_ - 1) / patch_y_;
        patch_members_.assign(static_cast<std::size_t>(patches_x_) * patches_y_, {});
    }

    NodeIo io() const override {
        return {
            .reads = {height_name_},
            .writes = {"pressure", "contact_mask", "shear_traction", "macro_pressure", "summit.load",
                       "summit.semi_axis_x", "summit.semi_axis_y", "summit.plastic_fraction", "summit.interference"}};
    }

    void run(NodeContext& context) override {
        const Field& height = context.field(height_name_);
        if (!height.allFinite()) throw InputError(height_name_, "contact.asperity: the height field is not finite");
        if (height.size() != known_height_.size() || !(height == known_height_).all()) prepare_summits(height);

        const double mesh_fraction = contact_length_ > 0.0 ? grid_.length_y() / contact_length_ : 1.0;
        const double load = context.load() * mesh_fraction;  // on the mesh
        Field& macro = context.output("macro_pressure");
        macro_hertz(load, macro);

        Field& pressure = context.output("pressure");
        pressure.setZero();
        Field* summit_fields[5] = {&context.output("summit.load"), &context.output("summit.semi_axis_x"),
                                   &context.output("summit.semi_axis_y"), &context.output("summit.plastic_fraction"),
                                   &context.output("summit.interference")};
        for (Field* f : summit_fields) f->setZero();

        int max_iterations = 0, regimes[4] = {0, 0, 0, 0};
        double worst_residual = 0.0, carried = 0.0, real_area = 0.0, lowest_separation = kInfinity;
        centre_separation_ = std::numeric_limits<double>::quiet_NaN();
        const int centre_patch = (grid_.nx / 2) / patch_x_ * patches_y_ + (grid_.ny / 2) / patch_y_;
        for (int p = 0; p < static_cast<int>(patch_members_.size()); ++p) {
            const double patch_load = patch_sum(macro, p) * grid_.cell_area();
            if (!(patch_load > 0.0)) continue;
            if (patch_members_[p].empty())
                throw ParameterError("patch_length",
                                     "a patch of the macroscopic contact holds no summit; use longer "
                                     "patches or a finer surface");
            const numerics::SeparationResult balance =
                numerics::balance_separation(laws_, heights_, patch_members_[p], material_, patch_load, tolerance_);
            if (!balance.converged)
                throw ConvergenceError("contact.asperity: the separation of a patch did not balance its load",
                                       balance.iterations, std::abs(balance.load / patch_load - 1.0));
            max_iterations = std::max(max_iterations, balance.iterations);
            worst_residual = std::max(worst_residual, std::abs(balance.load / patch_load - 1.0));
            if (p == centre_patch) centre_separation_ = balance.separation - mean_plane_;
            lowest_separation = std::min(lowest_separation, balance.separation);
            for (std::size_t m : patch_members_[p]) {
                const double omega = heights_[m] - balance.separation;
                const numerics::SummitResponse r = numerics::summit_response(laws_[m], material_, omega);
                if (r.regime == numerics::AsperityRegime::none) continue;
                ++regimes[static_cast<int>(r.regime)];
                carried += r.load;
                real_area += r.area;
                const numerics::Summit& s = summits_[m];
                (*summit_fields[0])(s.i, s.j) = r.load;
                (*summit_fields[1])(s.i, s.j) = r.semi_axis_x;
                (*summit_fields[2])(s.i, s.j) = r.semi_axis_y;
                (*summit_fields[3])(s.i, s.j) = r.plastic_fraction;
                (*summit_fields[4])(s.i, s.j) = omega;
                deposit(s, r, pressure);
            }
        }
        if (lowest_separation < mean_plane_)
            context.warn(
                "contact.asperity: the smooth body is pressed below the mean plane of the rough surface "
                "(separation " +
                format_number(lowest_separation - mean_plane_) +
                " m): most of the surface would touch; independent summits are beyond their validity");
        context.report_convergence(max_iterations, worst_residual, true);
        context.output("contact_mask") = (pressure > 0.0).cast<double>();
        context.output("shear_traction") = friction_ * pressure;
        report(context, pressure, macro, carried, real_area, mesh_fraction, regimes, max_iterations, worst_residual);
    }

private:
    // summits, their contact laws and their patches, once per height field
    void prepare_summits(const Field& height) {
        known_height_ = height;
        numerics::find_summits(height, grid_, summits_);
        statistics_ = numerics::summit_statistics(summits_, height, grid_);
        mean_plane_ = height.mean();
        laws_.clear();
        heights_.clear();
        for (auto& members : patch_members_) members.clear();
        for (std::size_t m = 0; m < summits_.size(); ++m) {
            const numerics::Summit& s = summits_[m];
            laws_.push_back(numerics::summit_contact_law(s.radius_x(), s.radius_y(), material_));
            heights_.push_back(s.height);
            patch_members_[static_cast<std::size_t>(s.i / patch_x_) * patches_y_ + s.j / patch_y_].push_back(m);
        }
    }

    // Cell averages of the macroscopic Hertz pressure with R_eq, centred on the grid
    // (Johnson 1985 eqs 4.45 and 3.39, 3.44); the mesh carries `load`.
    void macro_hertz(double load, Field& macro) {
        const double modulus = material_.composite_modulus;
        macro.setZero();
        if (!(load > 0.0)) return;
        if (cylinder_) {
            const double w = load / grid_.length_y();  // N/m
            half_width_ = given_half_width_ > 0.0 ? given_half_width_ : std::sqrt(4.0 * w * radius_ / (kPi * modulus));
            // the R_eq / R_macro whose Hertz contact has this width (b^2 = 4 w R / (pi E*))
            implied_correction_ = kPi * modulus * half_width_ * half_width_ / (4.0 * w * (radius_ / correction_));
            peak_ = 2.0 * w / (kPi * half_width_);
            if (grid_.x(0) - 0.5 * grid_.dx > -half_width_)
                throw InputError("scene.grid", "the macroscopic Hertz contact (half-width " +
                                                   format_number(half_width_) + " m) is wider than the grid");
            // exact cell integral of p0 sqrt(1 - u^2): p0 b / 2 [u sqrt(1 - u^2) + asin u]
            const auto primitive = [](double u) {
                u = std::clamp(u, -1.0, 1.0);
                return 0.5 * (u * std::sqrt(1.0 - u * u) + std::asin(u));
            };
            for (int i = 0; i < grid_.nx; ++i) {
                const double u0 = (grid_.x(i) - 0.5 * grid_.dx) / half_width_;
                const double u1 = (grid_.x(i) + 0.5 * grid_.dx) / half_width_;
                macro.row(i).setConstant(peak_ * half_width_ * (primitive(u1) - primitive(u0)) / grid_.dx);
            }
            return;
        }
        half_width_ = given_half_width_ > 0.0 ? given_half_width_ : std::cbrt(3.0 * load * radius_ / (4.0 * modulus));
        // a^3 = 3 F R / (4 E*)
        implied_correction_ = 4.0 * modulus * half_width_ * half_width_ * half_width_ / (3.0 * load * (radius_ / correction_));
        peak_ = 3.0 * load / (2.0 * kPi * half_width_ * half_width_);
        if (grid_.x(0) - 0.5 * grid_.dx > -half_width_ || grid_.y(0) - 0.5 * grid_.dy > -half_width_)
            throw InputError("scene.grid", "the macroscopic Hertz contact (radius " + format_number(half_width_) +
                                               " m) does not fit in the grid");
        double sum = 0.0;
        for (int i = 0; i < grid_.nx; ++i)
            for (int j = 0; j < grid_.ny; ++j) {
                double cell = 0.0;
                for (int a = 0; a < kSubsamples; ++a)
                    for (int b = 0; b < kSubsamples; ++b) {
                        const double x = grid_.x(i) + ((a + 0.5) / kSubsamples - 0.5) * grid_.dx;
                        const double y = grid_.y(j) + ((b + 0.5) / kSubsamples - 0.5) * grid_.dy;
                        const double r2 = (x * x + y * y) / (half_width_ * half_width_);
                        cell += r2 < 1.0 ? std::sqrt(1.0 - r2) : 0.0;
                    }
                macro(i, j) = cell;
                sum += cell;
            }
        macro *= load / (sum * grid_.cell_area());  // the sampled shape carries the load exactly
    }

    double patch_sum(const Field& field, int p) const {
        const int pi = p / patches_y_, pj = p % patches_y_;
        const int i0 = pi * patch_x_, j0 = pj * patch_y_;
        return field.block(i0, j0, std::min(patch_x_, grid_.nx - i0), std::min(patch_y_, grid_.ny - j0)).sum();
    }

    // Adds the footprint of one summit to the cell pressures: Hertz p0 sqrt(1 - (x/ax)^2 - (y/ay)^2)
    // while less than half of the contact flows plastically, uniform otherwise (as the heat source of
    // Paper B); cell averages by sub-sampling, scaled so that the cells carry the summit's load.
    void deposit(const numerics::Summit& s, const numerics::SummitResponse& r, Field& pressure) {
        const double cell_area = grid_.cell_area();
        if (r.semi_axis_x <= 0.5 * grid_.dx && r.semi_axis_y <= 0.5 * grid_.dy) {
            pressure(s.i, s.j) += r.load / cell_area;
            return;
        }
        const bool hertzian = r.plastic_fraction <= 0.5;
        const int reach_x = static_cast<int>(std::ceil(r.semi_axis_x / grid_.dx - 0.5));
        const int reach_y = static_cast<int>(std::ceil(r.semi_axis_y / grid_.dy - 0.5));
        footprint_.clear();
        double total = 0.0;
        for (int di = -reach_x; di <= reach_x; ++di) {
            const int i = s.i + di;
            if (i < 0 || i >= grid_.nx) continue;  // beyond a non-periodic edge
            for (int dj = -reach_y; dj <= reach_y; ++dj) {
                int j = s.j + dj;
                if (grid_.periodic_y())
                    j = ((j % grid_.ny) + grid_.ny) % grid_.ny;
                else if (j < 0 || j >= grid_.ny)
                    continue;
                double weight = 0.0;
                for (int a = 0; a < kSubsamples; ++a)
                    for (int b = 0; b < kSubsamples; ++b) {
                        const double u = (di * grid_.dx + ((a + 0.5) / kSubsamples - 0.5) * grid_.dx) / r.semi_axis_x;
                        const double v = (dj * grid_.dy + ((b + 0.5) / kSubsamples - 0.5) * grid_.dy) / r.semi_axis_y;
                        const double q = 1.0 - u * u - v * v;
                        if (q > 0.0) weight += hertzian ? std::sqrt(q) : 1.0;
                    }
                if (weight > 0.0) {
                    footprint_.push_back({i, j, weight});
                    total += weight;
                }
            }
        }
        if (!(total > 0.0)) {
            pressure(s.i, s.j) += r.load / cell_area;
            return;
        }
        for (const Share& share : footprint_) pressure(share.i, share.j) += r.load * share.weight / (total * cell_area);
    }

    void report(NodeContext& context, const Field& pressure, const Field& macro, double carried, double real_area,
                double mesh_fraction, const int regimes[4], int iterations, double residual) const {
        const double cell_area = grid_.cell_area();
        const long contact_cells = (pressure > 0.0).count();
        const double mesh_load = pressure.sum() * cell_area;
        context.set_scalar("load", mesh_load / mesh_fraction);
        if (cylinder_) context.set_scalar("load_per_length", mesh_load / grid_.length_y());
        context.set_scalar("max_pressure", pressure.maxCoeff());
        context.set_scalar("contact_area", static_cast<double>(contact_cells) * cell_area);
        context.set_scalar("mean_pressure", contact_cells > 0 ? mesh_load / (contact_cells * cell_area) : 0.0);
        context.set_scalar("contact_fraction", static_cast<double>(contact_cells) / grid_.size());
        context.set_scalar("contact_width", numerics::contact_width(pressure, grid_));
        context.set_scalar("real_contact_area", real_area);
        context.set_scalar("real_mean_pressure", real_area > 0.0 ? carried / real_area : 0.0);
        context.set_scalar("summit_load", carried / mesh_fraction);
        context.set_scalar("macro_load", macro.sum() * cell_area / mesh_fraction);
        context.set_scalar("hertz_half_width", half_width_);
        context.set_scalar("hertz_max_pressure", peak_);
        context.set_scalar("implied_radius_correction", implied_correction_);
        context.set_scalar("summits", static_cast<double>(summits_.size()));
        context.set_scalar("summits_in_contact", regimes[1] + regimes[2] + regimes[3]);
        context.set_scalar("elastic_summits", regimes[1]);
        context.set_scalar("elastoplastic_summits", regimes[2]);
        context.set_scalar("plastic_summits", regimes[3]);
        context.set_scalar("summit_density", statistics_.density);
        context.set_scalar("mean_summit_radius", statistics_.mean_radius);
        context.set_scalar("summit_height_std", statistics_.height_std);
        context.set_scalar("separation", centre_separation_);
        context.set_scalar("iterations", iterations);
        context.set_scalar("residual", residual);
    }

    struct Share {
        int i, j;
        double weight;
    };

    Grid grid_;
    int rough_ = 1;
    std::string height_name_;
    bool cylinder_ = true;
    double radius_ = 0.0;      // R_eq
    double correction_ = 8.0;  // zeta = R_eq / R_macro
    double given_half_width_ = 0.0, implied_correction_ = 0.0;  // m; the zeta of the contact width used
    double contact_length_ = 0.0, friction_ = 0.0, tolerance_ = 1e-10;
    numerics::AsperityMaterial material_;
    int patch_x_ = 1, patch_y_ = 1, patches_x_ = 1, patches_y_ = 1;
    Field known_height_;
    std::vector<numerics::Summit> summits_;
    numerics::SummitStatistics statistics_;
    double mean_plane_ = 0.0;
    std::vector<numerics::SummitContactLaw> laws_;
    std::vector<double> heights_;
    std::vector<std::vector<std::size_t>> patch_members_;
    std::vector<Share> footprint_;
    double half_width_ = 0.0, peak_ = 0.0;
    double centre_separation_ = 0.0;
};

}  // namespace
}  // namespace tribosim::contact

TRIBOSIM_PLUGIN(tribosim::contact::AsperityContact, "asperity", "1.0.0",
                "deterministic summit contact (elliptic Hertz, ZMC elasto-plastic, plastic) under a macroscopic "
                "Hertz contact with the radius corrected by zeta (Paper B)")
