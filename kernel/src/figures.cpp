#include "figures.hpp"

#include <zlib.h>
#include <algorithm>
#include <array>
#include <cmath>
#include <fstream>
#include <sstream>

namespace tribosim::kernel {

namespace {

// Viridis control points (t = 0, 0.25, 0.5, 0.75, 1), linearly interpolated.
std::array<unsigned char, 3> colour(double t) {
    static const double stops[5][3] = {{68, 1, 84}, {59, 82, 139}, {33, 145, 140}, {94, 201, 98}, {253, 231, 37}};
    t = std::clamp(t, 0.0, 1.0) * 4.0;
    int k = std::min(3, static_cast<int>(t));
    double f = t - k;
    std::array<unsigned char, 3> rgb{};
    for (int c = 0; c < 3; ++c)
        rgb[c] = static_cast<unsigned char>(std::lround(stops[k][c] + f * (stops[k + 1][c] - stops[k][c])));
    return rgb;
}

void put_u32(std::string& out, unsigned long value) {
    for (int shift = 24; shift >= 0; shift -= 8) out += static_cast<char>((value >> shift) & 0xff);
}

void chunk(std::ofstream& out, const char* type, const std::string& data) {
    std::string block;
    put_u32(block, data.size());
    std::string body = std::string(type, 4) + data;
    block += body;
    put_u32(block, crc32(0L, reinterpret_cast<const Bytef*>(body.data()), static_cast<uInt>(body.size())));
    out.write(block.data(), static_cast<std::streamsize>(block.size()));
}

std::string format(double value) {
    std::ostringstream text;
    text << value;
    return text.str();
}

}  // namespace

bool write_field_png(const std::filesystem::path& file, const Field& field) {
    if (field.size() == 0) return false;
    const int rows = static_cast<int>(field.rows()), cols = static_cast<int>(field.cols());
    const int scale = std::max(1, 256 / std::max(1, std::min(rows, cols)));
    const int width = cols * scale, height = rows * scale;
    double low = field.minCoeff(), high = field.maxCoeff();
    if (!std::isfinite(low) || !std::isfinite(high)) return false;
    double span = high > low ? high - low : 1.0;
    std::string raw;
    raw.reserve(static_cast<std::size_t>(height) * (1 + 3 * width));
    for (int y = 0; y < height; ++y) {
        raw += '\0';  // filter: none
        for (int x = 0; x < width; ++x) {
            auto rgb = colour((field(y / scale, x / scale) - low) / span);
            raw.append(reinterpret_cast<const char*>(rgb.data()), 3);
        }
    }
    uLongf size = compressBound(static_cast<uLong>(raw.size()));
    std::string compressed(size, '\0');
    compress2(reinterpret_cast<Bytef*>(compressed.data()), &size, reinterpret_cast<const Bytef*>(raw.data()),
              static_cast<uLong>(raw.size()), 6);
    compressed.resize(size);
    std::ofstream out(file, std::ios::binary);
    out.write("\x89PNG\r\n\x1a\n", 8);
    std::string header;
    put_u32(header, width);
    put_u32(header, height);
    header += std::string("\x08\x02\x00\x00\x00", 5);  // 8 bit RGB
    chunk(out, "IHDR", header);
    chunk(out, "IDAT", compressed);
    chunk(out, "IEND", "");
    return static_cast<bool>(out);
}

void write_transition_svg(const std::filesystem::path& file, const std::string& title,
                          const std::vector<DiagramPoint>& transition,
                          const std::vector<std::pair<std::string, std::vector<DiagramPoint>>>& references) {
    const double width = 640, height = 480, left = 80, right = 160, top = 50, bottom = 60;
    double max_speed = 0, max_load = 0;
    auto extend = [&](const std::vector<DiagramPoint>& points) {
        for (const auto& p : points) {
            max_speed = std::max(max_speed, p.speed);
            max_load = std::max(max_load, p.load);
        }
    };
    extend(transition);
    for (const auto& [label, points] : references) extend(points);
    auto nice = [](double value) {
        if (!(value > 0)) return 1.0;
        double magnitude = std::pow(10.0, std::floor(std::log10(value)));
        for (double step : {1.0, 2.0, 2.5, 5.0, 10.0})
            if (step * magnitude >= value) return step * magnitude;
        return 10 * magnitude;
    };
    max_speed = nice(max_speed * 1.1);
    max_load = nice(max_load * 1.1);
    const double plot_w = width - left - right, plot_h = height - top - bottom;
    auto sx = [&](double speed) { return left + plot_w * speed / max_speed; };
    auto sy = [&](double load) { return top + plot_h * (1 - load / max_load); };

    std::ostringstream svg;
    svg << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << width << "\" height=\"" << height
        << "\" font-family=\"Helvetica, Arial, sans-serif\" font-size=\"13\">\n"
        << "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n"
        << "<text x=\"" << width / 2 << "\" y=\"28\" text-anchor=\"middle\" font-size=\"15\">" << title << "</text>\n";
    // severe region: right of the transition line
    std::vector<DiagramPoint> sorted = transition;
    std::sort(sorted.begin(), sorted.end(),
              [](const DiagramPoint& a, const DiagramPoint& b) { return a.load < b.load; });
    if (sorted.size() >= 2) {
        svg << "<polygon fill=\"#f4cccc\" points=\"";
        for (const auto& p : sorted) svg << sx(p.speed) << "," << sy(p.load) << " ";
        svg << sx(max_speed) << "," << sy(sorted.back().load) << " " << sx(max_speed) << "," << sy(sorted.front().load)
            << "\"/>\n";
        svg << "<polyline fill=\"none\" stroke=\"#b00\" stroke-width=\"2\" points=\"";
        for (const auto& p : sorted) svg << sx(p.speed) << "," << sy(p.load) << " ";
        svg << "\"/>\n";
        svg << "<text x=\"" << sx(max_speed) - 10 << "\" y=\"" << sy(sorted.back().load) + 20
            << "\" text-anchor=\"end\" fill=\"#b00\">severe</text>\n";
        svg << "<text x=\"" << left + 10 << "\" y=\"" << sy(sorted.front().load) - 10
            << "\" fill=\"#060\">mild</text>\n";
    }
    for (const auto& p : sorted)
        svg << "<circle cx=\"" << sx(p.speed) << "\" cy=\"" << sy(p.load) << "\" r=\"4\" fill=\"#b00\"/>\n";
    static const char* colours[] = {"#1f77b4", "#2ca02c", "#9467bd", "#ff7f0e"};
    double legend_y = top + 10;
    svg << "<line x1=\"" << width - right + 15 << "\" y1=\"" << legend_y << "\" x2=\"" << width - right + 35
        << "\" y2=\"" << legend_y << "\" stroke=\"#b00\" stroke-width=\"2\"/><text x=\"" << width - right + 40
        << "\" y=\"" << legend_y + 4 << "\">computed</text>\n";
    for (std::size_t r = 0; r < references.size(); ++r) {
        const char* c = colours[r % 4];
        for (const auto& p : references[r].second)
            svg << "<rect x=\"" << sx(p.speed) - 4 << "\" y=\"" << sy(p.load) - 4
                << "\" width=\"8\" height=\"8\" fill=\"none\" stroke=\"" << c << "\" stroke-width=\"2\"/>\n";
        legend_y += 20;
        svg << "<rect x=\"" << width - right + 21 << "\" y=\"" << legend_y - 4
            << "\" width=\"8\" height=\"8\" fill=\"none\" stroke=\"" << c << "\" stroke-width=\"2\"/><text x=\""
            << width - right + 40 << "\" y=\"" << legend_y + 4 << "\">" << references[r].first << "</text>\n";
    }
    // axes and ticks
    svg << "<rect x=\"" << left << "\" y=\"" << top << "\" width=\"" << plot_w << "\" height=\"" << plot_h
        << "\" fill=\"none\" stroke=\"black\"/>\n";
    for (int i = 0; i <= 5; ++i) {
        double speed = max_speed * i / 5, load = max_load * i / 5;
        svg << "<line x1=\"" << sx(speed) << "\" y1=\"" << top + plot_h << "\" x2=\"" << sx(speed) << "\" y2=\""
            << top + plot_h + 5 << "\" stroke=\"black\"/><text x=\"" << sx(speed) << "\" y=\"" << top + plot_h + 20
            << "\" text-anchor=\"middle\">" << format(speed) << "</text>\n";
        svg << "<line x1=\"" << left - 5 << "\" y1=\"" << sy(load) << "\" x2=\"" << left << "\" y2=\"" << sy(load)
            << "\" stroke=\"black\"/><text x=\"" << left - 8 << "\" y=\"" << sy(load) + 4 << "\" text-anchor=\"end\">"
            << format(load) << "</text>\n";
    }
    svg << "<text x=\"" << left + plot_w / 2 << "\" y=\"" << height - 15
        << "\" text-anchor=\"middle\">sliding speed (m/s)</text>\n"
        << "<text transform=\"translate(22," << top + plot_h / 2
        << ") rotate(-90)\" text-anchor=\"middle\">load (N)</text>\n"
        << "</svg>\n";
    std::ofstream(file) << svg.str();
}

}  // namespace tribosim::kernel
