// wear.archard: local Archard wear dh = k p dS in load/slide increments (Paper C eq. 26).
#include <algorithm>

#include "tribosim/numerics/wear_distribution.hpp"
#include "tribosim/sdk.hpp"

namespace {

using namespace tribosim;

class ArchardWear final : public WearLaw {
public:
    static ParameterSchema schema() {
        return ParameterSchema()
            .number("coefficient", "m^2/N",
                    "specific wear rate k, m^3 per N of load and m of sliding (leave 0 "
                    "with coefficient_node)",
                    0.0, {0.0})
            .node("coefficient_node", "wear_coefficient", "local coefficient k(p, T, mu) (replaces coefficient)", false)
            .body("body", "body that receives the fraction `split` of the wear")
            .number("split", "1", "fraction of the worn volume given to `body`; the rest goes to the other body", 1.0,
                    {0.0, 1.0})
            .number("track_length", "m", "track length over which a moving body's wear is spread (0: grid length)", 0.0,
                    {0.0});
    }

    void configure(const Params& params, const Scene& scene) override {
        coefficient_ = params.number("coefficient");
        local_coefficient_ = nullptr;
        if (params.has_node("coefficient_node") && !params.node_id("coefficient_node").empty()) {
            if (coefficient_ != 0.0)
                throw ParameterError("coefficient", "give coefficient or coefficient_node, not both");
            local_coefficient_ = &params.node<WearCoefficient>("coefficient_node");
        }
        grid_ = scene.grid;
        track_length_ = params.number("track_length");
        if (track_length_ == 0.0) track_length_ = grid_.length_x();
        if (track_length_ < grid_.length_x())
            throw ParameterError("track_length", "must not be shorter than the grid along x");
        shares_ = numerics::wear_shares(scene, params.string("body"), params.number("split"));
    }

    NodeIo io() const override {
        NodeIo io{.reads = {"pressure"}};
        if (local_coefficient_ != nullptr) {
            const auto extra = local_coefficient_->reads();
            io.reads.insert(io.reads.end(), extra.begin(), extra.end());
        }
        for (const auto& share : shares_) io.accumulates.push_back(share.field);
        return io;
    }

    void run(NodeContext& context) override {
        const Field& pressure = context.field("pressure");
        const double sliding = context.sliding_increment();
        // local removal per unit sliding and per unit k: p; with a local coefficient k p
        const Field* local = &pressure;
        double k = coefficient_;
        if (local_coefficient_ != nullptr) {
            local_coefficient_->evaluate(context, coefficient_field_);
            local_wear_ = coefficient_field_ * pressure;
            local = &local_wear_;
            k = 1.0;
        }
        double max_depth = 0.0;
        for (const auto& share : shares_) {
            Field& depth = context.output(share.field);  // the depth at the start of the increment
            numerics::add_wear(depth, *local, share.fraction * k * sliding, share, track_length_, grid_, line_);
            max_depth = std::max(max_depth, depth.maxCoeff());
        }
        const double volume_increment = k * sliding * local->sum() * grid_.cell_area();  // W = k F S (eq. 25)
        context.set_scalar("wear_volume", context.scalar_at_increment_start("wear_volume") + volume_increment);
        context.set_scalar("max_wear_depth", max_depth);
        context.set_scalar("wear_rate", k * local->sum() * grid_.cell_area());  // dW/dS = k F
    }

private:
    double coefficient_ = 0.0;  // m^2/N
    const WearCoefficient* local_coefficient_ = nullptr;
    double track_length_ = 0.0;  // m
    Grid grid_;
    std::vector<numerics::WearShare> shares_;
    Field coefficient_field_, local_wear_, line_;  // work arrays
};

}  // namespace

TRIBOSIM_PLUGIN(ArchardWear, "archard", "1.0.0",
                "local Archard wear dh = k p dS, given to one body or split between the two")
