#include "runner.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <set>

#include "activity.hpp"
#include "node_context.hpp"
#include "tribosim/errors.hpp"

namespace tribosim::kernel {

std::string_view to_string(RunStatus status) {
    switch (status) {
        case RunStatus::ok: return "ok";
        case RunStatus::not_converged: return "not_converged";
        case RunStatus::bad_input: return "bad_input";
        case RunStatus::failed: return "failed";
    }
    return "failed";
}

std::shared_ptr<spdlog::logger> child_logger(const std::string& name, const spdlog::logger& parent) {
    auto logger = std::make_shared<spdlog::logger>(name, parent.sinks().begin(), parent.sinks().end());
    logger->set_level(parent.level());
    logger->flush_on(parent.flush_level());
    return logger;
}

namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point start) {
    return std::chrono::duration<double>(Clock::now() - start).count();
}

// A node's run() ended the run; `status` says how (failed, bad_input or not_converged).
struct RunStop : std::runtime_error {
    RunStop(RunStatus status, const std::string& message) : std::runtime_error(message), status(status) {}
    RunStatus status;
};

double relative_change(const Field& current, const Field& previous) {
    double scale = std::max(current.abs().maxCoeff(), previous.abs().maxCoeff());
    if (!(scale > 0)) return 0.0;
    return (current - previous).abs().maxCoeff() / scale;
}

std::string joined(const std::vector<std::string>& ids) {
    std::string text;
    for (const auto& id : ids) text += (text.empty() ? "" : ", ") + id;
    return text;
}

// Executes one model into one store: the setup pass, then the increment loop. The per-node
// state of the loop has three places: start_increment(), start_group_iteration() (before the
// nodes of a coupled group run again) and finish_increment() (after every step ran).
class Runner {
public:
    Runner(Model& model, Store& store, const RunOptions& options)
        : model_(model),
          store_(store),
          options_(options),
          loop_(model.workflow.loop),
          logger_(options.logger ? options.logger : std::make_shared<spdlog::logger>("kernel")),
          previous_monitor_(loop_.coupling.size()),
          current_monitor_(loop_.coupling.size()),
          previous_relaxed_(loop_.coupling.size()) {
        collect_wanted();
        for (const auto& node : model_.nodes) {
            auto& stats = result_.node_stats[node.spec.id];
            if (!node.needed) stats.skip_reason = node.prune_reason;
            if (node.needed && node.process)
                node_loggers_[node.spec.id] = child_logger("node." + node.spec.id, *logger_);
        }
        result_.group_stats.resize(loop_.coupling.size());
    }

    RunResult run() {
        auto start = Clock::now();
        try {
            state_.load = loop_.load.at(0.0);
            in_setup_ = true;
            run_steps(model_.setup_steps);
            in_setup_ = false;
            run_increments();
        } catch (const RunStop& stop) {
            result_.status = stop.status;
            result_.message = stop.what();
            logger_->error("{}", stop.what());
        }
        result_.scalars = store_.scalars;
        assemble_series();
        result_.seconds = seconds_since(start);
        return std::move(result_);
    }

private:
    // Quantities some consumer needs: read by a running node or requested as a field.
    void collect_wanted() {
        for (const auto& node : model_.nodes) {
            if (!node.needed || !node.process) continue;
            for (const auto* list : {&node.io.reads, &node.io.optional_reads, &node.io.lagged_reads})
                wanted_.insert(list->begin(), list->end());
        }
        for (const auto& field : model_.workflow.outputs.fields) wanted_.insert(field.name);
    }

    void run_increments() {
        for (int increment = 0; increment < loop_.increments; ++increment) {
            start_increment(increment);
            run_steps(model_.increment_steps);
            finish_increment(increment);
            if (stop_requested(increment)) break;
        }
    }

    // Start of an increment: loop state advanced, before any node runs.
    void start_increment(int increment) {
        state_.increment = increment;
        state_.coupling_iteration = 0;
        state_.start.begin_increment(model_, store_);  // commits the previous increment's state
        if (loop_.type == LoopProgram::Type::increments) {
            state_.time_step = loop_.time_step;
            state_.time = (increment + 1) * loop_.time_step;
            state_.sliding_increment = loop_.sliding_speed * loop_.time_step;
            state_.sliding_distance += state_.sliding_increment;
            state_.load = loop_.load.at(state_.time);
        }
        for (auto* observer : options_.observers) observer->increment_started(increment, loop_.increments);
    }

    // End of an increment: every step ran; the series row is recorded, observers told.
    void finish_increment(int increment) {
        std::map<std::string, double> row = store_.scalars;
        row["increment"] = increment;
        row["time"] = state_.time;
        row["load"] = state_.load;
        row["sliding_distance"] = state_.sliding_distance;
        rows_.push_back(std::move(row));
        result_.increments_done = increment + 1;
        for (auto* observer : options_.observers) observer->increment_finished(increment, loop_.increments, store_);
    }

    // A bisection's criterion ends the loop once it is non-zero (failed at any increment is failed).
    bool stop_requested(int increment) {
        if (options_.stop_when_nonzero.empty()) return false;
        auto it = store_.scalars.find(options_.stop_when_nonzero);
        if (it == store_.scalars.end() || it->second == 0.0 || increment + 1 >= loop_.increments) return false;
        result_.stopped_early =
            options_.stop_when_nonzero + " became non-zero in increment " + std::to_string(increment);
        logger_->debug("{}: stopping the loop", result_.stopped_early);
        return true;
    }

    void run_steps(const std::vector<Step>& steps) {
        for (const auto& step : steps) {
            if (step.group) {
                run_group(step);
            } else {
                ModelNode& node = model_.node(step.nodes.front());
                zero_added({node.spec.id});
                run_node(node);
            }
        }
    }

    // Quantities the nodes add to start from zero each time the nodes run.
    void zero_added(const std::vector<std::string>& ids) {
        for (const auto& id : ids)
            for (const auto& quantity : model_.node(id).io.adds) {
                auto it = store_.fields.find(quantity);
                if (it != store_.fields.end()) it->second.setZero();
            }
    }

    void run_node(ModelNode& node) {
        NodeStats& stats = result_.node_stats[node.spec.id];
        Context context(store_, model_, node, state_, stats, result_, wanted_, *node_loggers_.at(node.spec.id));
        const char* phase = "skip_reason()";
        set_activity("node '%s' (%s) in %s", node.spec.id.c_str(), node.spec.plugin.c_str(), phase);
        auto node_start = Clock::now();
        try {
            if (auto reason = node.process->skip_reason(context)) {
                ++stats.skipped;
                stats.skip_reason = *reason;
                logger_->debug("{}: skipped: {}", node.spec.id, *reason);
                for (auto* observer : options_.observers) observer->node_skipped(node.spec.id, *reason);
                set_activity("kernel, after node '%s'", node.spec.id.c_str());
                return;
            }
            phase = "run()";
            set_activity("node '%s' (%s) in %s", node.spec.id.c_str(), node.spec.plugin.c_str(), phase);
            node_start = Clock::now();
            node.process->run(context);
        } catch (const ConvergenceError& error) {
            stats.seconds += seconds_since(node_start);
            stats.iterations = error.iterations();
            stats.residual = error.residual();
            stats.converged = false;
            stats.reported = true;
            throw RunStop(RunStatus::not_converged, node.spec.id + " did not converge: " + error.what());
        } catch (const InputError& error) {
            throw RunStop(RunStatus::bad_input,
                          node.spec.id + " (" + node.spec.plugin + "): bad input: " + error.what());
        } catch (const std::logic_error& error) {
            throw RunStop(RunStatus::failed,
                          node.spec.id + " (" + node.spec.plugin + "): internal error: " + error.what());
        } catch (const std::exception& error) {
            throw RunStop(RunStatus::failed, node.spec.id + " (" + node.spec.plugin + ") failed: " + error.what());
        } catch (...) {
            // `throw 42` or any other type: still an error of this node, never std::terminate
            throw RunStop(RunStatus::failed, node.spec.id + " (" + node.spec.plugin + ") failed in " + phase +
                                                 ": it threw an exception that is not a std::exception");
        }
        set_activity("kernel, after node '%s'", node.spec.id.c_str());
        stats.seconds += seconds_since(node_start);
        ++stats.runs;
        check_finite(node);
    }

    // A NaN or infinity in what a node just wrote (its fields and scalars) is that node's fault:
    // the run stops there, naming the node, the quantity, the cell and the increment, before
    // another node reads the value and the blame moves downstream.
    void check_finite(const ModelNode& node) const {
        auto when = [&] {
            return in_setup_ ? std::string("in the setup pass") : "in increment " + std::to_string(state_.increment);
        };
        auto blame = [&](const std::string& what, double value) {
            return RunStop(RunStatus::failed, "node '" + node.spec.id + "' (" + node.spec.plugin + ") wrote " +
                                                  (std::isnan(value) ? "NaN" : "an infinite value") + " into " + what +
                                                  " " + when() + "; the run is not reported as complete");
        };
        auto check_field = [&](const std::string& name, const Field& field, const std::string& layer) {
            if (field.allFinite()) return;
            for (Eigen::Index i = 0; i < field.rows(); ++i)
                for (Eigen::Index j = 0; j < field.cols(); ++j)
                    if (!std::isfinite(field(i, j)))
                        throw blame("field '" + name + "'" + layer + " at cell (" + std::to_string(i) + ", " +
                                        std::to_string(j) + ")",
                                    field(i, j));
        };
        const std::string prefix = node.spec.id + ".";
        for (auto it = store_.scalars.lower_bound(prefix);
             it != store_.scalars.end() && it->first.rfind(prefix, 0) == 0; ++it)
            if (!std::isfinite(it->second))
                throw RunStop(RunStatus::failed, "scalar '" + it->first + "' of node '" + node.spec.id + "' is " +
                                                     (std::isnan(it->second) ? "NaN" : "infinite") + " " + when() +
                                                     " (written by " + node.spec.plugin +
                                                     "); the run is not reported as complete");
        for (const auto* list : {&node.io.writes, &node.io.adds, &node.io.accumulates})
            for (const auto& name : *list) {
                if (auto it = store_.fields.find(name); it != store_.fields.end()) check_field(name, it->second, "");
                if (auto it = store_.volumes.find(name); it != store_.volumes.end())
                    for (int k = 0; k < it->second.nz(); ++k)
                        check_field(name, it->second.layers[k], " (layer " + std::to_string(k) + ")");
            }
    }

    // Start of each iteration of a coupled group, before its nodes run again.
    void start_group_iteration(const Step& step, int iteration) {
        state_.coupling_iteration = iteration;
        state_.start.begin_group_iteration(model_, store_, step.nodes, iteration);  // accumulated: once per increment
        zero_added(step.nodes);
    }

    // One node of a coupled group, with under-relaxation of the group's relaxed field.
    void run_group_member(ModelNode& node, const CouplingGroup& group, int index, int iteration) {
        bool relaxes = !group.relax.empty() && contains(node.io.writes, group.relax);
        bool had = relaxes && iteration > 0 && store_.fields.count(group.relax);
        if (had) previous_relaxed_[index] = store_.fields.at(group.relax);
        run_node(node);
        if (had && store_.fields.count(group.relax)) {
            Field& value = store_.fields.at(group.relax);
            value = previous_relaxed_[index] + group.relaxation * (value - previous_relaxed_[index]);
        }
    }

    // The group's monitor (a field, or a scalar as a 1x1 field) into `buffer`; false if absent.
    bool monitor(const CouplingGroup& group, Field& buffer) const {
        if (auto it = store_.fields.find(group.monitor); it != store_.fields.end()) {
            buffer = it->second;
            return true;
        }
        if (auto it = store_.scalars.find(group.monitor); it != store_.scalars.end()) {
            buffer.resize(1, 1);
            buffer(0, 0) = it->second;
            return true;
        }
        return false;
    }

    // Fixed-point iteration of a coupled group until its monitor changes by at most the tolerance.
    void run_group(const Step& step) {
        const int index = step.group->index;
        const CouplingGroup& group = loop_.coupling[index];
        GroupStats& gstats = result_.group_stats[index];
        ++gstats.passes;
        bool have_previous = false;
        double change = 0.0;
        for (int iteration = 0; iteration < group.max_iterations; ++iteration) {
            start_group_iteration(step, iteration);
            for (const auto& id : step.nodes) run_group_member(model_.node(id), group, index, iteration);
            ++gstats.total_iterations;
            gstats.max_iterations_used = std::max(gstats.max_iterations_used, iteration + 1);
            if (!monitor(group, current_monitor_[index]))
                throw RunStop(RunStatus::failed, "coupled group " + std::to_string(index) + ": monitor '" +
                                                     group.monitor + "' was not produced");
            if (have_previous) {
                change = relative_change(current_monitor_[index], previous_monitor_[index]);
                gstats.last_change = change;
                logger_->debug("coupled group {} iteration {}: change {:.3e}", index, iteration + 1, change);
                if (change <= group.tolerance) {
                    for (auto* observer : options_.observers) observer->group_converged(index, iteration + 1, change);
                    return;
                }
            }
            std::swap(previous_monitor_[index], current_monitor_[index]);
            have_previous = true;
        }
        gstats.converged = false;
        throw RunStop(RunStatus::not_converged,
                      "coupled group [" + joined(step.nodes) + "] did not reach a fixed point in " +
                          std::to_string(group.max_iterations) + " iterations (relative change of '" + group.monitor +
                          "' " + format_number(change) + " > tolerance " + format_number(group.tolerance) + ")");
    }

    // series: the loop columns first, then every scalar seen in any row (missing ones NaN).
    void assemble_series() {
        std::set<std::string> scalar_names;
        for (const auto& row : rows_)
            for (const auto& [name, value] : row) scalar_names.insert(name);
        result_.series_columns = {"increment", "time", "load", "sliding_distance"};
        for (const auto& name : scalar_names)
            if (!contains(result_.series_columns, name)) result_.series_columns.push_back(name);
        for (const auto& row : rows_) {
            std::vector<double> values;
            for (const auto& column : result_.series_columns) {
                auto it = row.find(column);
                values.push_back(it == row.end() ? std::nan("") : it->second);
            }
            result_.series.push_back(std::move(values));
        }
    }

    Model& model_;
    Store& store_;
    const RunOptions& options_;
    const LoopProgram& loop_;
    std::shared_ptr<spdlog::logger> logger_;
    std::map<std::string, std::shared_ptr<spdlog::logger>> node_loggers_;  // "node.<id>"
    std::set<std::string> wanted_;
    LoopState state_;
    RunResult result_;
    bool in_setup_ = false;  // the setup pass is running (for messages)
    std::vector<std::map<std::string, double>> rows_;
    // Preallocated per group: previous and current monitor value, previous relaxed field.
    std::vector<Field> previous_monitor_, current_monitor_, previous_relaxed_;
};

}  // namespace

RunResult run_model(Model& model, Store& store, const RunOptions& options) {
    return Runner(model, store, options).run();
}

}  // namespace tribosim::kernel
