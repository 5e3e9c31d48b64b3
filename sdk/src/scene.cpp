#include <algorithm>
#include <stdexcept>

#include "tribosim/kinds.hpp"
#include "tribosim/scene.hpp"

namespace tribosim {

std::string to_string(Boundary boundary) {
    switch (boundary) {
        case Boundary::non_periodic: return "non_periodic";
        case Boundary::periodic: return "periodic";
        case Boundary::line_contact: return "line_contact";
    }
    return "unknown";
}

Boundary boundary_from_string(const std::string& text) {
    if (text == "non_periodic") return Boundary::non_periodic;
    if (text == "periodic") return Boundary::periodic;
    if (text == "line_contact") return Boundary::line_contact;
    throw std::invalid_argument("unknown boundary '" + text + "' (non_periodic, periodic, line_contact)");
}

double VolumeField::max() const {
    return argmax().value;
}

VolumeField::Location VolumeField::argmax() const {
    Location best{-std::numeric_limits<double>::infinity(), 0, 0, 0};
    for (int k = 0; k < nz(); ++k) {
        Eigen::Index i = 0, j = 0;
        if (layers[k].size() == 0) continue;
        double v = layers[k].maxCoeff(&i, &j);
        if (v > best.value) best = {v, static_cast<int>(i), static_cast<int>(j), k};
    }
    return best;
}

double Scene::composite_modulus() const {
    double compliance = 0.0;
    for (const auto& body : bodies) compliance += 1.0 / body.material.plane_strain_modulus();
    return 1.0 / compliance;
}

int Scene::body_index(const std::string& name) const {
    for (int index = 0; index < 2; ++index)
        if (bodies[index].name == name) return index;
    throw std::out_of_range("no body named '" + name + "'");
}

Plugin::~Plugin() = default;
NodeContext::~NodeContext() = default;
std::optional<std::string> ProcessNode::skip_reason(const NodeContext&) const {
    return std::nullopt;
}

const std::vector<std::string>& plugin_kinds() {
    static const std::vector<std::string> kinds{"surface",  "contact",        "stress",          "thermal",
                                                "friction", "wear",           "criterion",       "hardness_profile",
                                                "growth",   "layer_material", "wear_coefficient"};
    return kinds;
}

bool implements_kind(const Plugin& plugin, const std::string& kind) {
    const Plugin* p = &plugin;
    if (kind == "surface") return dynamic_cast<const SurfaceModel*>(p) != nullptr;
    if (kind == "contact") return dynamic_cast<const ContactModel*>(p) != nullptr;
    if (kind == "stress") return dynamic_cast<const StressModel*>(p) != nullptr;
    if (kind == "thermal") return dynamic_cast<const ThermalModel*>(p) != nullptr;
    if (kind == "friction") return dynamic_cast<const FrictionLaw*>(p) != nullptr;
    if (kind == "wear") return dynamic_cast<const WearLaw*>(p) != nullptr;
    if (kind == "criterion") return dynamic_cast<const Criterion*>(p) != nullptr;
    if (kind == "hardness_profile") return dynamic_cast<const HardnessProfile*>(p) != nullptr;
    if (kind == "growth") return dynamic_cast<const GrowthModel*>(p) != nullptr;
    if (kind == "layer_material") return dynamic_cast<const LayerMaterial*>(p) != nullptr;
    if (kind == "wear_coefficient") return dynamic_cast<const WearCoefficient*>(p) != nullptr;
    return false;
}

}  // namespace tribosim

namespace tribosim {
// Key functions: the type information of every interface lives in the sdk library only, so
// dynamic_cast works across plugin libraries.
SurfaceModel::~SurfaceModel() = default;
ContactModel::~ContactModel() = default;
StressModel::~StressModel() = default;
ThermalModel::~ThermalModel() = default;
FrictionLaw::~FrictionLaw() = default;
WearLaw::~WearLaw() = default;
Criterion::~Criterion() = default;
HardnessProfile::~HardnessProfile() = default;
GrowthModel::~GrowthModel() = default;
LayerMaterial::~LayerMaterial() = default;
WearCoefficient::~WearCoefficient() = default;
}  // namespace tribosim
