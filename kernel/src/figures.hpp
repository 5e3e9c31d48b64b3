#pragma once
// Figures of a run folder: PNG colour maps of surface fields, an SVG transition diagram, SVG
// histories of variants side by side and an SVG map of a scalar over a two-parameter grid sweep.
#include <filesystem>
#include <string>
#include <vector>

#include "json_util.hpp"
#include "png.hpp"
#include "tribosim/grid.hpp"

namespace tribosim::kernel {

// The smallest and largest finite value of a field ((inf, -inf) when it has none).
std::pair<double, double> finite_range(const Field& field);

// Colour map of a field: x (the sliding direction) to the right, y upwards; one pixel per cell,
// enlarged by an integer factor to at least 256 pixels on the shorter side. Colours: viridis
// from `low` to `high` (clamped outside), or with `diverging` blue - white - red (differences,
// white at the middle of the range); a cell without a finite value is grey.
RgbImage field_image(const Field& field, double low, double high, bool diverging = false);
// field_image as a PNG file, on the given scale (shared across variants and increments) or on
// the field's own range. False for an empty field (or one without a finite value).
bool write_field_png(const std::filesystem::path& file, const Field& field, double low, double high);
bool write_field_png(const std::filesystem::path& file, const Field& field);

// Field panels side by side: every panel of a row shares the row's colour scale and colour bar
// (labelled with the quantity and its unit); axes x and y in micrometres, centred on the grid as
// Grid::x and Grid::y are. dx, dy: the cell size (m).
struct FieldPanel {
    std::string label;
    Field field;
};
struct FieldFigureRow {
    std::vector<FieldPanel> panels;
    double low = 0.0, high = 1.0;
    std::string value_label;  // "pressure (Pa)"
    bool diverging = false;   // differences: blue - white - red, symmetric range
};
void write_field_svg(const std::filesystem::path& file, const std::string& title, double dx, double dy,
                     const std::vector<FieldFigureRow>& rows);

struct DiagramPoint {
    double load = 0.0;   // N
    double speed = 0.0;  // m/s
};

// Load against transition speed, mild region left/below the line, severe right; reference
// point sets (label + points) overlaid.
void write_transition_svg(const std::filesystem::path& file, const std::string& title,
                          const std::vector<DiagramPoint>& transition,
                          const std::vector<std::pair<std::string, std::vector<DiagramPoint>>>& references);
// One transition line per labelled curve (variants of a bisection), each in its own colour with
// a legend entry; a single curve is drawn as above, its severe region shaded.
void write_transition_svg(const std::filesystem::path& file, const std::string& title,
                          const std::vector<std::pair<std::string, std::vector<DiagramPoint>>>& curves,
                          const std::vector<std::pair<std::string, std::vector<DiagramPoint>>>& references);

// One straight piece of an iso-line.
struct ContourSegment {
    double x0 = 0, y0 = 0, x1 = 0, y1 = 0;
};

// Marching squares: the pieces of the iso-line value = level on the rectilinear grid
// x[0..nx) by y[0..ny) (both ascending), values[j * nx + i] at (x[i], y[j]); crossings are
// linearly interpolated along the cell edges. Cells with a corner that is not finite (NaN for
// an excluded point) are skipped. A saddle cell is resolved by the mean of its corners.
std::vector<ContourSegment> contour_segments(const std::vector<double>& x, const std::vector<double>& y,
                                             const std::vector<double>& values, double level);

// Iso-values between low and high: 1-2-5 steps of each decade when `log` (both > 0), else
// about `count` evenly spaced round values strictly inside [low, high].
std::vector<double> contour_levels(double low, double high, bool log, int count = 6);

// A history: x against y; `status` empty or "ok" for a run that ended normally, else the
// run's status, shown in the legend ("name (not_converged)").
struct HistoryLine {
    std::string label;
    std::string status;
    std::vector<double> x, y;
};

// Every line overlaid, a legend with the labels; non-finite points (and non-positive ones
// with `log_y`) are left out. Axis labels are written as given (with their unit).
void write_history_svg(const std::filesystem::path& file, const std::string& title, const std::string& x_label,
                       const std::string& y_label, const std::vector<HistoryLine>& lines, bool log_y,
                       bool log_x = false);

struct MapFigure {
    std::string title;
    std::string x_label, y_label, value_label;  // with units
    std::vector<double> x, y;                   // ascending grid values
    std::vector<double> values;                 // values[j * nx + i]; NaN: no value
    std::vector<bool> severe;                   // failed points: marked, left out of the contours
    bool log = false;                           // log-spaced levels, interpolation in log10(value)
    std::vector<double> levels;                 // empty: contour_levels
    std::vector<std::pair<std::string, std::vector<std::pair<double, double>>>> references;  // (x, y)
    std::vector<std::pair<double, double>> transition;  // (x, y) of a transition line; may be empty
};

// Iso-value contours with labels, every grid point (mild: filled circle, severe: cross, no
// value: open circle), reference points, the transition line and a legend.
void write_map_svg(const std::filesystem::path& file, const MapFigure& map);

// Text safe inside SVG/XML elements and attributes.
std::string xml_escape(const std::string& text);

}  // namespace tribosim::kernel
