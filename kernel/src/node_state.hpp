#pragma once
// Managed old/new scene state (after MOOSE's stateful material properties): the value of the
// lagged-read and accumulated fields, and of all scalars, at the start of the current
// increment; and the value of accumulated fields at the start of a coupled-group pass, which is
// restored whenever the group runs its nodes again so that every increment counts once.
#include <algorithm>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "model.hpp"
#include "runner.hpp"

namespace tribosim::kernel {

class IncrementState {
public:
    // Commits the increment that ended: the store's values become the old state of the next one.
    void begin_increment(const Model& model, const Store& store);
    // Before iteration `iteration` of a coupled group of `nodes`: iteration 0 keeps the value of
    // the quantities they accumulate, later iterations restore it.
    void begin_group_iteration(const Model& model, Store& store, const std::vector<std::string>& nodes, int iteration);

    bool active() const { return active_; }
    // The field at the start of the increment; nullptr if it did not exist then.
    const Field* field(const std::string& name) const;
    // `quantity` is the full scalar name "<node>.<quantity>"; 0 if it had no value.
    double scalar(const std::string& quantity) const;
    // A zero field on `grid`, for a quantity that did not exist at the start of the increment.
    const Field& zeros(const Grid& grid) const;

private:
    bool active_ = false;
    std::vector<std::string> tracked_;  // lagged-read or accumulated by a needed node
    std::map<std::string, Field> fields_;
    std::map<std::string, double> scalars_;
    // per coupled-group pass: accumulated quantity -> value at the start of the pass (none: absent)
    std::map<std::string, std::optional<Field>> group_start_;
    mutable Field zeros_;
};

inline void IncrementState::begin_increment(const Model& model, const Store& store) {
    if (!active_) {
        for (const auto& node : model.nodes) {
            if (!node.needed || !node.process) continue;
            for (const auto* list : {&node.io.lagged_reads, &node.io.accumulates})
                for (const auto& name : *list)
                    if (std::find(tracked_.begin(), tracked_.end(), name) == tracked_.end()) tracked_.push_back(name);
        }
        active_ = true;
    }
    for (const auto& name : tracked_) {
        if (auto it = store.fields.find(name); it != store.fields.end())
            fields_[name] = it->second;
        else
            fields_.erase(name);
    }
    scalars_ = store.scalars;
}

inline void IncrementState::begin_group_iteration(const Model& model, Store& store,
                                                  const std::vector<std::string>& nodes, int iteration) {
    if (iteration == 0) group_start_.clear();
    for (const auto& id : nodes)
        for (const auto& name : model.node(id).io.accumulates) {
            auto it = store.fields.find(name);
            if (iteration == 0) {
                if (it == store.fields.end())
                    group_start_[name].reset();
                else
                    group_start_[name] = it->second;
            } else if (const auto& start = group_start_.at(name)) {
                if (it == store.fields.end())
                    store.fields.emplace(name, *start);
                else
                    it->second = *start;
            } else if (it != store.fields.end()) {
                store.fields.erase(it);
            }
        }
}

inline const Field* IncrementState::field(const std::string& name) const {
    auto it = fields_.find(name);
    return it == fields_.end() ? nullptr : &it->second;
}

inline double IncrementState::scalar(const std::string& quantity) const {
    auto it = scalars_.find(quantity);
    return it == scalars_.end() ? 0.0 : it->second;
}

inline const Field& IncrementState::zeros(const Grid& grid) const {
    if (zeros_.rows() != grid.nx || zeros_.cols() != grid.ny) zeros_ = grid.zeros();
    return zeros_;
}

}  // namespace tribosim::kernel
