#include "sam.hpp"

#include <algorithm>
#include <cstdio>

namespace tribosim::contact_sam {

namespace {
std::string format(double value) {
    char buffer[32];
    std::snprintf(buffer, sizeof buffer, "%.4g", value);
    return buffer;
}
}  // namespace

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
    if (!complete) return;
    for (int c = 0; c < 6; ++c)
        start_state_.plastic_strain[static_cast<std::size_t>(c)] = context.volume(kPlasticStrainNames[c]).layers;
    start_state_.equivalent_plastic_strain = context.volume("equivalent_plastic_strain").layers;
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
        if (context.has_field("wear_depth." + body.name)) heights -= context.field("wear_depth." + body.name);
    }
    if (!any_height) throw InputError("nodes", "contact.sam needs a surface (height.<body>) for at least one body");
    separation_ = heights.maxCoeff() - heights;

    numerics::SamSettings settings = settings_;
    settings.friction_field = context.has_field("friction_coefficient") ? &context.field("friction_coefficient") : nullptr;
    state_ = start_state_;
    const double load = context.load();
    if (!(load >= 0.0) || !std::isfinite(load)) throw InputError("loop.load", "contact.sam needs a load >= 0 N");
    if (pressure_.rows() != grid.nx || pressure_.cols() != grid.ny) pressure_ = grid.zeros();
    const numerics::SamResult result = solver_->solve(separation_, start_load_, load, settings, state_, pressure_);

    if (!result.converged && result.strain_limit_exceeded && !allow_beyond_validity_) {
        const std::string message = "equivalent plastic strain exceeds the validity limit " + format(validity_limit_) +
                                    " of the semi-analytical method (small-strain eigenstrains; thesis sec. 3.1)";
        context.report_convergence(result.plastic_iterations, result.max_equivalent_plastic_strain, false);
        throw ConvergenceError("contact.sam: " + message + "; set allow_beyond_validity to continue",
                               result.plastic_iterations, result.max_equivalent_plastic_strain);
    }
    if (!result.converged) {
        const double residual = result.strain_limit_exceeded ? result.max_equivalent_plastic_strain
                                : result.failure.find("plasticity") != std::string::npos ? result.yield_residual
                                : result.failure.find("settle") != std::string::npos ? result.contact_change
                                                                                      : result.contact.residual;
        context.report_convergence(result.plastic_iterations, residual, false);
        throw ConvergenceError("contact.sam: " + result.failure + " (residual " + format(residual) + ", " +
                                   std::to_string(result.plastic_iterations) + " plastic iterations, " +
                                   std::to_string(result.contact_iterations) + " contact solves)",
                               result.plastic_iterations, residual);
    }
    if (result.max_equivalent_plastic_strain > validity_limit_) {
        const std::string message = "equivalent plastic strain " + format(result.max_equivalent_plastic_strain) +
                                    " exceeds the validity limit " + format(validity_limit_) +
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
    if (result.zone_at_edge)
        context.warn("the plastic zone reaches the grid edge: enlarge the grid");
    if (!result.plastic)
        context.debug("elastic: max von Mises / yield stress = " + format(solver_->elastic_yield_ratio()) +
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
    const Field* friction = context.has_field("friction_coefficient") ? &context.field("friction_coefficient") : nullptr;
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
}

}  // namespace tribosim::contact_sam

TRIBOSIM_PLUGIN(tribosim::contact_sam::SamContact, "sam", "1.0.0",
                "elastic-plastic contact: Polonsky-Keer + eigenstrain cuboids, Swift hardening, return mapping (SAM)")
