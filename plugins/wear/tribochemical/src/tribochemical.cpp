// wear.tribochemical: tribo-chemical mild wear (thesis Ch. 4.4 eqs 4-3, 4-4; Paper G eqs 5-8;
// Paper H eqs 6-10). Each contact instance indents the reaction layer plastically by
// delta = -eps^layer_pl,zz h_balance; the layer is rebuilt from the bulk, so the bulk loses the
// base material contained in the removed top delta of the layer, h_inst. One instance per
// micro-contact length l gives K = h_inst / l and the height loss K ds per sliding increment.
// Equations, the choice of the base-material profile and the checks: README.md.
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "tribosim/numerics/field_statistics.hpp"
#include "tribosim/numerics/layer_plasticity.hpp"
#include "tribosim/numerics/layer_source.hpp"
#include "tribosim/numerics/tribochemical_wear.hpp"
#include "tribosim/numerics/wear_distribution.hpp"
#include "tribosim/sdk.hpp"

namespace {

using namespace tribosim;

constexpr double kInfinity = std::numeric_limits<double>::infinity();

class TribochemicalWear final : public WearLaw {
public:
    static ParameterSchema schema() {
        return ParameterSchema()
            .body("body", "the body that carries the layer and loses the base material; its material is the bulk")
            .number("split", "1", "fraction of the worn volume given to `body`; the rest goes to the other body", 1.0,
                    Range{0.0, 1.0})
            .number("track_length", "m", "track length over which a moving body's wear is spread (0: grid length)", 0.0,
                    Range{0.0})
            .node("layer_material", "layer_material",
                  "properties of the layer E(p, T), sigma_y(p, T), nu (none: the layer_* constants)", false)
            .number("layer_youngs_modulus", "Pa",
                    "Young's modulus of the layer without `layer_material` (0: not given)", 0.0, Range{0.0})
            .number("layer_poisson_ratio", "1",
                    "Poisson ratio of the layer without `layer_material` (Paper H l.3051: 0.3; with it: the "
                    "material's)",
                    0.3, Range{-1.0, 0.5, true})
            .number("layer_yield_stress", "Pa",
                    "von Mises yield stress of the layer without `layer_material` (0: not given)", 0.0, Range{0.0})
            .number("balance_thickness", "m", "thickness h_balance of the chemically balanced layer (Paper G/H: 70 nm)",
                    std::nullopt, Range{0.0, kInfinity, true})
            .number("layer_friction", "1", "friction coefficient of the traction on the layer, tau_x = mu p (eq. 3-15)",
                    0.1, Range{0.0})
            .string("stress_form", "stress state of the layer: the thesis's superposition or thin-film equilibrium",
                    "thesis", {"thesis", "thin_film"})
            .string("profile",
                    "base-material fraction f(z) of the layer: Paper H eq. 6 sign-corrected, Paper G eq. 5 (nm), or "
                    "the table profile_depths / profile_fractions",
                    "paper_h_corrected", {"paper_h_corrected", "paper_g", "table"})
            .number_list("profile_depths", "m", "depths below the top of the layer of the table profile (first 0)",
                         std::vector<double>{}, Range{0.0})
            .number_list("profile_fractions", "1", "base-material volume fraction at profile_depths",
                         std::vector<double>{})
            .string("form",
                    "height lost per contact instance: integral h = int_0^delta f dz, or literal h = W_perc(delta) "
                    "delta with W_perc = F(delta) / h_balance (eq. 4-3 as printed)",
                    "integral", {"integral", "literal"})
            .number("characteristic_length", "m",
                    "characteristic length l of eq. 4-3 (0: the mean length along x of the runs of contact cells, "
                    "every pass)",
                    0.0, Range{0.0});
    }

    void configure(const Params& params, const Scene& scene) override {
        layer_.configure(params);
        balance_thickness_ = params.number("balance_thickness");
        layer_friction_ = params.number("layer_friction");
        stress_form_ = numerics::layer_stress_form_from_string(params.string("stress_form"));
        height_form_ = numerics::instance_height_form_from_string(params.string("form"));
        characteristic_length_ = params.number("characteristic_length");
        configure_profile(params);

        const std::string& body = params.string("body");
        shares_ = numerics::wear_shares(scene, body, params.number("split"));
        const int index = scene.body_index(body);  // wear_shares has checked the name
        const Material& bulk = scene.bodies[index].material;
        bulk_ = {bulk.youngs_modulus, bulk.poisson_ratio};
        if (!(bulk_.youngs_modulus > 0.0))
            throw SceneError("materials." + bulk.name + ".youngs_modulus", "the layer's bulk needs a Young's modulus");
        temperature_field_ = "temperature." + body;
        bulk_temperature_ = scene.bodies[index].bulk_temperature;
        grid_ = scene.grid;
        track_length_ = params.number("track_length");
        if (track_length_ == 0.0) track_length_ = grid_.length_x();
        if (track_length_ < grid_.length_x())
            throw ParameterError("track_length", "must not be shorter than the grid along x");
        indentation_ = grid_.zeros();
        rate_ = grid_.zeros();
    }

    NodeIo io() const override {
        std::vector<std::string> inputs(kStressFieldNames.begin(), kStressFieldNames.end());
        inputs.insert(inputs.begin(), {"pressure", "contact_mask"});
        NodeIo io{.reads = inputs,
                  .optional_reads = {temperature_field_},
                  .writes = {"layer_indentation", "tribochemical_wear_rate", "tribochemical_specific_wear_rate"}};
        for (const auto& share : shares_) io.accumulates.push_back(share.field);
        return io;
    }

    void run(NodeContext& context) override {
        const Field& pressure = on_grid(context.field("pressure"), grid_, "pressure");
        const Field& mask = on_grid(context.field("contact_mask"), grid_, "contact_mask");
        const std::array<const Field*, 6> stress = surface_stress(context);
        const Field* temperature = context.has_field(temperature_field_)
                                       ? &on_grid(context.field(temperature_field_), grid_, temperature_field_)
                                       : nullptr;
        Field& indentation_out = context.output("layer_indentation");
        Field& rate_out = context.output("tribochemical_wear_rate");
        Field& coefficient_out = context.output("tribochemical_specific_wear_rate");

        const numerics::ChordStatistics chords = numerics::contact_chords_along_x(mask, grid_.dx, grid_.periodic_x());
        const double length = characteristic_length_ > 0.0 ? characteristic_length_ : chords.mean_length;

        // h_inst per contact cell (eq. 4-3 numerator); K = h_inst / l below
        std::size_t contact_cells = 0;
        double indentation_sum = 0.0, max_indentation = 0.0, height_sum = 0.0;
        try {
            for (Eigen::Index c = 0; c < pressure.size(); ++c) {
                const double p = pressure(c);
                if (!numerics::in_contact(mask(c)) || !(p > 0.0)) {
                    indentation_(c) = 0.0;
                    rate_(c) = 0.0;
                    continue;
                }
                const numerics::StressTensor bulk_stress{(*stress[0])(c), (*stress[1])(c), (*stress[2])(c),
                                                         (*stress[3])(c), (*stress[4])(c), (*stress[5])(c)};
                const double t = temperature != nullptr ? (*temperature)(c) : bulk_temperature_;
                const LayerProperties layer = layer_.properties(p, t);
                const numerics::LayerState state =
                    numerics::layer_return(bulk_stress, p, layer_friction_ * p, 0.0, bulk_, layer, stress_form_);
                // the layer cannot lose more than its thickness in one instance
                const double delta = std::min(numerics::layer_indentation(state.plastic_strain_zz, balance_thickness_),
                                              balance_thickness_);
                indentation_(c) = delta;
                rate_(c) = numerics::instance_height(profile_, delta, balance_thickness_, height_form_);
                ++contact_cells;
                indentation_sum += delta;
                max_indentation = std::max(max_indentation, delta);
                height_sum += rate_(c);
            }
        } catch (const std::invalid_argument& error) {  // E <= 0 or nu outside (-1, 0.5) from the material
            throw InputError(layer_.key(), error.what());
        }
        if (contact_cells == 0 || !(length > 0.0)) {
            // nothing in contact (l = 0): no contact instance, no wear, K = k = 0
            if (contact_cells == 0) context.warn("no cell in contact: zero tribo-chemical wear in this increment");
            rate_.setZero();
            height_sum = 0.0;
        } else {
            rate_ /= length;  // K = h_inst / l (eq. 4-3)
        }
        indentation_out = indentation_;
        rate_out = rate_;
        // k = K / p (Paper G eq. 7), zero outside the contact
        coefficient_out = (pressure.array() > 0.0).select(rate_.array() / pressure.array().max(1e-300), 0.0);

        const double sliding = context.sliding_increment();
        double max_depth = 0.0;
        for (const auto& share : shares_) {
            Field& depth = context.output(share.field);  // the depth at the start of the increment
            numerics::add_wear(depth, rate_, share.fraction * sliding, share, track_length_, grid_, line_);  // eq. 4-4
            max_depth = std::max(max_depth, depth.maxCoeff());
        }
        const double wear_rate = contact_cells > 0 && length > 0.0 ? height_sum / length * grid_.cell_area() : 0.0;
        const double volume = context.scalar_at_increment_start("wear_volume") + wear_rate * sliding;
        const double load = context.load(), distance = context.sliding_distance();
        // integral of F ds: with a load ramp, k over the run is W / integral F ds, not W / (F s)
        const double load_distance = context.scalar_at_increment_start("load_distance") + load * sliding;
        context.set_scalar("wear_volume", volume);
        context.set_scalar("load_distance", load_distance);
        context.set_scalar("load_weighted_specific_wear_rate", load_distance > 0.0 ? volume / load_distance : 0.0);
        context.set_scalar("wear_rate", wear_rate);  // dW/ds = sum K dA
        context.set_scalar("specific_wear_rate", load > 0.0 && distance > 0.0 ? volume / (load * distance) : 0.0);
        context.set_scalar("characteristic_length", contact_cells > 0 ? length : 0.0);
        context.set_scalar("contact_chords", static_cast<double>(chords.runs));
        context.set_scalar("mean_indentation",
                           contact_cells > 0 ? indentation_sum / static_cast<double>(contact_cells) : 0.0);
        context.set_scalar("max_indentation", max_indentation);
        context.set_scalar("max_wear_depth", max_depth);
    }

private:
    void configure_profile(const Params& params) {
        const std::string& name = params.string("profile");
        const auto& depths = params.number_list("profile_depths");
        const auto& fractions = params.number_list("profile_fractions");
        if (name != "table") {
            if (!depths.empty() || !fractions.empty())
                throw ParameterError(depths.empty() ? "profile_fractions" : "profile_depths",
                                     "given with profile '" + name + "'; set profile to \"table\" to use it");
            profile_ = numerics::base_material_profile_preset(name);
            try {
                profile_.check(balance_thickness_);  // the presets' fractions leave [0, 1] in thick layers
            } catch (const std::invalid_argument& error) {
                throw ParameterError("profile", std::string(error.what()) + " (balance_thickness " +
                                                    format_number(balance_thickness_) + " m)");
            }
            return;
        }
        try {
            profile_ = numerics::BaseMaterialProfile::table(depths, fractions);
        } catch (const std::invalid_argument& error) {
            throw ParameterError("profile_depths", error.what());
        }
        try {
            profile_.check(balance_thickness_);
        } catch (const std::invalid_argument& error) {
            // a profile that is short names the depths, a fraction outside [0, 1] the fractions
            throw ParameterError(profile_.covered_depth() < balance_thickness_ ? "profile_depths" : "profile_fractions",
                                 error.what());
        }
    }

    numerics::LayerSource layer_;  // the layer_material node or the layer_* constants
    numerics::IsotropicElasticity bulk_;
    numerics::LayerStressForm stress_form_ = numerics::LayerStressForm::thesis;
    numerics::InstanceHeightForm height_form_ = numerics::InstanceHeightForm::integral;
    numerics::BaseMaterialProfile profile_;
    double balance_thickness_ = 0.0, layer_friction_ = 0.1, characteristic_length_ = 0.0;
    double bulk_temperature_ = 0.0, track_length_ = 0.0;
    std::string temperature_field_;
    std::vector<numerics::WearShare> shares_;
    Grid grid_;
    Field indentation_, rate_, line_;  // work arrays: delta (m), h_inst then K (1), a moving body's line sums
};

}  // namespace

TRIBOSIM_PLUGIN(TribochemicalWear, "tribochemical", "1.0.0",
                "tribo-chemical mild wear: the base material in the plastically removed top of the reaction layer, "
                "h = (h_inst / l) ds (Ch. 4.4, Papers G/H)")
