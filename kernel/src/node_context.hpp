#pragma once
// The kernel's implementation of the plugin-facing NodeContext: access to the store checked
// against the node's declared io(), loop state, scalars, convergence reports, warnings.
#include <algorithm>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include <spdlog/logger.h>

#include "node_state.hpp"
#include "runner.hpp"

namespace tribosim::kernel {

inline bool contains(const std::vector<std::string>& list, const std::string& name) {
    return std::find(list.begin(), list.end(), name) != list.end();
}

struct LoopState {
    double load = 0.0;
    double sliding_increment = 0.0;
    double sliding_distance = 0.0;
    double time = 0.0;
    double time_step = 0.0;
    int increment = 0;
    int coupling_iteration = 0;
    IncrementState start;  // the scene state at the start of the increment (managed old state)
};

class Context final : public NodeContext {
public:
    Context(Store& store, const Model& model, const ModelNode& node, const LoopState& loop, NodeStats& stats,
            RunResult& result, const std::set<std::string>& wanted, spdlog::logger& logger)
        : store_(store),
          model_(model),
          node_(node),
          loop_(loop),
          stats_(stats),
          result_(result),
          wanted_(wanted),
          logger_(logger) {}

    const Scene& scene() const override { return model_.workflow.scene; }

    bool has_field(const std::string& name) const override {
        if (reads_old_state(name)) return loop_.start.field(name) != nullptr;
        return store_.fields.count(name) != 0;
    }
    const Field& field(const std::string& name) const override {
        check_readable(name);
        if (reads_old_state(name)) {
            if (const Field* old = loop_.start.field(name)) return *old;
            throw std::runtime_error("field '" + name +
                                     "' did not exist at the start of the increment; check has_field() first");
        }
        auto it = store_.fields.find(name);
        if (it == store_.fields.end())
            throw std::runtime_error("field '" + name + "' is not available (yet); check has_field() first");
        return it->second;
    }
    Field& output(const std::string& name) override {
        check_writable(name);
        auto it = store_.fields.find(name);
        if (it == store_.fields.end()) it = store_.fields.emplace(name, scene().grid.zeros()).first;
        return it->second;
    }
    bool has_volume(const std::string& name) const override { return store_.volumes.count(name) != 0; }
    const VolumeField& volume(const std::string& name) const override {
        check_readable(name);
        auto it = store_.volumes.find(name);
        if (it == store_.volumes.end()) throw std::runtime_error("volume field '" + name + "' is not available (yet)");
        return it->second;
    }
    VolumeField& volume_output(const std::string& name) override {
        check_writable(name);
        return store_.volumes[name];
    }

    const Field& at_increment_start(const std::string& name) const override {
        if (!contains(node_.io.lagged_reads, name) && !contains(node_.io.accumulates, name))
            throw std::logic_error("asks for the old state of '" + name +
                                   "', which its io() declares neither lagged_reads nor accumulates");
        const Field* old = loop_.start.active() ? loop_.start.field(name) : nullptr;
        return old != nullptr ? *old : loop_.start.zeros(scene().grid);
    }
    double scalar_at_increment_start(const std::string& quantity) const override {
        return loop_.start.active() ? loop_.start.scalar(node_.spec.id + "." + quantity) : 0.0;
    }

    double load() const override { return loop_.load; }
    double sliding_increment() const override { return loop_.sliding_increment; }
    double sliding_distance() const override { return loop_.sliding_distance; }
    double time() const override { return loop_.time; }
    double time_step() const override { return loop_.time_step; }
    int increment() const override { return loop_.increment; }
    int coupling_iteration() const override { return loop_.coupling_iteration; }

    void set_scalar(const std::string& quantity, double value) override {
        store_.scalars[node_.spec.id + "." + quantity] = value;
    }
    void report_convergence(int iterations, double residual, bool converged) override {
        stats_.iterations = iterations;
        stats_.residual = residual;
        stats_.converged = converged;
        stats_.reported = true;
    }
    bool wanted(const std::string& quantity) const override { return wanted_.count(quantity) != 0; }
    void warn(const std::string& message) override {
        std::string text = node_.spec.id + ": " + message;
        if (!contains(result_.warnings, text)) {
            result_.warnings.push_back(text);
            logger_.warn(text);
        }
    }
    void debug(const std::string& message) override { logger_.debug("{}: {}", node_.spec.id, message); }

private:
    // A lagged read of a quantity this node does not produce itself sees the start-of-increment
    // value, also when a coupled group runs the node again.
    bool reads_old_state(const std::string& name) const {
        const NodeIo& io = node_.io;
        return loop_.start.active() && contains(io.lagged_reads, name) && !contains(io.writes, name) &&
               !contains(io.adds, name) && !contains(io.accumulates, name);
    }
    void check_readable(const std::string& name) const {
        const NodeIo& io = node_.io;
        if (contains(io.reads, name) || contains(io.optional_reads, name) || contains(io.lagged_reads, name) ||
            contains(io.writes, name) || contains(io.adds, name) || contains(io.accumulates, name))
            return;
        throw std::logic_error("reads '" + name + "', which its io() does not declare");
    }
    void check_writable(const std::string& name) const {
        if (contains(node_.io.writes, name) || contains(node_.io.adds, name) || contains(node_.io.accumulates, name))
            return;
        throw std::logic_error("writes '" + name + "', which its io() does not declare");
    }

    Store& store_;
    const Model& model_;
    const ModelNode& node_;
    const LoopState& loop_;
    NodeStats& stats_;
    RunResult& result_;
    const std::set<std::string>& wanted_;
    spdlog::logger& logger_;
};

}  // namespace tribosim::kernel
