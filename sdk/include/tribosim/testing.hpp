#pragma once
// Unit-testing a plugin without the kernel: an in-memory NodeContext (fields and scalars live in
// maps, loop state is set directly) and access to the plugin linked into the test executable
// through its exported entry point, exactly as the kernel's loader reaches it.
//
// Link the test with tribosim::testing and, for a ready-made Catch2 main, tribosim::test_main
// (tribosim_add_plugin_test does both). This header needs no test framework.
#include <cstdint>
#include <map>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "tribosim/sdk.hpp"

namespace tribosim::testing {

class TestContext : public NodeContext {
public:
    explicit TestContext(Scene scene) : scene_(std::move(scene)) {}

    const Scene& scene() const override { return scene_; }
    bool has_field(const std::string& name) const override { return fields.count(name) != 0; }
    const Field& field(const std::string& name) const override;
    Field& output(const std::string& name) override;
    bool has_volume(const std::string& name) const override { return volumes.count(name) != 0; }
    const VolumeField& volume(const std::string& name) const override;
    VolumeField& volume_output(const std::string& name) override { return volumes[name]; }

    double load() const override { return load_value; }
    double sliding_increment() const override { return sliding_increment_value; }
    double sliding_distance() const override { return sliding_distance_value; }
    double time() const override { return time_value; }
    double time_step() const override { return time_step_value; }
    int increment() const override { return increment_value; }
    int coupling_iteration() const override { return coupling_iteration_value; }

    void set_scalar(const std::string& quantity, double value) override { scalars[quantity] = value; }
    void report_convergence(int iterations_done, double final_residual, bool did_converge) override {
        iterations = iterations_done;
        residual = final_residual;
        converged = did_converge;
    }
    bool wanted(const std::string&) const override { return true; }
    void warn(const std::string& message) override { warnings.push_back(message); }
    void debug(const std::string&) override {}

    double scalar(const std::string& quantity) const;

    // ---- managed old state (NodeContext::at_increment_start, scalar_at_increment_start) ----
    // The test drives the increments as the kernel does: begin_increment(n) commits the current
    // fields and scalars as the old state of increment n; begin_coupling_iteration(k, io) is what
    // a coupled group does before it runs a node again (k > 0 restores what `io` accumulates).
    // Lagged reads here see `fields` as set by the test.
    const Field& at_increment_start(const std::string& name) const override;
    double scalar_at_increment_start(const std::string& quantity) const override;
    void begin_increment(int n);
    void begin_coupling_iteration(int iteration, const NodeIo& io);
    std::map<std::string, Field> start_fields;
    std::map<std::string, double> start_scalars;
    // ---- end of managed old state ----

    std::map<std::string, Field> fields;
    std::map<std::string, VolumeField> volumes;
    std::map<std::string, double> scalars;
    std::vector<std::string> warnings;
    double load_value = 0.0;
    double sliding_increment_value = 0.0;
    double sliding_distance_value = 0.0;
    double time_value = 0.0;
    double time_step_value = 0.0;
    int increment_value = 0;
    int coupling_iteration_value = 0;
    int iterations = -1;
    double residual = 0.0;
    bool converged = false;

private:
    Scene scene_;
    mutable Field zeros_;  // managed old state: a field absent at the start of the increment
};

// A scene of two bodies "upper" and "lower" on an nx-by-ny grid with spacing dx = dy.
Scene make_scene(int nx, int ny, double spacing, Boundary boundary, const Material& upper, const Material& lower);
Material steel();  // E = 210 GPa, nu = 0.3, K = 45 W/mK, rho = 7850 kg/m^3, c = 470 J/kgK

// Configure a plugin from (name, value) pairs, filling defaults from its schema like the kernel.
Params make_params(const ParameterSchema& schema, const std::map<std::string, ParamValue>& values);

}  // namespace tribosim::testing

namespace _autoaliases {
extern "C" const void* tribosim_plugin_info;
}

namespace tribosim::testing {

// The plugin whose objects are linked into this test executable, reached through its exported
// entry point (metadata, schema, factory) as the kernel's loader would.
inline const PluginInfo& linked_plugin_info() {
    using Entry = const PluginInfo* (*)();
    const auto entry = reinterpret_cast<Entry>(reinterpret_cast<std::intptr_t>(_autoaliases::tribosim_plugin_info));
    return *entry();
}

// Creates the linked plugin through its factory, not yet configured (for tests of configure()).
template <class Interface = ProcessNode>
std::unique_ptr<Interface> linked_plugin() {
    std::unique_ptr<Plugin> plugin = linked_plugin_info().create();
    auto* typed = dynamic_cast<Interface*>(plugin.get());
    if (typed == nullptr) throw std::logic_error("linked plugin does not implement the requested interface");
    plugin.release();
    return std::unique_ptr<Interface>(typed);
}

// The linked plugin's parameter schema, as the kernel validates against it.
inline const ParameterSchema& linked_schema() {
    return linked_plugin_info().schema();
}

// Creates the linked plugin and configures it with `values` (defaults filled from its schema).
template <class Interface = ProcessNode>
std::unique_ptr<Interface> configured_plugin(const std::map<std::string, ParamValue>& values, const Scene& scene) {
    std::unique_ptr<Interface> plugin = linked_plugin<Interface>();
    plugin->configure(make_params(linked_schema(), values), scene);
    return plugin;
}

}  // namespace tribosim::testing
