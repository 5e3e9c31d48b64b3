// wear.plastic_strain: running-in wear by the plastic-strain criterion (thesis Ch. 3 Fig 3-1,
// Ch. 4.1-4.3; Paper E "Wear model", eq. 15; Paper F "Wear model"): cuboids whose equivalent
// plastic strain reaches a critical value and that reach the surface are removed in the
// increment in which they fail; the removed depth is smoothed by a 2-D Savitzky-Golay filter.
#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "tribosim/numerics/savitzky_golay.hpp"
#include "tribosim/numerics/volume_removal.hpp"
#include "tribosim/sdk.hpp"

namespace {

using namespace tribosim;

constexpr const char* kStrainField = "equivalent_plastic_strain";
constexpr const char* kLayerFailedField = "layer_failed";

class PlasticStrainWear final : public WearLaw {
public:
    static ParameterSchema schema();
    void configure(const Params& params, const Scene& scene) override;
    NodeIo io() const override;
    void run(NodeContext& context) override;

private:
    enum class Removal { column, connected };
    // Checks the cuboid zone (layers on the grid, centres at (k + 1/2) dz, finite e_eq >= 0);
    // returns dz.
    double check_strain(const VolumeField& strain) const;
    // Depth at which e_eq falls below the critical strain under the failed cuboid k of column
    // (i, j): the linear crossing between the centres of k and k + 1, or the bottom of the zone
    // when k is the deepest layer (then `reached_bottom` is set).
    double crossing_depth(const VolumeField& strain, int i, int j, int k, double dz, bool& reached_bottom) const;
    bool failed(const VolumeField& strain, int i, int j, int k) const {
        return k >= first_layer_[index(i, j)] && strain.layers[k](i, j) >= critical_strain_;
    }
    bool removal_allowed(const Field* layer_failed, int i, int j) const {
        return layer_failed == nullptr || (*layer_failed)(i, j) > 0.5;
    }
    std::size_t index(int i, int j) const { return static_cast<std::size_t>(i) * grid_.ny + j; }
    // r for removal = column / connected; returns the number of columns that reach the bottom
    int column_removal(const VolumeField& strain, const Field* layer_failed, double dz);
    int connected_removal(const VolumeField& strain, const Field* layer_failed, double dz);

    double critical_strain_ = 0.0;  // 1 (m/m)
    Removal removal_ = Removal::column;
    bool protection_ = true;
    std::optional<numerics::SavitzkyGolay2d> smoother_;
    std::string depth_field_, adhesive_field_;
    Grid grid_;
    // work arrays, sized on the first run
    Field surface_, removed_, smoothed_;
    std::vector<int> first_layer_;       // per column: first cuboid whose centre is below the surface
    std::vector<unsigned char> failed_;  // per cuboid (k major), connected removal
    std::vector<unsigned char> seed_;    // per column: removal allowed, connected removal
    numerics::SurfaceConnectedSet particle_;
};

ParameterSchema PlasticStrainWear::schema() {
    return ParameterSchema()
        .string("body", "the plastic body of contact.sam, whose surface is worn (empty: the second body)",
                std::string{})
        .number("critical_strain", "1", "equivalent plastic strain eps_eq,max at which a cuboid fails (m/m)",
                std::nullopt, {0.0, std::numeric_limits<double>::infinity(), true})
        .string("removal", "what is removed: the run of failed cuboids in each column, or the 3-D connected particle",
                "column", {"column", "connected"})
        .string("protection", "\"layer\": only where the reaction layer is worn through (layer_failed); \"none\"",
                "layer", {"layer", "none"})
        .integer("smoothing_half_width", "Savitzky-Golay half width w in cells (window 2w+1); 0: no smoothing", 2,
                 {0.0})
        .integer("smoothing_order", "Savitzky-Golay polynomial order p (total degree)", 2, {0.0});
}

void PlasticStrainWear::configure(const Params& params, const Scene& scene) {
    grid_ = scene.grid;
    int worn = 1;  // the second body, as contact.sam
    if (const std::string& body = params.string("body"); !body.empty()) {
        try {
            worn = scene.body_index(body);
        } catch (const std::out_of_range&) {
            throw ParameterError("body", "no body named '" + body + "' in the scene");
        }
    }
    depth_field_ = "wear_depth." + scene.bodies[worn].name;
    adhesive_field_ = "adhesive_wear_depth." + scene.bodies[worn].name;

    critical_strain_ = params.number("critical_strain");
    if (!(critical_strain_ > 0.0) || !std::isfinite(critical_strain_))
        throw ParameterError("critical_strain", "must be a finite strain > 0, got " + format_number(critical_strain_));
    removal_ = params.string("removal") == "connected" ? Removal::connected : Removal::column;
    protection_ = params.string("protection") == "layer";

    const long long w = params.integer("smoothing_half_width");
    const long long p = params.integer("smoothing_order");
    smoother_.reset();
    if (w < 0) throw ParameterError("smoothing_half_width", "must be >= 0 (0 switches smoothing off)");
    if (w > 0) {
        if (2 * w + 1 > grid_.nx || 2 * w + 1 > grid_.ny)
            throw ParameterError("smoothing_half_width", "window of " + std::to_string(2 * w + 1) +
                                                             " cells is wider than the " + std::to_string(grid_.nx) +
                                                             " x " + std::to_string(grid_.ny) + " grid");
        if (p < 0) throw ParameterError("smoothing_order", "must be >= 0");
        if ((p + 1) * (p + 2) / 2 > (2 * w + 1) * (2 * w + 1) || p > 2 * w)
            throw ParameterError("smoothing_order", "order " + std::to_string(p) + " is too high for a window of " +
                                                        std::to_string(2 * w + 1) +
                                                        " cells (at most 2 w = " + std::to_string(2 * w) + ")");
        smoother_.emplace(static_cast<int>(w), static_cast<int>(p));
    }
}

NodeIo PlasticStrainWear::io() const {
    NodeIo io{.reads = {kStrainField}, .lagged_reads = {adhesive_field_}, .accumulates = {depth_field_}};
    if (protection_) io.reads.push_back(kLayerFailedField);
    return io;
}

double PlasticStrainWear::check_strain(const VolumeField& strain) const {
    const int nz = strain.nz();
    if (nz < 1) throw InputError(kStrainField, "has no layers");
    if (strain.depths.size() != strain.layers.size())
        throw InputError(kStrainField,
                         std::to_string(nz) + " layers but " + std::to_string(strain.depths.size()) + " depths");
    const double dz = 2.0 * strain.depths[0];
    if (!(dz > 0.0) || !std::isfinite(dz)) throw InputError(kStrainField, "first cuboid centre must lie below 0");
    for (int k = 0; k < nz; ++k) {
        if (std::abs(strain.depths[k] - (k + 0.5) * dz) > 1e-9 * dz)
            throw InputError(kStrainField, "depths must be the cuboid centres (k + 1/2) dz; layer " +
                                               std::to_string(k) + " lies at " + format_number(strain.depths[k]) +
                                               " m");
        const Field& layer = strain.layers[k];
        if (layer.rows() != grid_.nx || layer.cols() != grid_.ny)
            throw InputError(kStrainField, "layer " + std::to_string(k) + " is not on the surface grid");
        if (!layer.isFinite().all() || (layer < 0.0).any())
            throw InputError(kStrainField, "layer " + std::to_string(k) +
                                               " holds a strain that is negative or not "
                                               "finite");
    }
    return dz;
}

double PlasticStrainWear::crossing_depth(const VolumeField& strain, int i, int j, int k, double dz,
                                         bool& reached_bottom) const {
    if (k + 1 >= strain.nz()) {
        reached_bottom = true;
        return strain.depths[k] + 0.5 * dz;
    }
    const double above = strain.layers[k](i, j), below = strain.layers[k + 1](i, j);  // above >= e_c > below
    return strain.depths[k] + (above - critical_strain_) / (above - below) * dz;
}

int PlasticStrainWear::column_removal(const VolumeField& strain, const Field* layer_failed, double dz) {
    int bottomed = 0;
    for (int i = 0; i < grid_.nx; ++i)
        for (int j = 0; j < grid_.ny; ++j) {
            removed_(i, j) = 0.0;
            if (!removal_allowed(layer_failed, i, j)) continue;  // protected: no bulk loss (l.2108)
            const int first = first_layer_[index(i, j)];
            const int end =
                numerics::failed_run_end(first, strain.nz(), [&](int k) { return failed(strain, i, j, k); });
            if (end == first) continue;  // surface cuboid intact
            bool reached_bottom = false;
            const double depth = crossing_depth(strain, i, j, end - 1, dz, reached_bottom);
            if (reached_bottom) ++bottomed;
            removed_(i, j) = std::max(0.0, depth - surface_(i, j));
        }
    return bottomed;
}

int PlasticStrainWear::connected_removal(const VolumeField& strain, const Field* layer_failed, double dz) {
    const int nx = grid_.nx, ny = grid_.ny, nz = strain.nz();
    failed_.resize(static_cast<std::size_t>(nz) * nx * ny);
    seed_.resize(static_cast<std::size_t>(nx) * ny);
    for (int i = 0; i < nx; ++i)
        for (int j = 0; j < ny; ++j) {
            seed_[index(i, j)] = removal_allowed(layer_failed, i, j) ? 1 : 0;
            for (int k = 0; k < nz; ++k)
                failed_[(static_cast<std::size_t>(k) * nx + i) * ny + j] = failed(strain, i, j, k) ? 1 : 0;
        }
    particle_.find(nx, ny, nz, failed_, first_layer_, seed_);
    // each column down to its deepest particle cuboid (the intact material above it leaves with
    // the particle) and the crossing below it, whose next cuboid is intact (else it would belong)
    int bottomed = 0;
    for (int i = 0; i < nx; ++i)
        for (int j = 0; j < ny; ++j) {
            removed_(i, j) = 0.0;
            const int k = particle_.deepest()[index(i, j)];
            if (k < 0 || !removal_allowed(layer_failed, i, j)) continue;
            bool reached_bottom = false;
            const double depth = crossing_depth(strain, i, j, k, dz, reached_bottom);
            if (reached_bottom) ++bottomed;
            removed_(i, j) = std::max(0.0, depth - surface_(i, j));
        }
    return bottomed;
}

void PlasticStrainWear::run(NodeContext& context) {
    const VolumeField& strain = context.volume(kStrainField);
    const double dz = check_strain(strain);
    const Field* layer_failed = nullptr;
    if (protection_) {
        layer_failed = &context.field(kLayerFailedField);
        if (layer_failed->rows() != grid_.nx || layer_failed->cols() != grid_.ny)
            throw InputError(kLayerFailedField, "is not on the surface grid");
        if (!layer_failed->isFinite().all()) throw InputError(kLayerFailedField, "holds a value that is not finite");
    }
    // the surface at the start of the increment, as contact.sam saw it (lagged): mild plus severe
    surface_ = context.at_increment_start(depth_field_) + context.at_increment_start(adhesive_field_);
    if (!surface_.isFinite().all())
        throw InputError(depth_field_, "the worn depth at the start of the increment is not finite");
    removed_.resize(grid_.nx, grid_.ny);
    first_layer_.resize(static_cast<std::size_t>(grid_.size()));
    std::size_t failed_cuboids = 0;
    for (int i = 0; i < grid_.nx; ++i)
        for (int j = 0; j < grid_.ny; ++j) {
            int k = 0;  // cuboids with their centre above the worn surface are gone
            while (k < strain.nz() && strain.depths[k] < surface_(i, j)) ++k;
            first_layer_[index(i, j)] = k;
            for (; k < strain.nz(); ++k)
                if (strain.layers[k](i, j) >= critical_strain_) ++failed_cuboids;
        }

    const int bottomed = removal_ == Removal::column ? column_removal(strain, layer_failed, dz)
                                                     : connected_removal(strain, layer_failed, dz);
    if (bottomed > 0)
        context.warn("the failed cuboids reach the deepest layer in " + std::to_string(bottomed) +
                     " columns: the plastic zone is too shallow, the wear depth is cut at its bottom (" +
                     format_number(strain.depths.back() + 0.5 * dz) + " m)");

    const double cell_area = grid_.cell_area();
    const double unsmoothed_volume = removed_.sum() * cell_area;
    const double removed_cells = (removed_ > 0.0).count();
    double clipped_volume = 0.0;
    if (smoother_) {
        smoother_->apply(removed_, smoothed_);
        // the smoother undershoots next to steep edges; a negative removal would add material
        clipped_volume = -smoothed_.min(0.0).sum() * cell_area;
        smoothed_ = smoothed_.max(0.0);
    } else {
        smoothed_ = removed_;
    }
    Field& depth = context.output(depth_field_);  // the depth before this node's contribution
    depth += smoothed_;
    const double removed_volume = smoothed_.sum() * cell_area;
    const double wear_volume = context.scalar_at_increment_start("wear_volume") + removed_volume;
    // k = W / (F s) with F the largest load so far (Paper E l.2220)
    const double peak_load = std::max(context.scalar_at_increment_start("peak_load"), context.load());
    const double load_distance = peak_load * context.sliding_distance();
    context.set_scalar("removed_volume", removed_volume);
    context.set_scalar("removed_volume_unsmoothed", unsmoothed_volume);
    context.set_scalar("clipped_volume", clipped_volume);
    context.set_scalar("wear_volume", wear_volume);
    context.set_scalar("removed_area_fraction", removed_cells / grid_.size());
    context.set_scalar("max_wear_depth", depth.maxCoeff());
    context.set_scalar("failed_cuboids", static_cast<double>(failed_cuboids));
    context.set_scalar("peak_load", peak_load);
    context.set_scalar("specific_wear_rate", load_distance > 0.0 ? wear_volume / load_distance : 0.0);
}

}  // namespace

TRIBOSIM_PLUGIN(PlasticStrainWear, "plastic_strain", "1.0.0",
                "running-in wear: removes surface-reaching cuboids whose equivalent plastic strain reached a critical "
                "value, smoothed by a 2-D Savitzky-Golay filter (Papers E, F)")
