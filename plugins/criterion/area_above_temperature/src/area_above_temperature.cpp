// criterion.area_above_temperature: failed when more than `fraction` of the contact area is
// above the critical temperature (Paper C). Also reports the temperature exceeded on a given
// fraction of the contact (Theta_10% of Paper C Table 6 for the fraction 0.1).
#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include "tribosim/numerics/field_statistics.hpp"
#include "tribosim/sdk.hpp"

namespace tribosim::criterion {
namespace {

class AreaAboveTemperature : public Criterion {
public:
    static ParameterSchema schema();
    void configure(const Params& params, const Scene& scene) override;
    NodeIo io() const override;
    void run(NodeContext& context) override;

private:
    double critical_temperature_ = 0.0;  // K
    double fraction_ = 0.1;
    double quantile_fraction_ = 0.1;  // f of temperature_at_fraction
    bool latch_ = true;
    double cell_area_ = 0.0;  // m^2
    std::vector<std::string> temperature_fields_;
    Field temperature_;
    std::vector<double> contact_temperatures_;  // work array, capacity of the grid
    numerics::FailureLatch failure_latch_;
};

ParameterSchema AreaAboveTemperature::schema() {
    return ParameterSchema()
        .number("critical_temperature", "K", "critical temperature of the boundary layer", std::nullopt,
                {0.0, std::numeric_limits<double>::infinity(), true})
        .number("fraction", "1", "contact-area fraction above the critical temperature at which the contact fails", 0.1,
                {0.0, 1.0, true})
        .string("body", "whose surface temperature counts: \"both\" (the maximum) or a body name", "both")
        .boolean("latch", "keep failed = 1 after the first failed increment of a run", true)
        .number("temperature_fraction", "1",
                "contact fraction f of temperature_at_fraction, the temperature exceeded on f of the contact (0: "
                "`fraction`)",
                0.0, {0.0, 1.0});
}

void AreaAboveTemperature::configure(const Params& params, const Scene& scene) {
    critical_temperature_ = params.number("critical_temperature");
    fraction_ = params.number("fraction");
    quantile_fraction_ =
        params.number("temperature_fraction") > 0.0 ? params.number("temperature_fraction") : fraction_;
    contact_temperatures_.clear();
    contact_temperatures_.reserve(scene.grid.size());
    latch_ = params.boolean("latch");
    cell_area_ = scene.grid.cell_area();
    temperature_fields_ = numerics::temperature_field_names(scene, params.string("body"), "body");
    failure_latch_ = {};
}

NodeIo AreaAboveTemperature::io() const {
    std::vector<std::string> reads = temperature_fields_;
    reads.push_back("contact_mask");
    return {.reads = reads};
}

void AreaAboveTemperature::run(NodeContext& context) {
    numerics::elementwise_max(context, temperature_fields_, temperature_);
    const Field& mask = context.field("contact_mask");
    numerics::ThresholdCount count = numerics::count_above(temperature_, &mask, critical_temperature_);
    double max_temperature = count.maximum;
    if (count.cells == 0) {
        context.warn("no cell in contact: area fraction above the critical temperature is 0");
        max_temperature = temperature_.maxCoeff();
    }
    const double area_fraction = count.fraction_above();
    const bool failed_now = area_fraction > fraction_;
    const bool latched = failure_latch_.update(context.increment(), failed_now);
    context.set_scalar("failed", (latch_ ? latched : failed_now) ? 1.0 : 0.0);
    context.set_scalar("margin", fraction_ - area_fraction);
    context.set_scalar("area_fraction_above", area_fraction);
    context.set_scalar("contact_area_above", static_cast<double>(count.above) * cell_area_);
    context.set_scalar("max_temperature", max_temperature);
    context.set_scalar("first_failed_increment", failure_latch_.first_failed_increment());

    // The temperature exceeded on the fraction f of the contact cells: with the n contact
    // temperatures in descending order T_(1) >= ... >= T_(n), Theta_f = T_(k), k the smallest
    // count with k / n > f (k = floor(f n) + 1, at most n). With f = `fraction`, more than f of the
    // contact is above T_crit exactly when T_crit < Theta_f: the failure rule above.
    contact_temperatures_.clear();
    for (Eigen::Index c = 0; c < temperature_.size(); ++c)
        if (numerics::in_contact(mask(c))) contact_temperatures_.push_back(temperature_(c));
    double at_fraction = max_temperature;  // no contact: as max_temperature
    if (!contact_temperatures_.empty()) {
        const std::size_t n = contact_temperatures_.size();
        const auto share = [n](std::size_t k) { return static_cast<double>(k) / static_cast<double>(n); };
        auto k = static_cast<std::size_t>(std::floor(quantile_fraction_ * static_cast<double>(n))) + 1;
        while (k > 1 && share(k - 1) > quantile_fraction_) --k;  // the rounding of f n, either way
        while (k < n && !(share(k) > quantile_fraction_)) ++k;
        k = std::min(k, n);
        const auto kth = contact_temperatures_.begin() + static_cast<std::ptrdiff_t>(k - 1);
        std::nth_element(contact_temperatures_.begin(), kth, contact_temperatures_.end(), std::greater<double>());
        at_fraction = *kth;
    }
    context.set_scalar("temperature_at_fraction", at_fraction);
    // its maximum over the increments of the run: the start value is that of the previous
    // increment, restored for every pass of a coupled group
    const double previous = context.increment() > 0 ? context.scalar_at_increment_start("max_temperature_at_fraction")
                                                    : -std::numeric_limits<double>::infinity();
    context.set_scalar("max_temperature_at_fraction", std::max(previous, at_fraction));
}

}  // namespace
}  // namespace tribosim::criterion

TRIBOSIM_PLUGIN(tribosim::criterion::AreaAboveTemperature, "area_above_temperature", "1.0.0",
                "failed when more than a fraction of the contact area exceeds the critical temperature (Paper C)")
