// surface.test_constant: adds a constant height to a body (kernel tests only). With
// `shared_table` it looks that key up in the run's shared tables (numerics/shared_tables.hpp),
// stores it when absent and reports `shared_table_found`: a sweep's later points find what an
// earlier point's process stored.
#include "tribosim/numerics/shared_tables.hpp"
#include "tribosim/sdk.hpp"

namespace {
class ConstantSurface final : public tribosim::SurfaceModel {
public:
    static tribosim::ParameterSchema schema() {
        return tribosim::ParameterSchema()
            .body("body", "body that gets the height")
            .number("height", "m", "height added everywhere", 0.0, {-1.0, 1.0})
            .string("shared_table", "key looked up and stored in the shared tables; empty: none", "");
    }
    void configure(const tribosim::Params& params, const tribosim::Scene&) override {
        body_ = params.string("body");
        height_ = params.number("height");
        shared_table_ = params.string("shared_table");
    }
    tribosim::NodeIo io() const override { return {{}, {}, {}, {}, {"height." + body_}}; }
    void run(tribosim::NodeContext& context) override {
        context.output("height." + body_) += height_;
        context.set_scalar("height", height_);
        if (!shared_table_.empty()) {
            const bool found = tribosim::numerics::find_shared_table(shared_table_) != nullptr;
            if (!found) tribosim::numerics::store_shared_table(shared_table_, {height_});
            context.set_scalar("shared_table_found", found ? 1.0 : 0.0);
        }
    }

private:
    std::string body_, shared_table_;
    double height_ = 0.0;
};
}  // namespace

TRIBOSIM_PLUGIN(ConstantSurface, "test_constant", "1.0.0", "constant height (test)")
