#include "tribosim/testing.hpp"

#include <stdexcept>

namespace tribosim::testing {

const Field& TestContext::field(const std::string& name) const {
    auto it = fields.find(name);
    if (it == fields.end()) throw std::out_of_range("test context has no field '" + name + "'");
    return it->second;
}

Field& TestContext::output(const std::string& name) {
    auto it = fields.find(name);
    if (it == fields.end()) it = fields.emplace(name, scene_.grid.zeros()).first;
    return it->second;
}

const VolumeField& TestContext::volume(const std::string& name) const {
    auto it = volumes.find(name);
    if (it == volumes.end()) throw std::out_of_range("test context has no volume '" + name + "'");
    return it->second;
}

double TestContext::scalar(const std::string& quantity) const {
    auto it = scalars.find(quantity);
    if (it == scalars.end()) throw std::out_of_range("test context has no scalar '" + quantity + "'");
    return it->second;
}

// ---- managed old state ----
const Field& TestContext::at_increment_start(const std::string& name) const {
    auto it = start_fields.find(name);
    if (it != start_fields.end()) return it->second;
    if (zeros_.rows() != scene_.grid.nx || zeros_.cols() != scene_.grid.ny) zeros_ = scene_.grid.zeros();
    return zeros_;
}

double TestContext::scalar_at_increment_start(const std::string& quantity) const {
    auto it = start_scalars.find(quantity);
    return it == start_scalars.end() ? 0.0 : it->second;
}

void TestContext::begin_increment(int n) {
    increment_value = n;
    coupling_iteration_value = 0;
    start_fields = fields;
    start_scalars = scalars;
}

void TestContext::begin_coupling_iteration(int iteration, const NodeIo& io) {
    coupling_iteration_value = iteration;
    if (iteration == 0) return;
    for (const auto& name : io.accumulates) {
        if (auto it = start_fields.find(name); it != start_fields.end())
            fields[name] = it->second;
        else
            fields.erase(name);
    }
}
// ---- end of managed old state ----

Scene make_scene(int nx, int ny, double spacing, Boundary boundary, const Material& upper, const Material& lower) {
    Scene scene;
    scene.grid = Grid{nx, ny, spacing, spacing, boundary};
    scene.bodies[0].name = "upper";
    scene.bodies[0].material = upper;
    scene.bodies[1].name = "lower";
    scene.bodies[1].material = lower;
    return scene;
}

Material steel() {
    Material m;
    m.name = "steel";
    m.youngs_modulus = 210e9;
    m.poisson_ratio = 0.3;
    m.conductivity = 45.0;
    m.density = 7850.0;
    m.specific_heat = 470.0;
    return m;
}

Params make_params(const ParameterSchema& schema, const std::map<std::string, ParamValue>& values) {
    Params params;
    for (const auto& spec : schema.specs()) {
        auto it = values.find(spec.name);
        if (it != values.end()) {
            ParamValue value = it->second;
            if (spec.type == ParamType::number) {
                if (const auto* i = std::get_if<long long>(&value)) value = static_cast<double>(*i);
            }
            params.set(spec.name, value);
        } else if (!spec.required()) {
            params.set(spec.name, spec.default_value);
        }
    }
    for (const auto& [name, value] : values)
        if (!schema.find(name)) throw std::invalid_argument("parameter not in schema: " + name);
    return params;
}

}  // namespace tribosim::testing
