// friction.layer_balance: the layer-balance friction switch of Papers E/F (thesis eqs 3-11,
// 3-16, 3-17). Where the chemical reaction layer loses more per contact cycle (its plastic
// strain normal to the surface) than it can regrow outside the contact, it fails and the
// friction rises from mu_low to mu_high. Equations and choices: README.md.
#include <array>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "tribosim/numerics/field_statistics.hpp"
#include "tribosim/numerics/layer_growth.hpp"
#include "tribosim/numerics/layer_plasticity.hpp"
#include "tribosim/numerics/layer_source.hpp"
#include "tribosim/sdk.hpp"

namespace {

using namespace tribosim;

constexpr double kInfinity = std::numeric_limits<double>::infinity();

class LayerBalance final : public FrictionLaw {
public:
    static ParameterSchema schema() {
        return ParameterSchema()
            .node("growth", "growth", "growth law of the reaction layer, X(t, T) (eq. 2-4)")
            .node("layer_material", "layer_material",
                  "properties of the layer E(p, T), sigma_y(p, T), nu (none: the layer_* constants)", false)
            .number("layer_youngs_modulus", "Pa",
                    "Young's modulus of the layer without `layer_material` (0: not given)", 0.0, Range{0.0})
            .number("layer_poisson_ratio", "1",
                    "Poisson ratio of the layer without `layer_material` (Table 3-2: 0.3; with it: the material's)",
                    0.3, Range{-1.0, 0.5, true})
            .number("layer_yield_stress", "Pa",
                    "von Mises yield stress of the layer without `layer_material` (0: not given)", 0.0, Range{0.0})
            .number("balance_thickness", "m",
                    "thickness h_balance of the chemically balanced layer (Table 3-1: 100 nm)", std::nullopt,
                    Range{0.0, kInfinity, true})
            .number("track_length", "m", "length of the wear track s_track (one revolution, 2 pi R_track)",
                    std::nullopt, Range{0.0, kInfinity, true})
            .number("apparent_contact_length", "m",
                    "apparent contact length a along the sliding direction x (0: the extent along x of the contact "
                    "mask, in every pass)",
                    0.0, Range{0.0})
            .number("bath_temperature", "K",
                    "temperature at which the layer grows outside the contact (0: the bulk temperature of `body`)", 0.0,
                    Range{0.0})
            .number("mu_low", "1", "friction coefficient where the layer keeps its balance (boundary lubrication)", 0.1,
                    Range{0.0})
            .number("mu_high", "1", "friction coefficient where the layer is worn through (dry sliding)", 0.4,
                    Range{0.0})
            .body("body", "the body that carries the layer; its material is the bulk of eq. 3-13")
            .number("layer_friction", "1", "friction coefficient of the traction on the layer, tau_x = mu p (eq. 3-15)",
                    0.1, Range{0.0})
            .string("form", "stress state of the layer: the thesis's superposition or thin-film equilibrium", "thesis",
                    {"thesis", "thin_film"})
            .string("growth_allowance",
                    "regrowth per cycle: from zero, K sqrt(t_gr) (thesis), or on the balanced layer, "
                    "h - sqrt(h^2 - K^2 t_gr)",
                    "from_zero", {"from_zero", "on_layer"})
            .string("mode",
                    "coupled: reads the contact and stress of the same pass (run it in a coupled group); lagged: "
                    "those of the previous increment",
                    "coupled", {"coupled", "lagged"});
    }

    void configure(const Params& params, const Scene& scene) override {
        growth_ = &params.node<GrowthModel>("growth");
        layer_.configure(params);
        balance_thickness_ = params.number("balance_thickness");
        track_length_ = params.number("track_length");
        contact_length_ = params.number("apparent_contact_length");
        low_friction_ = params.number("mu_low");
        high_friction_ = params.number("mu_high");
        if (high_friction_ < low_friction_)
            throw ParameterError("mu_high", "must not be below mu_low (failure of the layer raises friction)");
        layer_friction_ = params.number("layer_friction");
        form_ = numerics::layer_stress_form_from_string(params.string("form"));
        allowance_ = params.string("growth_allowance") == "on_layer" ? numerics::GrowthAllowance::on_existing_layer
                                                                     : numerics::GrowthAllowance::from_zero;
        lagged_ = params.string("mode") == "lagged";

        const std::string& body = params.string("body");
        int index = 0;
        try {
            index = scene.body_index(body);
        } catch (const std::out_of_range&) {
            throw ParameterError("body", "no body named '" + body + "' in the scene");
        }
        const Material& bulk = scene.bodies[index].material;
        bulk_ = {bulk.youngs_modulus, bulk.poisson_ratio};
        if (!(bulk_.youngs_modulus > 0.0))
            throw SceneError("materials." + bulk.name + ".youngs_modulus", "the layer's bulk needs a Young's modulus");
        temperature_field_ = "temperature." + body;
        bath_temperature_ = params.number("bath_temperature");
        bath_temperature_key_ = "bath_temperature";
        if (bath_temperature_ == 0.0) {
            bath_temperature_ = scene.bodies[index].bulk_temperature;
            bath_temperature_key_ = "bodies." + body + ".bulk_temperature";
        }
        if (!(bath_temperature_ > 0.0))
            throw ParameterError("bath_temperature", "the growth temperature must be positive (absolute, K)");
        sliding_speed_ = scene.sliding_speed();
        if (!(std::abs(sliding_speed_) > 0.0))
            throw SceneError("bodies." + scene.bodies[1].name + ".speed",
                             "friction.layer_balance needs sliding (|V1 - V2| > 0): the layer grows for "
                             "(track_length - a) / |V1 - V2| between contacts (eq. 3-11)");
        grid_ = scene.grid;
        last_length_ = -1.0;
        if (contact_length_ > 0.0) strain_limit(contact_length_);  // bad track or growth input fails here
    }

    NodeIo io() const override {
        std::vector<std::string> inputs(kStressFieldNames.begin(), kStressFieldNames.end());
        inputs.insert(inputs.begin(), {"pressure", "contact_mask"});
        if (lagged_) {
            inputs.push_back(temperature_field_);
            return {.lagged_reads = inputs,
                    .writes = {"friction_coefficient", "layer_plastic_strain_zz", "layer_failed"}};
        }
        return {.reads = inputs,
                .optional_reads = {temperature_field_},
                .writes = {"friction_coefficient", "layer_plastic_strain_zz", "layer_failed"}};
    }

    void run(NodeContext& context) override {
        Field& friction = context.output("friction_coefficient");
        Field& strain = context.output("layer_plastic_strain_zz");
        Field& failed = context.output("layer_failed");
        failed.setZero();
        if (!inputs_present(context)) {  // first pass of a group, or the first lagged increment
            friction.setConstant(low_friction_);
            strain.setZero();
            set_scalars(context, low_friction_, 0.0, 0.0);
            return;
        }
        const Field& pressure = on_grid(context.field("pressure"), grid_, "pressure");
        const Field& mask = on_grid(context.field("contact_mask"), grid_, "contact_mask");
        const std::array<const Field*, 6> stress = surface_stress(context);
        const Field* temperature = context.has_field(temperature_field_)
                                       ? &on_grid(context.field(temperature_field_), grid_, temperature_field_)
                                       : nullptr;

        const double length = contact_length_ > 0.0 ? contact_length_ : mask_extent(mask);
        const double limit = strain_limit(length);

        std::size_t contact_cells = 0, switched_cells = 0;
        double weighted = 0.0, load = 0.0, max_indentation = 0.0;
        try {
            for (Eigen::Index c = 0; c < pressure.size(); ++c) {
                const double p = pressure(c);
                if (!numerics::in_contact(mask(c)) || !(p > 0.0)) {
                    friction(c) = low_friction_;
                    strain(c) = 0.0;
                    continue;
                }
                const numerics::StressTensor bulk_stress{(*stress[0])(c), (*stress[1])(c), (*stress[2])(c),
                                                         (*stress[3])(c), (*stress[4])(c), (*stress[5])(c)};
                const double t = temperature != nullptr ? (*temperature)(c) : bath_temperature_;
                const LayerProperties layer = layer_.properties(p, t);
                const numerics::LayerState state =
                    numerics::layer_return(bulk_stress, p, layer_friction_ * p, 0.0, bulk_, layer, form_);
                strain(c) = state.plastic_strain_zz;
                const bool switched = !(std::abs(state.plastic_strain_zz) < limit);  // eq. 3-17
                friction(c) = switched ? high_friction_ : low_friction_;
                failed(c) = switched ? 1.0 : 0.0;
                ++contact_cells;
                if (switched) ++switched_cells;
                weighted += friction(c) * p;
                load += p;
                max_indentation =
                    std::max(max_indentation, numerics::layer_indentation(state.plastic_strain_zz, balance_thickness_));
            }
        } catch (const std::invalid_argument& error) {  // E <= 0 or nu outside (-1, 0.5) from the material
            throw InputError(layer_.key(), error.what());
        }
        const double mean = load > 0.0 ? weighted / load : low_friction_;  // sum mu p / sum p
        set_scalars(context, mean,
                    contact_cells > 0 ? static_cast<double>(switched_cells) / static_cast<double>(contact_cells) : 0.0,
                    max_indentation);
    }

private:
    // eq. 3-16 for apparent contact length `length` (eq. 3-11), cached while the length is unchanged.
    double strain_limit(double length) {
        if (length == last_length_) return last_limit_;
        if (!(track_length_ > length))
            throw ParameterError("track_length", "the track (" + std::to_string(track_length_) +
                                                     " m) must be longer than the apparent contact (" +
                                                     std::to_string(length) + " m)");
        const double time = numerics::growth_time(track_length_, length, sliding_speed_);
        double allowance = 0.0;
        try {
            allowance = numerics::growth_allowance(*growth_, allowance_, time, bath_temperature_, balance_thickness_);
        } catch (const std::invalid_argument& error) {
            throw ParameterError("growth", error.what());
        } catch (const InputError& error) {
            if (error.where() != "temperature") throw;
            // the growth law refuses the growth temperature: name the key that set it
            if (bath_temperature_key_ == "bath_temperature") throw ParameterError("bath_temperature", error.message());
            throw SceneError(bath_temperature_key_, error.message());
        }
        last_length_ = length;
        last_limit_ = numerics::strain_allowance(allowance, balance_thickness_);
        growth_time_ = time;
        return last_limit_;
    }

    bool inputs_present(const NodeContext& context) const {
        if (!context.has_field("pressure") || !context.has_field("contact_mask")) return false;
        for (const char* name : kStressFieldNames)
            if (!context.has_volume(name)) return false;
        return true;
    }

    // Extent along x (the sliding direction) of the cells in contact, m.
    double mask_extent(const Field& mask) const {
        int first = -1, last = -1;
        for (int i = 0; i < grid_.nx; ++i)
            for (int j = 0; j < grid_.ny; ++j)
                if (numerics::in_contact(mask(i, j))) {
                    if (first < 0) first = i;
                    last = i;
                    break;
                }
        return first < 0 ? 0.0 : (last - first + 1) * grid_.dx;
    }

    void set_scalars(NodeContext& context, double mean, double switched, double indentation) const {
        context.set_scalar("mean_friction", mean);
        context.set_scalar("switched_fraction", switched);
        context.set_scalar("max_layer_indentation", indentation);
        if (last_length_ < 0.0) return;  // a from the mask, before the contact exists
        context.set_scalar("strain_limit", last_limit_);
        context.set_scalar("growth_time", growth_time_);
        context.set_scalar("contact_length", last_length_);
    }

    const GrowthModel* growth_ = nullptr;
    numerics::LayerSource layer_;  // the layer_material node or the layer_* constants
    numerics::IsotropicElasticity bulk_;
    numerics::LayerStressForm form_ = numerics::LayerStressForm::thesis;
    numerics::GrowthAllowance allowance_ = numerics::GrowthAllowance::from_zero;
    bool lagged_ = false;
    double balance_thickness_ = 0.0, track_length_ = 0.0, contact_length_ = 0.0;
    double bath_temperature_ = 0.0, sliding_speed_ = 0.0;
    std::string bath_temperature_key_;  // where the growth temperature comes from, for messages
    double low_friction_ = 0.1, high_friction_ = 0.4, layer_friction_ = 0.1;
    std::string temperature_field_;
    Grid grid_;
    double last_length_ = -1.0, last_limit_ = 0.0, growth_time_ = 0.0;
};

}  // namespace

TRIBOSIM_PLUGIN(LayerBalance, "layer_balance", "1.0.0",
                "layer-balance friction switch: mu_high where the layer's plastic thinning per cycle exceeds its "
                "regrowth (Papers E/F)")
