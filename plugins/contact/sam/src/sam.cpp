// contact.sam: elastic-plastic normal contact by the semi-analytical method (numerics/sam.hpp):
// Polonsky-Keer contact, a zone of cuboids with uniform plastic strain below one body's surface,
// von Mises plasticity with Swift hardening (optionally a depth-dependent yield stress from a
// hardness_profile node), the stress-based plasticity loop of the thesis. Equations: README.md.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "tribosim/numerics/sam.hpp"
#include "tribosim/sdk.hpp"

namespace tribosim::contact_sam {
namespace {

inline const char* const kPlasticStrainNames[6] = {"plastic_strain.xx", "plastic_strain.yy", "plastic_strain.zz",
                                                   "plastic_strain.xy", "plastic_strain.xz", "plastic_strain.yz"};

class SamContact final : public ContactModel {
public:
    static ParameterSchema schema() {
        return ParameterSchema()
            .string("body", "the elastic-plastic body (empty: the second body); the other stays elastic", std::string{})
            .boolean("counter_body_plastic",
                     "the other body (same material) gets the same plastic displacement (x-mirrored with friction)",
                     false)
            .integer("depth_points", "number of cuboid layers of the plastic zone", 16, Range{1, 512})
            .number("max_depth", "m", "depth of the plastic zone (layer thickness max_depth / depth_points)",
                    std::nullopt, Range{0.0, 1.0, true})
            .number("swift_b", "Pa", "Swift strength B in sigma_y = B (C + alpha e_eq)^n (thesis eq. 3-9)", 1750e6,
                    Range{0.0, 1e12, true})
            .number("swift_c", "1", "Swift offset C (in units of e_eq / alpha, micro-strain for alpha = 1e6)", 16.0,
                    Range{0.0, 1e12, true})
            .number("swift_n", "1", "Swift exponent n (0: perfectly plastic)", 0.067, Range{0.0, 1.0})
            .number("swift_alpha", "1", "alpha: scale of e_eq in the Swift law (1e6: micro-strain)", 1e6,
                    Range{0.0, 1e12, true})
            .number("yield_stress", "Pa",
                    "initial yield stress; the Swift law then scales it: Y (C + alpha e)^n / C^n (0: B C^n)", 0.0,
                    Range{0.0, 1e12})
            .node("hardness_profile", "hardness_profile",
                  "depth-dependent initial yield stress (replaces yield_stress); Swift hardening scales it", false)
            .number("friction", "1", "friction coefficient mu (shear traction mu p) when no friction_coefficient field",
                    0.0, Range{0.0, 2.0})
            .number("tolerance", "1", "Polonsky-Keer tolerance on the relative pressure change", 1e-10,
                    Range{0.0, 1.0, true})
            .integer("max_iterations", "Polonsky-Keer iterations per contact solve", 10000, Range{1, 10000000})
            .number("yield_tolerance", "1", "accepted relative overshoot of the yield surface (eq. 3-8)", 1e-3,
                    Range{0.0, 1.0, true})
            .integer("max_plastic_iterations", "return-mapping passes per contact solve", 300, Range{1, 100000})
            .number("contact_tolerance", "1", "relative change of the plastic displacement ending the contact loop",
                    1e-4, Range{0.0, 1.0, true})
            .integer("max_contact_iterations", "contact solves per load step", 30, Range{1, 10000})
            .integer("load_steps", "sub-steps from the previous increment's load to this one", 1, Range{1, 10000})
            .boolean("nested_loops",
                     "thesis Fig. 3-2: a full plasticity loop per contact solve (slower); else one interleaved loop",
                     false)
            .number("validity_limit", "1", "equivalent plastic strain beyond which the SAM is not valid (thesis 3.1)",
                    0.1, Range{0.0, 10.0, true})
            .boolean("allow_beyond_validity", "continue (with a warning) beyond validity_limit", false);
    }

    void configure(const Params& params, const Scene& scene) override {
        const std::string& body = params.string("body");
        plastic_body_ = 1;
        if (!body.empty()) {
            try {
                plastic_body_ = scene.body_index(body);
            } catch (const std::out_of_range&) {
                throw ParameterError("body", "no body named '" + body + "' in the scene");
            }
        }
        if (scene.grid.boundary != Boundary::non_periodic)
            throw ParameterError("body",
                                 "contact.sam supports non_periodic grids only (the eigenstrain zone is isolated)");
        const Material& m1 = scene.bodies[0].material;
        const Material& m2 = scene.bodies[1].material;
        for (const Material* m : {&m1, &m2})
            if (!(m->youngs_modulus > 0.0) || !(m->poisson_ratio > -1.0 && m->poisson_ratio < 0.5))
                throw ParameterError("body", "material '" + m->name + "' needs E > 0 and -1 < nu < 0.5");
        materials_ = numerics::ElasticPair{m1.youngs_modulus, m1.poisson_ratio, m2.youngs_modulus, m2.poisson_ratio};
        settings_ = numerics::SamSettings{};
        settings_.counter_body_plastic = params.boolean("counter_body_plastic");
        if (settings_.counter_body_plastic &&
            (m1.youngs_modulus != m2.youngs_modulus || m1.poisson_ratio != m2.poisson_ratio))
            throw ParameterError("counter_body_plastic", "needs both bodies of the same elastic constants");
        settings_.layers = static_cast<int>(params.integer("depth_points"));
        settings_.max_depth = params.number("max_depth");
        hardening_ = numerics::SwiftHardening{params.number("swift_b"), params.number("swift_c"),
                                              params.number("swift_n"), params.number("swift_alpha")};
        const double yield = params.number("yield_stress");
        profile_ = nullptr;
        if (params.has_node("hardness_profile") && !params.node_id("hardness_profile").empty()) {
            if (yield > 0.0) throw ParameterError("yield_stress", "give yield_stress or hardness_profile, not both");
            profile_ = &params.node<HardnessProfile>("hardness_profile");
        }
        yield_stress_ = yield;
        settings_.friction = params.number("friction");
        settings_.contact.tolerance = params.number("tolerance");
        settings_.contact.max_iterations = static_cast<int>(params.integer("max_iterations"));
        settings_.yield_tolerance = params.number("yield_tolerance");
        settings_.max_plastic_iterations = static_cast<int>(params.integer("max_plastic_iterations"));
        settings_.contact_tolerance = params.number("contact_tolerance");
        settings_.max_contact_iterations = static_cast<int>(params.integer("max_contact_iterations"));
        settings_.load_steps = static_cast<int>(params.integer("load_steps"));
        settings_.nested_loops = params.boolean("nested_loops");
        validity_limit_ = params.number("validity_limit");
        allow_beyond_validity_ = params.boolean("allow_beyond_validity");
        // without permission the loops stop as soon as the strain leaves the valid range; with
        // it they go on to 10 x the limit (a surface zone then tends to collapse and diverge)
        settings_.strain_limit = allow_beyond_validity_ ? 10.0 * validity_limit_ : validity_limit_;
        // q acts on the second body along the sliding direction of the first relative to it
        const double sliding = scene.sliding_speed();
        const double direction = sliding < 0.0 ? -1.0 : 1.0;
        traction_direction_ = direction;
        settings_.traction_sign = plastic_body_ == 1 ? direction : -direction;
        scene_ = scene;
        worn_fields_.clear();
        for (const auto& b : scene.bodies)
            for (const char* prefix : {"wear_depth.", "adhesive_wear_depth."}) worn_fields_.push_back(prefix + b.name);
        solver_.reset();
        start_increment_ = -1;
    }

    NodeIo io() const override {
        std::vector<std::string> optional_reads;
        for (const auto& b : scene_.bodies) optional_reads.push_back("height." + b.name);
        optional_reads.push_back("friction_coefficient");
        std::vector<std::string> writes{"pressure",
                                        "gap",
                                        "normal_displacement",
                                        "contact_mask",
                                        "shear_traction",
                                        "plastic_displacement",
                                        "equivalent_plastic_strain",
                                        "von_mises"};
        writes.insert(writes.end(), std::begin(kPlasticStrainNames), std::end(kPlasticStrainNames));
        writes.insert(writes.end(), std::begin(kStressFieldNames), std::end(kStressFieldNames));
        // wear is read from the previous increment, so a wear law reading this node's plastic
        // strain and writing the wear depth forms no cycle (running-in, Papers E and F)
        return {.optional_reads = optional_reads, .lagged_reads = worn_fields_, .writes = writes};
    }

    void run(NodeContext& context) override;

    // for tests and benchmarks
    const numerics::SamSolver* solver() const { return solver_.get(); }

private:
    void ensure_solver();
    void load_start_state(NodeContext& context);
    // zero the plastic strain of the cuboids whose centre lies above the worn surface of the
    // plastic body; returns the number of cuboids cleared
    long remove_worn_material(const NodeContext& context);
    void write_outputs(NodeContext& context, const numerics::SamResult& result);

    Scene scene_;
    int plastic_body_ = 1;
    numerics::ElasticPair materials_;
    numerics::SamSettings settings_;
    numerics::SwiftHardening hardening_;
    const HardnessProfile* profile_ = nullptr;
    double yield_stress_ = 0.0;
    double validity_limit_ = 0.1;
    bool allow_beyond_validity_ = false;
    double traction_direction_ = 1.0;
    std::unique_ptr<numerics::SamSolver> solver_;
    numerics::PlasticState start_state_, state_;
    int start_increment_ = -1;
    long removed_cuboids_ = 0;
    std::vector<std::string> worn_fields_;  // wear_depth.<body>, adhesive_wear_depth.<body> for both bodies
    double start_load_ = 0.0, last_load_ = 0.0;
    Field separation_, pressure_, shear_output_, worn_depth_;
    std::array<Field, 6> surface_stress_;
};

void SamContact::ensure_solver() {
    if (solver_) return;
    std::function<double(double)> profile;
    if (profile_) {
        const HardnessProfile* source = profile_;
        profile = [source](double depth) { return source->yield_stress(depth); };
    } else if (yield_stress_ > 0.0) {
        const double yield = yield_stress_;
        profile = [yield](double) { return yield; };
    }
    solver_ = std::make_unique<numerics::SamSolver>(scene_.grid, materials_, plastic_body_, hardening_, profile,
                                                    settings_.layers, settings_.max_depth);
}

void SamContact::load_start_state(NodeContext& context) {
    // The plastic state at the start of an increment is what this node wrote at the end of the
    // previous one (kept by the scene state); coupling iterations of one increment restart from it.
    if (context.increment() == start_increment_ && !start_state_.empty()) return;
    start_increment_ = context.increment();
    start_load_ = last_load_;
    start_state_ = solver_->zero_state();
    const Grid& grid = scene_.grid;
    auto matches = [&](const std::string& name) {
        if (!context.has_volume(name)) return false;
        const VolumeField& v = context.volume(name);
        if (v.nz() != settings_.layers) return false;
        for (const auto& layer : v.layers)
            if (layer.rows() != grid.nx || layer.cols() != grid.ny) return false;
        return true;
    };
    bool complete = matches("equivalent_plastic_strain");
    for (const char* name : kPlasticStrainNames) complete = complete && matches(name);
    removed_cuboids_ = 0;
    if (!complete) return;
    for (int c = 0; c < 6; ++c)
        start_state_.plastic_strain[static_cast<std::size_t>(c)] = context.volume(kPlasticStrainNames[c]).layers;
    start_state_.equivalent_plastic_strain = context.volume("equivalent_plastic_strain").layers;
    removed_cuboids_ = remove_worn_material(context);
}

long SamContact::remove_worn_material(const NodeContext& context) {
    const Grid& grid = scene_.grid;
    const std::string& body = scene_.bodies[static_cast<std::size_t>(plastic_body_)].name;
    worn_depth_ = grid.zeros();
    bool worn = false;
    for (const std::string& name : {"wear_depth." + body, "adhesive_wear_depth." + body})
        if (context.has_field(name)) {
            const Field& depth = context.field(name);
            if (depth.rows() != grid.nx || depth.cols() != grid.ny || !depth.allFinite())
                throw InputError(name, "must be a finite nx-by-ny field");
            worn_depth_ += depth;
            worn = true;
        }
    if (!worn) return 0;
    long removed = 0;
    for (int k = 0; k < settings_.layers; ++k) {
        const double centre = solver_->depth(k);
        Field& equivalent = start_state_.equivalent_plastic_strain[static_cast<std::size_t>(k)];
        for (int i = 0; i < grid.nx; ++i)
            for (int j = 0; j < grid.ny; ++j) {
                if (!(worn_depth_(i, j) > centre)) continue;
                // the material is gone: its eigenstrain and its hardening with it
                if (equivalent(i, j) != 0.0) ++removed;
                equivalent(i, j) = 0.0;
                for (auto& component : start_state_.plastic_strain) component[static_cast<std::size_t>(k)](i, j) = 0.0;
            }
    }
    return removed;
}

void SamContact::run(NodeContext& context) {
    ensure_solver();
    load_start_state(context);
    const Grid& grid = scene_.grid;

    // separation before loading from the heights (positive towards the counter body) less wear
    Field heights = grid.zeros();
    bool any_height = false;
    for (const auto& body : scene_.bodies) {
        if (context.has_field("height." + body.name)) {
            heights += context.field("height." + body.name);
            any_height = true;
        }
        for (const char* prefix : {"wear_depth.", "adhesive_wear_depth."})
            if (context.has_field(prefix + body.name)) heights -= context.field(prefix + body.name);
    }
    if (!any_height) throw InputError("nodes", "contact.sam needs a surface (height.<body>) for at least one body");
    separation_ = heights.maxCoeff() - heights;

    numerics::SamSettings settings = settings_;
    settings.friction_field =
        context.has_field("friction_coefficient") ? &context.field("friction_coefficient") : nullptr;
    state_ = start_state_;
    const double load = context.load();
    if (!(load >= 0.0) || !std::isfinite(load)) throw InputError("loop.load", "contact.sam needs a load >= 0 N");
    if (pressure_.rows() != grid.nx || pressure_.cols() != grid.ny) pressure_ = grid.zeros();
    const numerics::SamResult result = solver_->solve(separation_, start_load_, load, settings, state_, pressure_);

    if (!result.converged && result.strain_limit_exceeded && !allow_beyond_validity_) {
        const std::string message = "equivalent plastic strain exceeds the validity limit " +
                                    format_number(validity_limit_) +
                                    " of the semi-analytical method (small-strain eigenstrains; thesis sec. 3.1)";
        context.report_convergence(result.plastic_iterations, result.max_equivalent_plastic_strain, false);
        throw ConvergenceError("contact.sam: " + message + "; set allow_beyond_validity to continue",
                               result.plastic_iterations, result.max_equivalent_plastic_strain);
    }
    if (!result.converged) {
        const double residual = result.strain_limit_exceeded ? result.max_equivalent_plastic_strain
                                : result.failure.find("plasticity") != std::string::npos ? result.yield_residual
                                : result.failure.find("settle") != std::string::npos     ? result.contact_change
                                                                                         : result.contact.residual;
        context.report_convergence(result.plastic_iterations, residual, false);
        throw ConvergenceError("contact.sam: " + result.failure + " (residual " + format_number(residual) + ", " +
                                   std::to_string(result.plastic_iterations) + " plastic iterations, " +
                                   std::to_string(result.contact_iterations) + " contact solves)",
                               result.plastic_iterations, residual);
    }
    if (result.max_equivalent_plastic_strain > validity_limit_) {
        const std::string message = "equivalent plastic strain " + format_number(result.max_equivalent_plastic_strain) +
                                    " exceeds the validity limit " + format_number(validity_limit_) +
                                    " of the semi-analytical method (small-strain eigenstrains; thesis sec. 3.1)";
        if (!allow_beyond_validity_) {
            context.report_convergence(result.plastic_iterations, result.max_equivalent_plastic_strain, false);
            throw ConvergenceError("contact.sam: " + message + "; set allow_beyond_validity to continue",
                                   result.plastic_iterations, result.max_equivalent_plastic_strain);
        }
        context.warn(message);
    }
    if (result.zone_at_bottom)
        context.warn("the plastic zone reaches the deepest layer: increase max_depth (the strains below are missing)");
    if (result.zone_at_edge) context.warn("the plastic zone reaches the grid edge: enlarge the grid");
    if (worn_depth_.size() > 0 && worn_depth_.maxCoeff() >= solver_->depth(settings_.layers - 1))
        context.warn("the wear depth " + format_number(worn_depth_.maxCoeff()) + " m reaches below the plastic zone (" +
                     format_number(settings_.max_depth) + " m deep): increase max_depth");
    if (!result.plastic)
        context.debug("elastic: max von Mises / yield stress = " + format_number(solver_->elastic_yield_ratio()) +
                      " <= 1 + tolerance, no plasticity loop");
    last_load_ = load;
    write_outputs(context, result);
    context.report_convergence(result.plastic_iterations, std::max(0.0, result.yield_residual), true);
}

void SamContact::write_outputs(NodeContext& context, const numerics::SamResult& result) {
    const Grid& grid = scene_.grid;
    context.output("pressure") = pressure_;
    context.output("gap") = solver_->gap();
    context.output("normal_displacement") = solver_->elastic_displacement();
    Field& mask = context.output("contact_mask");
    mask = (pressure_ > 0.0).cast<double>();
    const Field* friction =
        context.has_field("friction_coefficient") ? &context.field("friction_coefficient") : nullptr;
    Field& shear = context.output("shear_traction");
    // acts on the second body along +x (q = mu p in the sliding direction)
    if (friction)
        shear = traction_direction_ * (*friction) * pressure_;
    else
        shear = (traction_direction_ * settings_.friction) * pressure_;
    context.output("plastic_displacement") = solver_->plastic_displacement();

    std::vector<double> depths;
    for (int k = 0; k < settings_.layers; ++k) depths.push_back(solver_->depth(k));
    auto volume = [&](const char* name, const std::vector<Field>& layers) {
        VolumeField& out = context.volume_output(name);
        out.depths = depths;
        out.layers = layers;
    };
    for (int c = 0; c < 6; ++c) volume(kPlasticStrainNames[c], state_.plastic_strain[static_cast<std::size_t>(c)]);
    volume("equivalent_plastic_strain", state_.equivalent_plastic_strain);
    volume("von_mises", solver_->von_mises());
    bool stress_wanted = false;
    for (const char* name : kStressFieldNames) stress_wanted = stress_wanted || context.wanted(name);
    if (stress_wanted) {  // the surface stress for a layer model, only when something reads it
        numerics::SamSettings settings = settings_;
        settings.friction_field = friction;
        solver_->surface_stress(pressure_, settings, surface_stress_);
        for (int c = 0; c < 6; ++c) {
            VolumeField& out = context.volume_output(kStressFieldNames[c]);
            out.depths = {0.0};
            out.layers.assign(1, surface_stress_[static_cast<std::size_t>(c)]);
        }
    }

    const long points = result.contact.contact_points;
    const double area = static_cast<double>(points) * grid.cell_area();
    context.set_scalar("load", result.contact.load);
    context.set_scalar("max_pressure", pressure_.maxCoeff());
    context.set_scalar("mean_pressure", area > 0.0 ? result.contact.load / area : 0.0);
    context.set_scalar("contact_area", area);
    context.set_scalar("contact_fraction", static_cast<double>(points) / static_cast<double>(grid.size()));
    context.set_scalar("approach", result.contact.approach);
    context.set_scalar("iterations", result.contact.iterations);
    context.set_scalar("residual", result.contact.residual);
    context.set_scalar("max_equivalent_plastic_strain", result.max_equivalent_plastic_strain);
    context.set_scalar("depth_max_equivalent_plastic_strain", result.depth_of_max);
    context.set_scalar("residual_depth", result.residual_depth);
    context.set_scalar("plastic_iterations", result.plastic_iterations);
    context.set_scalar("contact_iterations", result.contact_iterations);
    context.set_scalar("yield_residual", result.yield_residual);
    context.set_scalar("elastic_yield_ratio", solver_->elastic_yield_ratio());
    double max_von_mises = 0.0;
    for (const auto& layer : solver_->von_mises()) max_von_mises = std::max(max_von_mises, layer.maxCoeff());
    context.set_scalar("max_von_mises", max_von_mises);
    context.set_scalar("removed_cuboids", static_cast<double>(removed_cuboids_));
}

}  // namespace
}  // namespace tribosim::contact_sam

TRIBOSIM_PLUGIN(tribosim::contact_sam::SamContact, "sam", "1.0.0",
                "elastic-plastic contact: Polonsky-Keer + eigenstrain cuboids, Swift hardening, return mapping (SAM)")
