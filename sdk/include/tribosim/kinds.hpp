#pragma once
// The stable interfaces, one per plugin kind. Each contract says what the kind reads and
// writes (names in node.hpp). All quantities SI. Each interface names its kind once
// (`kind_name`): TRIBOSIM_PLUGIN derives the plugin's full name "<kind>.<name>" from it.
#include <string>
#include <string_view>
#include <vector>

#include "tribosim/node.hpp"

namespace tribosim {

// surface: adds height.<body> (m). Phase::setup unless it depends on loop state.
class SurfaceModel : public ProcessNode {
public:
    ~SurfaceModel() override;
    static constexpr std::string_view kind_name = "surface";
    Phase phase() const override { return Phase::setup; }
};

// contact: reads height.<both bodies>, optionally wear_depth.<body>, plastic_displacement,
// friction_coefficient; writes pressure, gap, normal_displacement, contact_mask,
// shear_traction (and plastic_displacement for a hardness-capped or elastic-plastic solver).
// Scalars: load, max_pressure, mean_pressure, contact_area, contact_fraction, approach,
// contact_width, iterations, residual.
class ContactModel : public ProcessNode {
public:
    ~ContactModel() override;
    static constexpr std::string_view kind_name = "contact";
};

// stress: reads pressure (and shear_traction); writes stress.* and von_mises volumes.
class StressModel : public ProcessNode {
public:
    ~StressModel() override;
    static constexpr std::string_view kind_name = "stress";
};

// thermal: reads heat sources from pressure, friction_coefficient and the body speeds;
// writes temperature.<body>, partition_factor, heat_flux.
class ThermalModel : public ProcessNode {
public:
    ~ThermalModel() override;
    static constexpr std::string_view kind_name = "thermal";
};

// friction: reads temperatures and/or layer state; writes friction_coefficient.
class FrictionLaw : public ProcessNode {
public:
    ~FrictionLaw() override;
    static constexpr std::string_view kind_name = "friction";
};

// wear: reads pressure (strains, temperatures) and the sliding increment; accumulates
// wear_depth.<body> (NodeIo::accumulates: add this increment's depth to output(); lagged-read by
// contact, which sees the value at the start of the increment).
class WearLaw : public ProcessNode {
public:
    ~WearLaw() override;
    static constexpr std::string_view kind_name = "wear";
};

// criterion: reads fields; scalars `failed` (0/1) and `margin` (>0 safe, <0 failed).
class Criterion : public ProcessNode {
public:
    ~Criterion() override;
    static constexpr std::string_view kind_name = "criterion";
};

// hardness_profile: hardness and yield stress against depth below the surface.
class HardnessProfile : public ServicePlugin {
public:
    ~HardnessProfile() override;
    static constexpr std::string_view kind_name = "hardness_profile";
    virtual double hardness(double depth) const = 0;      // Pa at depth (m)
    virtual double yield_stress(double depth) const = 0;  // Pa at depth (m)
};

// growth: thickness of a reaction layer grown for `time` at `temperature`.
class GrowthModel : public ServicePlugin {
public:
    ~GrowthModel() override;
    static constexpr std::string_view kind_name = "growth";
    virtual double thickness(double time, double temperature) const = 0;  // m
    // time to grow from zero to `thickness` at `temperature` (inverse of thickness()), s
    virtual double time_to_grow(double thickness, double temperature) const = 0;
};

// layer_material: properties of the chemical layer at pressure and temperature.
// The yield stress of the layer at a hydrostatic pressure p_h = -tr(sigma)/3 (compression
// positive) is yield_stress + hydrostatic_yield_slope * p_h: a pressure-dependent yield in the
// contact pressure is evaluated by the material (slope 0), one in p_h by the consumer at the
// layer's stress state (numerics/layer_plasticity.hpp).
struct LayerProperties {
    double youngs_modulus = 0.0;           // Pa
    double yield_stress = 0.0;             // Pa
    double poisson_ratio = 0.0;            // -
    double hydrostatic_yield_slope = 0.0;  // - (d yield_stress / d p_h)
};
class LayerMaterial : public ServicePlugin {
public:
    ~LayerMaterial() override;
    static constexpr std::string_view kind_name = "layer_material";
    virtual LayerProperties properties(double pressure, double temperature) const = 0;
};

// wear_coefficient: a local wear coefficient k(p, T, mu) in m^2/N for wear laws of the Archard
// shape (dh = k p dS), referenced by such a law through a `node` parameter (wear.archard's
// `coefficient_node`). The referencing node reads the fields listed by reads() and passes its
// own context to evaluate(), which must only read those fields and "pressure".
class WearCoefficient : public ServicePlugin {
public:
    ~WearCoefficient() override;
    static constexpr std::string_view kind_name = "wear_coefficient";
    virtual std::vector<std::string> reads() const { return {}; }
    // Fills `coefficient` (grid-shaped, m^2/N) for the current state of `context`.
    virtual void evaluate(const NodeContext& context, Field& coefficient) const = 0;
};

// The kind names as used in plugin names ("contact.polonsky_keer") and PluginInfo::kind.
const std::vector<std::string>& plugin_kinds();
// Whether `plugin` implements the interface of `kind`.
bool implements_kind(const Plugin& plugin, const std::string& kind);

}  // namespace tribosim
