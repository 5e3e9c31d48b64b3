// surface.measured: measured topography (text matrix, x-y-z columns, .npy, or an instrument
// file: X3P, GSF, Zygo .datx, Digital Surf .sur, Gwyddion .gwy, Wyko .opd, Sensofar .plu) scaled to SI, cropped, freed
// of its form, missing points filled, levelled, resampled by a moving average to the grid spacing and placed on the
// grid.
#include <array>
#include <cmath>
#include <sstream>
#include <string>

#include "tribosim/numerics/field_file.hpp"
#include "tribosim/numerics/npy.hpp"
#include "tribosim/numerics/surface_contribution.hpp"
#include "tribosim/numerics/surface_processing.hpp"
#include "tribosim/numerics/topography_form.hpp"
#include "tribosim/numerics/topography_formats.hpp"
#include "tribosim/sdk.hpp"

namespace {

using tribosim::Field;
using tribosim::InputError;
using tribosim::ParameterError;
namespace numerics = tribosim::numerics;

std::string cells(Eigen::Index nx, Eigen::Index ny) {
    return std::to_string(nx) + " x " + std::to_string(ny);
}

// auto: the content first (instrument formats and .npy by their magic bytes), then the extension
std::string format_of(const std::string& path, const std::string& requested) {
    if (requested != "auto") return requested;
    const std::string detected = numerics::detect_topography_format(path);
    if (!detected.empty()) return detected;
    const auto dot = path.find_last_of('.');
    const std::string extension = dot == std::string::npos ? "" : path.substr(dot + 1);
    // an instrument extension whose content did not match: its reader names the defect
    for (const char* instrument : {"x3p", "gsf", "datx", "sur", "gwy", "opd", "plu"})
        if (extension == instrument) return extension;
    if (extension == "npy") return "npy";
    if (extension == "xyz") return "xyz";
    return "matrix";
}

bool instrument_format(const std::string& format) {
    return format == "x3p" || format == "gsf" || format == "datx" || format == "sur" || format == "gwy" ||
           format == "opd" || format == "plu";
}

bool same_length(double a, double b) {
    return std::abs(a - b) <= 1e-6 * std::max(std::abs(a), std::abs(b));
}

class MeasuredSurface : public tribosim::SurfaceContribution {
public:
    static tribosim::ParameterSchema schema() {
        const tribosim::Range positive{0.0, INFINITY, true};
        return tribosim::ParameterSchema()
            .body("body", "body whose height receives the measured surface")
            .file("file", "topography file (resolved relative to the workflow file)")
            .string("format",
                    "file format; auto: by content (X3P, GSF, datx, SUR, GWY, OPD, npy magic bytes; .plu with a "
                    "plausible header), else .xyz -> xyz, else matrix",
                    "auto", {"auto", "matrix", "xyz", "npy", "x3p", "gsf", "datx", "sur", "gwy", "opd", "plu"})
            .string("channel",
                    "datx: dataset under /Measurement (default Surface); sur: object index or name; gwy: channel "
                    "number or title; opd: height array name",
                    "")
            .integer("skip_lines", "header lines to skip in a text file", 0, {0.0, 1e6})
            .number("height_unit", "m", "metres per height unit of the file (um: 1e-6)", 1.0, positive)
            .number("lateral_unit", "m", "metres per coordinate unit of x-y-z columns (um: 1e-6)", 1.0, positive)
            .number_list("pixel_size", "m",
                         "measurement pixel [dx, dy] or [d] (matrix, npy; xyz: from the coordinates)",
                         std::vector<double>{}, {0.0, INFINITY, true})
            .string("rows_along", "matrix/npy: rows run along x (row index = i) or along y (transposed)", "x",
                    {"x", "y"})
            .number_list("crop_indices", "1", "[i_begin, i_end, j_begin, j_end) in measurement pixels",
                         std::vector<double>{}, {0.0, INFINITY})
            .number_list("crop_size", "m", "centred window [Lx, Ly] of the measurement", std::vector<double>{},
                         {0.0, INFINITY, true})
            .string("form", "least-squares form removed before filling and levelling (measured points only)", "none",
                    {"none", "plane", "polynomial", "cylinder", "sphere"})
            .integer("form_order", "total degree of the polynomial form", 2, {1.0, 10.0})
            .string("cylinder_axis", "axis of the cylinder form", "x", {"x", "y"})
            .string("fill",
                    "missing points: error (none), harmonic (Laplace, relative residual 1e-12), nearest, or mean",
                    "none", {"none", "harmonic", "nearest", "mean"})
            .string("levelling", "least-squares plane removal, mean removal, or none", "plane",
                    {"plane", "mean", "none"})
            .boolean("resample", "moving-average resampling to the grid spacing when the pixel differs", true)
            .boolean("tiling", "repeat the surface periodically if it is smaller than the grid", false)
            .number_list("offset", "m", "position [x, y] of the grid centre on the surface, from its centre",
                         std::vector<double>{0.0, 0.0})
            .boolean("invert", "negate the heights (surface measured from the other side)", false);
    }

    void configure(const tribosim::Params& params, const tribosim::Scene& scene) override {
        configure_body(params, scene);
        const tribosim::Grid& grid = scene.grid;
        const std::string path = params.string("file");
        const std::string format = format_of(path, params.string("format"));
        numerics::TextOptions text_options;
        text_options.skip_lines = static_cast<int>(params.integer("skip_lines"));

        // 1. read, in SI units, indexed (x, y); missing points marked
        Field height;
        numerics::MissingMask missing;
        double pixel_x = 0.0, pixel_y = 0.0;
        const auto& pixel = params.number_list("pixel_size");
        const std::string fill = params.string("fill");
        if (pixel.size() > 2) throw ParameterError("pixel_size", "needs one or two values");
        if (!params.string("channel").empty() && format != "datx" && format != "sur" && format != "gwy" &&
            format != "opd")
            throw ParameterError("channel", "a " + format + " file holds one channel (" + path + ")");
        if (instrument_format(format)) {
            auto topography = numerics::read_topography(path, format, params.string("channel"));
            for (const char* unit : {"height_unit", "lateral_unit"})
                if (params.number(unit) != 1.0)
                    throw ParameterError(
                        unit, "a " + format + " file states its units (" + path + "); leave " + unit + " at 1");
            if (params.string("rows_along") != "x")
                throw ParameterError("rows_along", "a " + format + " file states its orientation (" + path + ")");
            height = std::move(topography.height);
            missing = std::move(topography.missing);
            pixel_x = topography.dx;
            pixel_y = topography.dy;
            if (!pixel.empty() && (!same_length(pixel.front(), pixel_x) || !same_length(pixel.back(), pixel_y)))
                throw ParameterError("pixel_size", "disagrees with the pixel " + std::to_string(pixel_x) + " x " +
                                                       std::to_string(pixel_y) + " m stated in " + path);
        } else if (format == "xyz") {
            auto points = numerics::read_xyz(path, text_options);
            height = std::move(points.height);
            pixel_x = points.dx * params.number("lateral_unit");
            pixel_y = points.dy * params.number("lateral_unit");
            if (height.rows() < 2 || height.cols() < 2) throw InputError(path, "needs at least 2 x 2 points");
            if (!pixel.empty() && (!same_length(pixel.front(), pixel_x) || !same_length(pixel.back(), pixel_y)))
                throw ParameterError("pixel_size", "disagrees with the spacing of the coordinates in " + path);
        } else {
            height = format == "npy" ? numerics::read_npy_field(path) : numerics::read_matrix(path, text_options);
            // NaN marks a missing point when a fill is chosen; otherwise (and for inf) an error
            if (fill == "none") {
                numerics::check_finite(height, path);
            } else {
                Field finite = height.isNaN().select(0.0, height);
                numerics::check_finite(finite, path);
            }
            if (params.string("rows_along") == "y") height = Field(height.transpose());
            if (pixel.empty()) throw ParameterError("pixel_size", "needed for a " + format + " file");
            pixel_x = pixel.front();
            pixel_y = pixel.back();
        }
        if (missing.size() == 0) missing = height.isNaN();
        height *= params.number("height_unit") * (params.boolean("invert") ? -1.0 : 1.0);
        // a finite file times a huge height_unit can overflow: refused here, not written as inf
        if (!missing.select(0.0, height).allFinite())
            throw ParameterError("height_unit", "heights of " + path + " times " +
                                                    std::to_string(params.number("height_unit")) +
                                                    " m overflow a double; check the unit");

        // 2. crop (measurement pixels)
        const auto window = crop(height, params, pixel_x, pixel_y);
        height = Field(height.block(window[0], window[1], window[2], window[3]));
        missing = numerics::MissingMask(missing.block(window[0], window[1], window[2], window[3]));

        // 3. form (fitted to the measured points), missing points, levelling
        const std::string form = params.string("form");
        form_radius_ = NAN;
        if (form == "plane" || form == "polynomial") {
            numerics::remove_polynomial(height, missing,
                                        form == "plane" ? 1 : static_cast<int>(params.integer("form_order")), pixel_x,
                                        pixel_y);
        } else if (form == "cylinder" || form == "sphere") {
            const auto fit =
                form == "sphere"
                    ? numerics::remove_sphere(height, missing, pixel_x, pixel_y)
                    : numerics::remove_cylinder(height, missing, params.string("cylinder_axis")[0], pixel_x, pixel_y);
            form_radius_ = fit.radius;
        }
        const auto missing_points = static_cast<std::size_t>(missing.count());
        filled_fraction_ = static_cast<double>(missing_points) / static_cast<double>(missing.size());
        if (missing_points > 0) {
            if (fill == "none")
                throw InputError(path, std::to_string(missing_points) + " of " + std::to_string(missing.size()) +
                                           " points are not measured (missing); choose fill: harmonic, nearest or "
                                           "mean");
            const auto method = fill == "harmonic"  ? numerics::FillMethod::harmonic
                                : fill == "nearest" ? numerics::FillMethod::nearest
                                                    : numerics::FillMethod::mean;
            try {
                numerics::fill_missing(height, missing, method, pixel_x, pixel_y);
            } catch (const InputError& error) {
                throw InputError(path, error.message());
            }
        }
        const std::string levelling = params.string("levelling");
        if (levelling == "plane")
            numerics::remove_plane(height, pixel_x, pixel_y);
        else if (levelling == "mean")
            numerics::remove_mean(height);

        // 4. moving-average resampling to the grid spacing (Papers C, D: 1 um -> 2 um)
        if (!same_length(pixel_x, grid.dx) || !same_length(pixel_y, grid.dy)) {
            if (!params.boolean("resample"))
                throw ParameterError("resample", "pixel " + std::to_string(pixel_x) + " x " + std::to_string(pixel_y) +
                                                     " m differs from the grid spacing and resampling is off");
            if (pixel_x > grid.dx * (1 + 1e-6) || pixel_y > grid.dy * (1 + 1e-6))
                throw ParameterError("pixel_size",
                                     "the measurement pixel (" + std::to_string(pixel_x) + " x " +
                                         std::to_string(pixel_y) +
                                         " m) is coarser than the grid spacing; interpolation is not provided");
            height = numerics::moving_average_resample(height, pixel_x, pixel_y, grid.dx, grid.dy);
        }

        // 5. place the grid window on the surface
        const auto offset = placement(params, "offset");
        const auto mx = static_cast<int>(height.rows()), my = static_cast<int>(height.cols());
        // the shift in cells is cast to int: beyond the surface it is refused with its range
        // before the cast (it could not fit anyway, and a huge offset overflows int)
        const double shift_x = offset.centre_x / grid.dx, shift_y = offset.centre_y / grid.dy;
        if (!(std::abs(shift_x) <= mx) || !(std::abs(shift_y) <= my)) {
            std::ostringstream message;
            message << "[" << offset.centre_x << ", " << offset.centre_y << "] m places the grid off the surface: "
                    << "each component within +-" << mx * grid.dx << " m (x) and +-" << my * grid.dy << " m (y)";
            throw ParameterError("offset", message.str());
        }
        const int shift_i = static_cast<int>(std::lround(shift_x));
        const int shift_j = static_cast<int>(std::lround(shift_y));
        const int start_i = (mx - grid.nx) / 2 + shift_i, start_j = (my - grid.ny) / 2 + shift_j;
        const bool fits = start_i >= 0 && start_j >= 0 && start_i + grid.nx <= mx && start_j + grid.ny <= my;
        if (!fits && !params.boolean("tiling")) {
            std::ostringstream message;
            message << "the surface is " << cells(mx, my) << " cells of " << grid.dx << " x " << grid.dy
                    << " m after cropping and resampling; the " << cells(grid.nx, grid.ny) << " grid"
                    << (mx >= grid.nx && my >= grid.ny ? " shifted by the offset" : "")
                    << " does not fit on it (use a larger measurement, a smaller grid, or tiling: true)";
            throw InputError(path, message.str());
        }
        contribution_ = numerics::periodic_tile(height, grid.nx, grid.ny, start_i, start_j);
        enable_statistics(false);
    }

    void run(tribosim::NodeContext& context) override {
        SurfaceContribution::run(context);
        context.set_scalar("filled_fraction", filled_fraction_);
        if (std::isfinite(form_radius_)) context.set_scalar("form_radius", form_radius_);
    }

private:
    // The window [i_begin, j_begin, count_i, count_j] of the measurement that is used.
    static std::array<Eigen::Index, 4> crop(const Field& height, const tribosim::Params& params, double pixel_x,
                                            double pixel_y) {
        const auto& indices = params.number_list("crop_indices");
        const auto& size = params.number_list("crop_size");
        if (!indices.empty() && !size.empty())
            throw ParameterError("crop_size", "give crop_indices or crop_size, not both");
        const auto nx = static_cast<long>(height.rows()), ny = static_cast<long>(height.cols());
        if (!indices.empty()) {
            if (indices.size() != 4) throw ParameterError("crop_indices", "needs [i_begin, i_end, j_begin, j_end]");
            long bounds[4];
            for (int k = 0; k < 4; ++k) {
                if (indices[k] != std::floor(indices[k]))
                    throw ParameterError("crop_indices", "entries must be integers");
                bounds[k] = static_cast<long>(indices[k]);
            }
            if (bounds[0] >= bounds[1] || bounds[1] > nx || bounds[2] >= bounds[3] || bounds[3] > ny)
                throw ParameterError("crop_indices", "range outside the " + cells(nx, ny) + " measurement or empty");
            return {bounds[0], bounds[2], bounds[1] - bounds[0], bounds[3] - bounds[2]};
        }
        if (!size.empty()) {
            if (size.size() != 2) throw ParameterError("crop_size", "needs [Lx, Ly]");
            const long wx = std::lround(size[0] / pixel_x), wy = std::lround(size[1] / pixel_y);
            if (wx < 1 || wy < 1 || wx > nx || wy > ny)
                throw ParameterError("crop_size", "window of " + cells(wx, wy) + " pixels does not fit the " +
                                                      cells(nx, ny) + " measurement");
            return {(nx - wx) / 2, (ny - wy) / 2, wx, wy};
        }
        return {0, 0, nx, ny};
    }

    double filled_fraction_ = 0.0;
    double form_radius_ = NAN;
};

}  // namespace

TRIBOSIM_PLUGIN(
    MeasuredSurface, "measured", "1.1.0",
    "measured topography (matrix, x-y-z, .npy, X3P, GSF, datx, SUR, GWY, OPD): form, missing points, levelling, "
    "cropping, moving-average resampling")
