// `tribosim surface FILE [options]`: the statistics of a measured topography file (ISO 25178
// names next to tribosim's), its power spectral densities and autocorrelations as CSV, and
// figures, without a workflow. docs/workflows.md, "tribosim surface".
#include "surface_command.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <numbers>
#include <sstream>

#include "bench/bench.hpp"
#include "figures.hpp"
#include "output.hpp"
#include "tribosim/errors.hpp"
#include "tribosim/numerics/field_file.hpp"
#include "tribosim/numerics/npy.hpp"
#include "tribosim/numerics/surface_statistics.hpp"
#include "tribosim/numerics/topography_form.hpp"
#include "tribosim/numerics/topography_formats.hpp"

namespace tribosim::kernel {
namespace {

namespace fs = std::filesystem;

std::string number_text(double value) {
    char text[32];
    std::snprintf(text, sizeof text, "%.10g", value);
    return text;
}

// The file as heights (m) with its pixel, from an instrument format or a plain array.
numerics::Topography read_surface(const fs::path& file, const bench::Options& options) {
    std::string format = options.text("format", "auto");
    const std::string channel = options.text("channel", "");
    if (format == "auto") {
        format = numerics::detect_topography_format(file.string());
        if (format.empty()) format = "matrix";  // no magic bytes: a text matrix
    }
    if (format == "npy" || format == "matrix") {
        const double pixel = options.number("pixel-size", 0.0);
        const double height_unit = options.number("height-unit", 1.0);
        if (!(pixel > 0.0 && pixel < 1.0))
            throw InputError("--pixel-size", "a " + format + " file carries no pixel size: give it in m, in (0, 1)");
        if (!(height_unit > 0.0)) throw InputError("--height-unit", "must be > 0 (m per file unit)");
        numerics::Topography surface;
        surface.height = format == "npy" ? numerics::read_npy_field(file.string())
                                         : numerics::read_matrix(file.string(), numerics::TextOptions{});
        surface.height *= height_unit;
        surface.dx = surface.dy = pixel;
        surface.format = format;
        surface.missing = surface.height.isNaN();
        return surface;
    }
    return numerics::read_topography(file.string(), format, channel);
}

void write_spectrum_csv(const fs::path& file, const numerics::PowerSpectrum& spectrum, const std::string& unit) {
    std::ostringstream csv;
    csv << "wavenumber_rad_per_m,wavelength_m,density_" << unit << "\n";
    for (std::size_t k = 0; k < spectrum.wavenumber.size(); ++k)
        csv << number_text(spectrum.wavenumber[k]) << ','
            << number_text(2.0 * std::numbers::pi / spectrum.wavenumber[k]) << ',' << number_text(spectrum.density[k])
            << "\n";
    write_text(file, csv.str());
}

}  // namespace

int surface_command(const std::vector<std::string>& arguments) {
    if (arguments.empty() || arguments[0].rfind("--", 0) == 0)
        throw InputError("surface", "expected a topography FILE first (tribosim surface FILE [options])");
    const fs::path file = arguments[0];
    const bench::Options options(std::vector<std::string>(arguments.begin() + 1, arguments.end()));
    std::error_code error;
    if (!fs::is_regular_file(file, error)) throw InputError(file.string(), "no such regular file");

    numerics::Topography surface = read_surface(file, options);
    const int nx = static_cast<int>(surface.height.rows()), ny = static_cast<int>(surface.height.cols());
    if (nx < 4 || ny < 4) throw InputError(file.string(), "at least 4 x 4 points are needed for the statistics");

    // missing points: refused unless a fill is asked for (as surface.measured)
    const std::string fill = options.text("fill", "none");
    if (fill != "none" && fill != "harmonic" && fill != "nearest" && fill != "mean")
        throw InputError("--fill", "must be none, harmonic, nearest or mean");
    const std::size_t missing = static_cast<std::size_t>(surface.missing.count());
    if (missing > 0 && fill == "none")
        throw InputError(file.string(), std::to_string(missing) + " of " + std::to_string(surface.height.size()) +
                                            " points are not measured: give --fill harmonic|nearest|mean");
    // the form is fitted to the measured points only, then the missing ones are filled (as surface.measured)
    const std::string form = options.text("form", "plane");
    numerics::FormFit fit;
    if (form == "plane")
        fit = numerics::remove_polynomial(surface.height, surface.missing, 1, surface.dx, surface.dy);
    else if (form == "sphere")
        fit = numerics::remove_sphere(surface.height, surface.missing, surface.dx, surface.dy);
    else if (form == "cylinder-x" || form == "cylinder-y")
        fit = numerics::remove_cylinder(surface.height, surface.missing, form.back(), surface.dx, surface.dy);
    else if (form != "none")
        throw InputError("--form", "must be none, plane, sphere, cylinder-x or cylinder-y");
    double filled_fraction = 0.0;
    if (missing > 0) {
        const numerics::FillMethod method = fill == "harmonic"  ? numerics::FillMethod::harmonic
                                            : fill == "nearest" ? numerics::FillMethod::nearest
                                                                : numerics::FillMethod::mean;
        numerics::fill_missing(surface.height, surface.missing, method, surface.dx, surface.dy);
        filled_fraction = static_cast<double>(missing) / static_cast<double>(surface.height.size());
    }
    if (!surface.height.allFinite()) throw InputError(file.string(), "heights are not finite after the form removal");

    // statistics of the field as measured (not periodic)
    const numerics::SurfaceStatistics statistics =
        numerics::surface_statistics(surface.height, surface.dx, surface.dy, false);
    const numerics::GradientStatistics gradient =
        numerics::gradient_statistics(surface.height, surface.dx, surface.dy, false);
    const numerics::PowerSpectrum radial = numerics::radial_power_spectrum(surface.height, surface.dx, surface.dy);
    const numerics::PowerSpectrum along_x = numerics::axis_power_spectrum(surface.height, surface.dx, surface.dy, 0);
    const numerics::PowerSpectrum along_y = numerics::axis_power_spectrum(surface.height, surface.dx, surface.dy, 1);
    const int lags_x = nx / 2, lags_y = ny / 2;
    const std::vector<double> acf_x = numerics::axis_autocorrelation(surface.height, 0, lags_x, false);
    const std::vector<double> acf_y = numerics::axis_autocorrelation(surface.height, 1, lags_y, false);

    // ISO 25178 name, tribosim name, value, unit
    struct Row {
        const char* iso;
        const char* name;
        double value;
        const char* unit;
    };
    const Row rows[] = {
        {"Sa", "ra", statistics.ra, "m"},
        {"Sq", "rq", statistics.rq, "m"},
        {"Ssk", "skewness", statistics.skewness, "1"},
        {"Sku", "kurtosis", statistics.kurtosis, "1"},
        {"Sp", "max_peak_height", statistics.max_peak_height, "m"},
        {"Sv", "max_valley_depth", statistics.max_valley_depth, "m"},
        {"Sz", "max_height", statistics.max_peak_height + statistics.max_valley_depth, "m"},
        {"Sdq", "rms_gradient", gradient.rms_gradient, "1"},
        {"Sdr", "developed_area_ratio", gradient.developed_area_ratio, "1"},
        {"", "rms_slope_x", statistics.rms_slope_x, "1"},
        {"", "rms_slope_y", statistics.rms_slope_y, "1"},
        {"", "correlation_length_x", statistics.correlation_length_x, "m"},
        {"", "correlation_length_y", statistics.correlation_length_y, "m"},
    };

    const fs::path out = options.text("out", (file.stem().string() + "-surface"));
    RunFolder folder(out, options.flag("force"));
    const fs::path dir = folder.path();
    fs::create_directories(dir / "figures");
    json summary = {{"file", file.string()},
                    {"format", surface.format},
                    {"channel", surface.channel},
                    {"points", {nx, ny}},
                    {"pixel_size", {surface.dx, surface.dy}},
                    {"form", form},
                    {"form_radius", fit.radius},
                    {"filled_fraction", filled_fraction},
                    {"statistics", json::object()}};
    std::cout << file.string() << ": " << surface.format << ", " << nx << " x " << ny << " points of "
              << number_text(surface.dx) << " x " << number_text(surface.dy) << " m"
              << (form == "none" ? "" : ", " + form + " removed")
              << (filled_fraction > 0.0 ? ", " + number_text(100.0 * filled_fraction) + " % filled (" + fill + ")" : "")
              << "\n";
    for (const Row& row : rows) {
        summary["statistics"][row.name] = {{"value", std::isfinite(row.value) ? json(row.value) : json(nullptr)},
                                           {"unit", row.unit},
                                           {"iso_25178", row.iso}};
        char line[160];
        std::snprintf(line, sizeof line, "  %-4s %-22s %14.6g %s\n", row.iso, row.name, row.value, row.unit);
        std::cout << line;
    }
    write_json(dir / "statistics.json", summary);
    write_spectrum_csv(dir / "psd_radial.csv", radial, "m4");
    write_spectrum_csv(dir / "psd_x.csv", along_x, "m3");
    write_spectrum_csv(dir / "psd_y.csv", along_y, "m3");
    for (int axis = 0; axis < 2; ++axis) {
        const std::vector<double>& acf = axis == 0 ? acf_x : acf_y;
        const double pixel = axis == 0 ? surface.dx : surface.dy;
        std::ostringstream csv;
        csv << "lag_m,autocorrelation\n";
        for (std::size_t k = 0; k < acf.size(); ++k)
            csv << number_text(static_cast<double>(k) * pixel) << ',' << number_text(acf[k]) << "\n";
        write_text(dir / (axis == 0 ? "acf_x.csv" : "acf_y.csv"), csv.str());
    }

    // figures: log-log spectra, the autocorrelations, the heights
    write_history_svg(dir / "figures" / "psd_radial.svg", "radially averaged PSD of " + file.filename().string(),
                      "wavenumber q (rad/m)", "C(q) (m^4)", {{"isotropic", "", radial.wavenumber, radial.density}},
                      true, true);
    write_history_svg(
        dir / "figures" / "psd_axes.svg", "1-D PSD along x and y of " + file.filename().string(),
        "wavenumber q (rad/m)", "C1(q) (m^3)",
        {{"along x", "", along_x.wavenumber, along_x.density}, {"along y", "", along_y.wavenumber, along_y.density}},
        true, true);
    auto lags = [](std::size_t count, double pixel) {
        std::vector<double> values(count);
        for (std::size_t k = 0; k < count; ++k) values[k] = static_cast<double>(k) * pixel * 1e6;
        return values;
    };
    write_history_svg(dir / "figures" / "acf.svg", "autocorrelation of " + file.filename().string(), "lag (um)",
                      "ACF (1)",
                      {{"along x", "", lags(acf_x.size(), surface.dx), acf_x},
                       {"along y", "", lags(acf_y.size(), surface.dy), acf_y}},
                      false);
    FieldFigureRow heights;
    heights.panels.push_back({"height", surface.height});
    heights.low = surface.height.minCoeff();
    heights.high = surface.height.maxCoeff();
    heights.value_label = "height (m)";
    write_field_svg(dir / "figures" / "height.svg", "height of " + file.filename().string(), surface.dx, surface.dy,
                    {heights});
    folder.commit();
    std::cout << "results: " << out.string() << "\n";
    return 0;
}

}  // namespace tribosim::kernel
