#include "tribosim/numerics/field_file.hpp"
#include "tribosim/numerics/npy.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <string_view>
#include <vector>

#include "tribosim/errors.hpp"

namespace tribosim::numerics {
namespace {

std::string location(const std::string& path, int line, int column = 0) {
    std::string where = path + ":" + std::to_string(line);
    if (column > 0) where += ":" + std::to_string(column);
    return where;
}

bool is_blank(char c) {
    return c == ' ' || c == '\t' || c == '\r' || c == '\f' || c == '\v';
}

// The numbers of one data line; `column` of each value for messages.
void parse_line(const std::string& text, const std::string& path, int line_number, std::vector<double>& values) {
    values.clear();
    const std::size_t n = text.size();
    std::size_t pos = 0;
    bool after_separator = false;  // a ',' or ';' was read and no value followed yet
    while (true) {
        while (pos < n && is_blank(text[pos])) ++pos;
        if (pos >= n) break;  // a trailing separator is tolerated
        const char c = text[pos];
        if (c == ',' || c == ';') {
            if (after_separator || values.empty())
                throw InputError(location(path, line_number, static_cast<int>(pos) + 1),
                                 std::string("empty value before '") + c + "'");
            after_separator = true;
            ++pos;
            continue;
        }
        std::size_t end = pos;
        while (end < n && !is_blank(text[end]) && text[end] != ',' && text[end] != ';') ++end;
        const std::string_view token(text.data() + pos, end - pos);
        std::string_view digits = token;
        if (!digits.empty() && digits.front() == '+') digits.remove_prefix(1);
        double value = 0.0;
        const auto result = std::from_chars(digits.data(), digits.data() + digits.size(), value);
        const int column = static_cast<int>(pos) + 1;
        if (result.ec == std::errc::result_out_of_range)
            throw InputError(location(path, line_number, column), "value '" + std::string(token) + "' is out of range");
        if (result.ec != std::errc() || result.ptr != digits.data() + digits.size())
            throw InputError(location(path, line_number, column), "'" + std::string(token) + "' is not a number");
        if (!std::isfinite(value))
            throw InputError(
                location(path, line_number, column),
                "value '" + std::string(token) + "' is not finite (missing data must be filled before import)");
        values.push_back(value);
        after_separator = false;
        pos = end;
    }
}

// Calls `row(line_number, values)` for every data line.
template <class RowHandler>
void for_each_data_line(const std::string& path, const TextOptions& options, RowHandler row) {
    std::error_code status_error;  // a FIFO blocks the open, a device never ends
    const auto status = std::filesystem::status(path, status_error);
    if (!status_error && std::filesystem::exists(status) && !std::filesystem::is_regular_file(status))
        throw InputError(path, "not a regular file (a directory, FIFO or device)");
    std::ifstream file(path);
    if (!file) throw InputError(path, "cannot open file");
    std::string text;
    std::vector<double> values;
    int line_number = 0;
    while (std::getline(file, text)) {
        ++line_number;
        if (line_number <= options.skip_lines) continue;
        const auto first = std::find_if_not(text.begin(), text.end(), is_blank);
        if (first == text.end() || *first == '#' || *first == '%') continue;
        parse_line(text, path, line_number, values);
        row(line_number, values);
    }
    if (file.bad()) throw InputError(path, "read error");
}

}  // namespace

Field read_matrix(const std::string& path, const TextOptions& options) {
    std::vector<double> data;
    std::size_t columns = 0;
    int first_line = 0;
    for_each_data_line(path, options, [&](int line_number, const std::vector<double>& values) {
        if (first_line == 0) {
            first_line = line_number;
            columns = values.size();
        } else if (values.size() != columns) {
            throw InputError(location(path, line_number), "row has " + std::to_string(values.size()) +
                                                              " values, expected " + std::to_string(columns) +
                                                              " (as in line " + std::to_string(first_line) + ")");
        }
        data.insert(data.end(), values.begin(), values.end());
        if (data.size() > kMaxNpyElements)  // the bound of the binary reader, for text as well
            throw InputError(location(path, line_number),
                             "more than " + std::to_string(kMaxNpyElements) + " values; refused");
    });
    if (data.empty()) throw InputError(path, "no data rows");
    const auto rows = static_cast<Eigen::Index>(data.size() / columns);
    Field height(rows, static_cast<Eigen::Index>(columns));
    std::copy(data.begin(), data.end(), height.data());
    return height;
}

GriddedPoints read_xyz(const std::string& path, const TextOptions& options) {
    struct Point {
        double x, y, z;
        int line;
    };
    std::vector<Point> points;
    for_each_data_line(path, options, [&](int line_number, const std::vector<double>& values) {
        if (values.size() != 3)
            throw InputError(location(path, line_number),
                             "expected 3 values (x y z), found " + std::to_string(values.size()));
        if (points.size() >= kMaxNpyElements)
            throw InputError(location(path, line_number),
                             "more than " + std::to_string(kMaxNpyElements) + " points; refused");
        points.push_back({values[0], values[1], values[2], line_number});
    });
    if (points.empty()) throw InputError(path, "no data rows");

    // Regular axis from the distinct coordinates: spacing = range / (count - 1).
    struct Axis {
        double origin = 0.0, spacing = 1.0;
        int count = 1;
    };
    auto axis_of = [&](auto coordinate, const char* name) {
        std::vector<double> values;
        values.reserve(points.size());
        for (const auto& p : points) values.push_back(coordinate(p));
        std::sort(values.begin(), values.end());
        const double range = values.back() - values.front();
        Axis axis;
        axis.origin = values.front();
        const double merge = 1e-9 * std::max(range, std::abs(values.front()) + 1e-300);
        for (std::size_t k = 1; k < values.size(); ++k)
            if (values[k] - values[k - 1] > merge) ++axis.count;
        if (axis.count > 1) axis.spacing = range / (axis.count - 1);
        // every coordinate on the regular axis within 1e-3 spacing
        for (const auto& p : points) {
            const double index = (coordinate(p) - axis.origin) / axis.spacing;
            if (std::abs(index - std::round(index)) > 1e-3)
                throw InputError(location(path, p.line), std::string(name) + " = " + std::to_string(coordinate(p)) +
                                                             " is not on a regular grid of spacing " +
                                                             std::to_string(axis.spacing));
        }
        return axis;
    };
    const Axis x_axis = axis_of([](const Point& p) { return p.x; }, "x");
    const Axis y_axis = axis_of([](const Point& p) { return p.y; }, "y");
    // every grid point appears once: fewer points than the grid they span is refused before the
    // grid is allocated (scattered points span count_x * count_y cells: a 138 kB file, 1.2 GB);
    // more points than cells means a repeated point, found with its line below
    const std::size_t cells = static_cast<std::size_t>(x_axis.count) * static_cast<std::size_t>(y_axis.count);
    if (cells > points.size())
        throw InputError(path, "grid points are missing: " + std::to_string(points.size()) + " points for a " +
                                   std::to_string(x_axis.count) + " x " + std::to_string(y_axis.count) +
                                   " grid (an x-y-z file holds every point of its grid once)");
    GriddedPoints result;
    result.dx = x_axis.spacing;
    result.dy = y_axis.spacing;
    result.height = Field::Constant(x_axis.count, y_axis.count, NAN);
    std::vector<int> line_of(static_cast<std::size_t>(x_axis.count) * y_axis.count, 0);
    for (const auto& p : points) {
        const auto i = static_cast<int>(std::lround((p.x - x_axis.origin) / x_axis.spacing));
        const auto j = static_cast<int>(std::lround((p.y - y_axis.origin) / y_axis.spacing));
        int& seen = line_of[static_cast<std::size_t>(i) * y_axis.count + j];
        if (seen != 0)
            throw InputError(location(path, p.line), "point (" + std::to_string(p.x) + ", " + std::to_string(p.y) +
                                                         ") repeats the point of line " + std::to_string(seen));
        seen = p.line;
        result.height(i, j) = p.z;
    }
    for (int i = 0; i < x_axis.count; ++i)
        for (int j = 0; j < y_axis.count; ++j)
            if (line_of[static_cast<std::size_t>(i) * y_axis.count + j] == 0)
                throw InputError(path, "grid point x = " + std::to_string(x_axis.origin + i * x_axis.spacing) +
                                           ", y = " + std::to_string(y_axis.origin + j * y_axis.spacing) +
                                           " is missing: " + std::to_string(points.size()) + " points for a " +
                                           std::to_string(x_axis.count) + " x " + std::to_string(y_axis.count) +
                                           " grid");
    return result;
}

void check_finite(const Field& height, const std::string& path) {
    for (Eigen::Index i = 0; i < height.rows(); ++i)
        for (Eigen::Index j = 0; j < height.cols(); ++j)
            if (!std::isfinite(height(i, j)))
                throw InputError(path, "element (" + std::to_string(i) + ", " + std::to_string(j) +
                                           ") is not finite (missing data must be filled before import)");
}

Field read_field_file(const std::string& path) {
    const bool npy = path.size() >= 4 && path.compare(path.size() - 4, 4, ".npy") == 0;
    Field field = npy ? read_npy_field(path) : read_matrix(path, TextOptions{});
    check_finite(field, path);
    return field;
}

}  // namespace tribosim::numerics
