#include "runner.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <set>
#include <unistd.h>

#include "node_context.hpp"
#include "tribosim/errors.hpp"

namespace tribosim::kernel {

namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point start) {
    return std::chrono::duration<double>(Clock::now() - start).count();
}

// A node failed at run time (not a solver convergence problem).
struct NodeFailure : std::runtime_error {
    using std::runtime_error::runtime_error;
};
struct NotConverged : std::runtime_error {
    using std::runtime_error::runtime_error;
};

class Progress {
public:
    Progress(bool enabled, int total) : enabled_(enabled && total > 1), total_(total), tty_(isatty(2) != 0) {}
    void update(int done) {
        if (!enabled_) return;
        double elapsed = seconds_since(start_);
        double eta = done > 0 ? elapsed / done * (total_ - done) : 0.0;
        if (tty_) {
            const int width = 30;
            int filled = static_cast<int>(width * static_cast<double>(done) / total_);
            std::fprintf(stderr, "\r[%-*s] %d/%d  %.1f s elapsed, eta %.1f s%s", width,
                         std::string(filled, '#').c_str(), done, total_, elapsed, eta, done == total_ ? "\n" : "");
            std::fflush(stderr);
        } else {
            int step = std::max(1, total_ / 10);
            if (done % step == 0 || done == total_)
                std::fprintf(stderr, "increment %d/%d, %.1f s elapsed, eta %.1f s\n", done, total_, elapsed, eta);
        }
    }

private:
    bool enabled_;
    int total_;
    bool tty_;
    Clock::time_point start_ = Clock::now();
};

double relative_change(const Field& current, const Field& previous) {
    double scale = std::max(current.abs().maxCoeff(), previous.abs().maxCoeff());
    if (!(scale > 0)) return 0.0;
    return (current - previous).abs().maxCoeff() / scale;
}

}  // namespace

RunResult run_model(Model& model, Store& store, const RunOptions& options) {
    RunResult result;
    auto logger = options.logger ? options.logger : std::make_shared<spdlog::logger>("kernel");
    const Workflow& wf = model.workflow;
    const LoopProgram& loop = wf.loop;
    auto start = Clock::now();

    // Quantities some consumer needs: read by a running node or requested as a field.
    std::set<std::string> wanted;
    for (const auto& node : model.nodes) {
        if (!node.needed || !node.process) continue;
        for (const auto* list : {&node.io.reads, &node.io.optional_reads, &node.io.lagged_reads})
            wanted.insert(list->begin(), list->end());
    }
    for (const auto& field : wf.outputs.fields) wanted.insert(field.name);

    for (const auto& node : model.nodes) {
        auto& stats = result.node_stats[node.spec.id];
        if (!node.needed) stats.skip_reason = node.prune_reason;
    }
    result.group_stats.resize(loop.coupling.size());

    LoopState state;
    auto run_node = [&](ModelNode& node) {
        NodeStats& stats = result.node_stats[node.spec.id];
        Context context(store, model, node, state, stats, result, wanted, *logger);
        if (auto reason = node.process->skip_reason(context)) {
            ++stats.skipped;
            stats.skip_reason = *reason;
            logger->debug("{}: skipped: {}", node.spec.id, *reason);
            return;
        }
        auto node_start = Clock::now();
        try {
            node.process->run(context);
        } catch (const ConvergenceError& error) {
            stats.seconds += seconds_since(node_start);
            stats.iterations = error.iterations();
            stats.residual = error.residual();
            stats.converged = false;
            stats.reported = true;
            throw NotConverged(node.spec.id + " did not converge: " + error.what());
        } catch (const std::logic_error& error) {
            throw NodeFailure(node.spec.id + " (" + node.spec.plugin + "): internal error: " + error.what());
        } catch (const std::exception& error) {
            throw NodeFailure(node.spec.id + " (" + node.spec.plugin + ") failed: " + error.what());
        }
        stats.seconds += seconds_since(node_start);
        ++stats.runs;
    };
    auto zero_added = [&](const std::vector<std::string>& ids) {
        for (const auto& id : ids)
            for (const auto& quantity : model.node(id).io.adds) {
                auto it = store.fields.find(quantity);
                if (it != store.fields.end()) it->second.setZero();
            }
    };
    auto monitor_value = [&](const CouplingGroup& group, Field& buffer) -> bool {
        if (auto it = store.fields.find(group.monitor); it != store.fields.end()) {
            buffer = it->second;
            return true;
        }
        if (auto it = store.scalars.find(group.monitor); it != store.scalars.end()) {
            buffer.resize(1, 1);
            buffer(0, 0) = it->second;
            return true;
        }
        return false;
    };
    // Preallocated per group: previous monitor value, previous relaxed field.
    std::vector<Field> previous_monitor(loop.coupling.size()), current_monitor(loop.coupling.size()),
        previous_relaxed(loop.coupling.size());

    auto run_group = [&](const Step& step) {
        const CouplingGroup& group = loop.coupling[step.group];
        GroupStats& gstats = result.group_stats[step.group];
        ++gstats.passes;
        bool have_previous = false;
        double change = 0.0;
        for (int iteration = 0; iteration < group.max_iterations; ++iteration) {
            state.coupling_iteration = iteration;
            state.start.begin_group_iteration(model, store, step.nodes, iteration);  // accumulated: once per increment
            zero_added(step.nodes);
            for (const auto& id : step.nodes) {
                ModelNode& node = model.node(id);
                bool relaxes = !group.relax.empty() && contains(node.io.writes, group.relax);
                bool had = relaxes && iteration > 0 && store.fields.count(group.relax);
                if (had) previous_relaxed[step.group] = store.fields.at(group.relax);
                run_node(node);
                if (had && store.fields.count(group.relax)) {
                    Field& value = store.fields.at(group.relax);
                    value = previous_relaxed[step.group] + group.relaxation * (value - previous_relaxed[step.group]);
                }
            }
            ++gstats.total_iterations;
            gstats.max_iterations_used = std::max(gstats.max_iterations_used, iteration + 1);
            if (!monitor_value(group, current_monitor[step.group]))
                throw NodeFailure("coupled group " + std::to_string(step.group) + ": monitor '" + group.monitor +
                                  "' was not produced");
            if (have_previous) {
                change = relative_change(current_monitor[step.group], previous_monitor[step.group]);
                gstats.last_change = change;
                logger->debug("coupled group {} iteration {}: change {:.3e}", step.group, iteration + 1, change);
                if (change <= group.tolerance) return;
            }
            std::swap(previous_monitor[step.group], current_monitor[step.group]);
            have_previous = true;
        }
        gstats.converged = false;
        throw NotConverged("coupled group [" + [&] {
            std::string ids;
            for (const auto& id : step.nodes) ids += (ids.empty() ? "" : ", ") + id;
            return ids;
        }() + "] did not reach a fixed point in " + std::to_string(group.max_iterations) +
                           " iterations (relative change of '" + group.monitor + "' " + std::to_string(change) +
                           " > tolerance " + std::to_string(group.tolerance) + ")");
    };
    auto run_steps = [&](const std::vector<Step>& steps) {
        for (const auto& step : steps) {
            if (step.group >= 0) {
                run_group(step);
            } else {
                ModelNode& node = model.node(step.nodes.front());
                zero_added({node.spec.id});
                run_node(node);
            }
        }
    };

    std::vector<std::map<std::string, double>> rows;
    Progress progress(options.progress, loop.increments);
    try {
        state.load = loop.load.at(0.0);
        run_steps(model.setup_steps);
        for (int increment = 0; increment < loop.increments; ++increment) {
            state.increment = increment;
            state.coupling_iteration = 0;
            state.start.begin_increment(model, store);  // commits the previous increment's state
            if (loop.type == LoopProgram::Type::increments) {
                state.time_step = loop.time_step;
                state.time = (increment + 1) * loop.time_step;
                state.sliding_increment = loop.sliding_speed * loop.time_step;
                state.sliding_distance += state.sliding_increment;
                state.load = loop.load.at(state.time);
            }
            run_steps(model.increment_steps);
            std::map<std::string, double> row = store.scalars;
            row["increment"] = increment;
            row["time"] = state.time;
            row["load"] = state.load;
            row["sliding_distance"] = state.sliding_distance;
            rows.push_back(std::move(row));
            result.increments_done = increment + 1;
            if (options.on_increment) options.on_increment(increment, store);
            progress.update(increment + 1);
            if (!options.stop_when_nonzero.empty()) {
                auto it = store.scalars.find(options.stop_when_nonzero);
                if (it != store.scalars.end() && it->second != 0.0 && increment + 1 < loop.increments) {
                    result.stopped_early = options.stop_when_nonzero + " became non-zero in increment " +
                                           std::to_string(increment);
                    logger->debug("{}: stopping the loop", result.stopped_early);
                    break;
                }
            }
        }
    } catch (const NotConverged& error) {
        result.status = "not_converged";
        result.message = error.what();
        logger->error("{}", error.what());
    } catch (const NodeFailure& error) {
        result.status = "failed";
        result.message = error.what();
        logger->error("{}", error.what());
    }

    result.scalars = store.scalars;
    std::set<std::string> scalar_names;
    for (const auto& row : rows)
        for (const auto& [name, value] : row) scalar_names.insert(name);
    result.series_columns = {"increment", "time", "load", "sliding_distance"};
    for (const auto& name : scalar_names)
        if (!contains(result.series_columns, name)) result.series_columns.push_back(name);
    for (const auto& row : rows) {
        std::vector<double> values;
        for (const auto& column : result.series_columns) {
            auto it = row.find(column);
            values.push_back(it == row.end() ? std::nan("") : it->second);
        }
        result.series.push_back(std::move(values));
    }
    result.seconds = seconds_since(start);
    return result;
}

}  // namespace tribosim::kernel
