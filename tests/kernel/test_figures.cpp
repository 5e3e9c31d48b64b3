// Requirements: series.csv of a `cycles` load program has `cycle` = time / period after `load`;
// a variants run with outputs.series writes variants_series.csv (one block per variant, the
// values of its own series.csv) and figures/variants/<scalar>.svg (well-formed, one polyline per
// variant, a legend naming each and the status of one that stopped); the marching-squares
// contour passes through the exact iso-points of a field linear along cell edges; a grid sweep
// with sweep.map writes wear_map.csv and figures/wear_map.svg with failed points marked and
// left out of the contours, and a transition line from a bisection's run folder. (docs/workflows.md)
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>

#include "cli.hpp"
#include "figures.hpp"
#include "output.hpp"

using namespace tribosim::testing;
using tribosim::kernel::contour_levels;
using tribosim::kernel::contour_segments;
using tribosim::kernel::ContourSegment;
using json = nlohmann::json;
namespace fs = std::filesystem;

namespace {

struct Csv {
    std::vector<std::string> header;
    std::vector<std::vector<std::string>> rows;
    int column(const std::string& name) const {
        for (std::size_t c = 0; c < header.size(); ++c)
            if (header[c] == name) return static_cast<int>(c);
        FAIL("no column " << name);
        return -1;
    }
};

std::vector<std::string> split(const std::string& line) {
    std::vector<std::string> cells;
    std::stringstream stream(line);
    for (std::string cell; std::getline(stream, cell, ',');) cells.push_back(cell);
    if (!line.empty() && line.back() == ',') cells.emplace_back();
    return cells;
}

Csv read_csv(const std::string& path) {
    Csv csv;
    std::stringstream stream(read_file(path));
    std::string line;
    std::getline(stream, line);
    csv.header = split(line);
    while (std::getline(stream, line))
        if (!line.empty()) csv.rows.push_back(split(line));
    return csv;
}

void write_json_file(const std::string& path, const json& value) {
    std::ofstream(path) << value.dump(2);
}

// What an SVG holds, read with Python's XML parser (so a malformed file fails): the number of
// elements by tag and class, and every text.
struct SvgContent {
    bool parsed = false;
    std::map<std::string, int> tags;     // "polyline", "line", ...
    std::map<std::string, int> classes;  // "severe", "mild", "contour", ...
    std::vector<std::string> texts;
    std::string output;
};

SvgContent read_svg(const std::string& path) {
    const std::string script =
        "import json, sys, xml.etree.ElementTree as E\n"
        "root = E.parse(sys.argv[1]).getroot()\n"
        "tags, classes, texts = {}, {}, []\n"
        "for e in root.iter():\n"
        "    t = e.tag.split('}')[-1]\n"
        "    tags[t] = tags.get(t, 0) + 1\n"
        "    c = e.get('class')\n"
        "    if c: classes[c] = classes.get(c, 0) + 1\n"
        "    if t == 'text': texts.append(''.join(e.itertext()))\n"
        "print(json.dumps({'tags': tags, 'classes': classes, 'texts': texts}))\n";
    const std::string script_file = fs::path(path).parent_path() / "read_svg.py";
    std::ofstream(script_file) << script;
    SvgContent content;
    FILE* pipe =
        popen(("/usr/bin/python3 " + shell_quote(script_file) + " " + shell_quote(path) + " 2>&1").c_str(), "r");
    REQUIRE(pipe != nullptr);
    char buffer[4096];
    while (std::size_t n = std::fread(buffer, 1, sizeof buffer, pipe)) content.output.append(buffer, n);
    const int status = pclose(pipe);
    fs::remove(script_file);
    INFO(content.output);
    REQUIRE(status == 0);
    json parsed = json::parse(content.output);
    content.parsed = true;
    content.tags = parsed["tags"].get<std::map<std::string, int>>();
    content.classes = parsed["classes"].get<std::map<std::string, int>>();
    content.texts = parsed["texts"].get<std::vector<std::string>>();
    return content;
}

bool has_text(const SvgContent& svg, const std::string& text) {
    return std::find(svg.texts.begin(), svg.texts.end(), text) != svg.texts.end();
}

// Sphere R = 10 mm on a steel flat, 16 x 16 cells over 0.22 mm, Archard wear; a triangular load
// cycle 2..10 N of period 1 s, 8 increments per cycle, two cycles, sliding at 0.1 m/s.
json cycles_workflow() {
    return json::parse(R"({
      "schema": "tribosim.workflow/1",
      "description": "Sphere on flat under a triangular load cycle, Archard wear",
      "parameters": {"k": 1e-15},
      "scene": {
        "grid": {"points": [16, 16], "size": [2.2e-4, 2.2e-4], "boundary": "non_periodic"},
        "materials": {"steel": {"youngs_modulus": 210e9, "poisson_ratio": 0.3}},
        "bodies": {"ball": {"material": "steel"}, "plate": {"material": "steel", "speed": 0.1}}
      },
      "nodes": {
        "ball_shape": {"plugin": "surface.sphere", "params": {"body": "ball", "radius": 0.01}},
        "contact": {"plugin": "contact.polonsky_keer", "params": {"tolerance": 1e-10}},
        "wear": {"plugin": "wear.archard", "params": {"coefficient": "$k", "body": "plate"}}
      },
      "loop": {"type": "increments", "increments": 16, "time_step": 0.125,
               "load": {"cycles": {"minimum": 2.0, "maximum": 10.0, "period": 1.0}}},
      "outputs": {"scalars": ["wear.*"], "series": ["wear.wear_volume", "contact.max_pressure"]}
    })");
}

// Triangular load of the cycles program (minimum at t = 0, maximum at half a period).
double triangular_load(double time) {
    const double phase = std::fmod(time, 1.0);
    return 2.0 + 8.0 * (phase < 0.5 ? 2 * phase : 2 * (1 - phase));
}

}  // namespace

TEST_CASE("marching squares passes through the exact iso-points of x*y on a non-uniform grid", "[figures]") {
    // x*y is linear along every cell edge, so the interpolated crossings lie exactly on x*y = c.
    const std::vector<double> x{0.5, 1.0, 1.7, 2.5, 3.2, 4.0}, y{0.3, 1.1, 2.0, 2.6, 3.9};
    std::vector<double> values;
    for (double yj : y)
        for (double xi : x) values.push_back(xi * yj);
    for (double level : {1.5, 2.8, 6.1}) {
        INFO("level " << level);
        const auto segments = contour_segments(x, y, values, level);
        REQUIRE(!segments.empty());
        // every cell whose corner range spans the level holds one piece (no saddles: monotone)
        int crossed = 0;
        for (std::size_t j = 0; j + 1 < y.size(); ++j)
            for (std::size_t i = 0; i + 1 < x.size(); ++i)
                crossed += x[i] * y[j] <= level && x[i + 1] * y[j + 1] > level;
        CHECK(static_cast<int>(segments.size()) == crossed);
        std::map<std::pair<long long, long long>, int> ends;
        auto on_grid_line = [](double v, const std::vector<double>& grid) {
            return std::any_of(grid.begin(), grid.end(), [v](double g) { return std::abs(v - g) < 1e-12; });
        };
        for (const auto& s : segments)
            for (auto [px, py] : {std::pair{s.x0, s.y0}, std::pair{s.x1, s.y1}}) {
                CHECK(px * py == Approx(level).epsilon(1e-12));
                CHECK((on_grid_line(px, x) || on_grid_line(py, y)));
                ++ends[{std::llround(px * 1e9), std::llround(py * 1e9)}];
            }
        // one connected line: interior points shared by two pieces, two open ends on the border
        int open_ends = 0;
        for (const auto& [point, count] : ends) {
            CHECK(count <= 2);
            open_ends += count == 1;
        }
        CHECK(open_ends == 2);
    }
}

TEST_CASE("marching squares resolves a saddle by the cell mean and skips cells with an excluded corner", "[figures]") {
    // corners (0,0) = 1, (1,0) = -1, (1,1) = 2, (0,1) = -1; mean 0.25 > 0: the positive corners join,
    // the pieces cut off the negative corners (1,0) and (0,1)
    const std::vector<double> x{0, 1}, y{0, 1};
    auto segments = contour_segments(x, y, {1, -1, -1, 2}, 0.0);
    REQUIRE(segments.size() == 2);
    // crossings: bottom at x = 0.5, right at y = 1/3, top at x = 1/3, left at y = 0.5
    CHECK(segments[0].x0 == Approx(0.5));
    CHECK(segments[0].y0 == Approx(0.0).margin(1e-15));
    CHECK(segments[0].x1 == Approx(1.0));
    CHECK(segments[0].y1 == Approx(1.0 / 3));
    CHECK(segments[1].x0 == Approx(1.0 / 3));
    CHECK(segments[1].y0 == Approx(1.0));
    CHECK(segments[1].x1 == Approx(0.0).margin(1e-15));
    CHECK(segments[1].y1 == Approx(0.5));
    // mean -0.25 < 0: the negative corners join, the pieces cut off (0,0) and (1,1)
    segments = contour_segments(x, y, {1, -1, -1, 0.0}, -0.1);
    REQUIRE(segments.size() == 2);
    CHECK(segments[0].x0 == Approx(0.0).margin(1e-15));  // left edge first: around (0,0)
    CHECK(segments[0].y1 == Approx(0.0).margin(1e-15));

    // an excluded (NaN) point removes the four cells around it and nothing else
    const std::vector<double> gx{0, 1, 2, 3}, gy{0, 1, 2, 3};
    std::vector<double> field;
    for (double yj : gy)
        for (double xi : gx) field.push_back(xi + yj);
    const auto full = contour_segments(gx, gy, field, 2.5);
    field[1 * 4 + 1] = NAN;  // (1, 1)
    const auto holed = contour_segments(gx, gy, field, 2.5);
    CHECK(full.size() == 5);  // x + y = 2.5 crosses five of the nine cells
    for (const auto& s : holed) CHECK((s.x0 > 2 - 1e-12 || s.y0 > 2 - 1e-12 || s.x1 > 2 - 1e-12 || s.y1 > 2 - 1e-12));
    CHECK(holed.size() == 2);  // of its five cells, (0,1), (1,1) and (1,0) touch the excluded point
}

TEST_CASE("contour levels are 1-2-5 per decade on a log map and round steps on a linear one", "[figures]") {
    const auto decades = contour_levels(3e-7, 4e-5, true);
    const std::vector<double> expected{5e-7, 1e-6, 2e-6, 5e-6, 1e-5, 2e-5};
    REQUIRE(decades.size() == expected.size());
    for (std::size_t k = 0; k < expected.size(); ++k) CHECK(decades[k] == Approx(expected[k]).epsilon(1e-12));
    const auto wide = contour_levels(2e-9, 3e-3, true);  // six decades: the decades only
    REQUIRE(wide.size() == 6);
    for (std::size_t k = 0; k < wide.size(); ++k) CHECK(wide[k] == Approx(std::pow(10.0, -8.0 + k)));
    const auto linear = contour_levels(0.0, 10.0, false, 5);
    CHECK(linear == std::vector<double>{2, 4, 6, 8});
    CHECK(contour_levels(-1.0, 1.0, true).empty());  // no log levels through zero
}

TEST_CASE("a cycles load program gives series.csv a cycle column after load", "[figures]") {
    const std::string dir = fresh_directory("figures_cycle");
    json workflow = cycles_workflow();
    write_json_file(dir + "/cycles.json", workflow);
    CliResult result =
        run_tribosim("run " + shell_quote(dir + "/cycles.json") + " --quiet --out " + shell_quote(dir + "/run"));
    INFO(result.output);
    REQUIRE(result.exit_code == 0);
    Csv series = read_csv(dir + "/run/series.csv");
    REQUIRE(series.header.size() > 5);
    CHECK(std::vector<std::string>(series.header.begin(), series.header.begin() + 5) ==
          std::vector<std::string>{"increment", "time", "load", "cycle", "sliding_distance"});
    REQUIRE(series.rows.size() == 16);
    const int volume = series.column("wear.wear_volume");
    double expected_volume = 0.0;
    for (std::size_t k = 0; k < series.rows.size(); ++k) {
        const auto& row = series.rows[k];
        const double time = 0.125 * (k + 1);
        CHECK(std::stod(row[1]) == Approx(time));
        CHECK(std::stod(row[3]) == Approx(time / 1.0).epsilon(1e-12));  // cycle = t / period
        CHECK(std::floor(std::stod(row[3]) + 1e-12) == std::floor((k + 1) / 8.0));
        CHECK(std::stod(row[2]) == Approx(triangular_load(time)).epsilon(1e-9));
        // Archard: the worn volume grows by k F ds, whatever the pressure distribution
        expected_volume += 1e-15 * triangular_load(time) * 0.1 * 0.125;
        CHECK(std::stod(row[volume]) == Approx(expected_volume).epsilon(1e-6));
    }
}

TEST_CASE("variants with series: variants_series.csv and one overlaid figure per series scalar", "[figures]") {
    const std::string dir = fresh_directory("figures_variants");
    json workflow = cycles_workflow();
    // double_k: twice the wear coefficient. overload: cycles up to 60 N on a hardness cap of 1 GPa over
    // the 4.84e-8 m^2 domain, which carries at most 48.4 N: the contact carries 16.5, 31 and 45.5 N
    // and refuses the 60 N of increment 3 (bad input, exit 2)
    workflow["variants"] = {{"double_k", {{"parameters.k", 2e-15}}},
                            {"overload",
                             {{"nodes.contact.params.hardness_cap", true},
                              {"nodes.contact.params.hardness", 1e9},
                              {"loop.load.cycles.maximum", 60.0}}}};
    workflow["outputs"]["series_log_y"] = json::array({"wear.wear_volume"});
    workflow["outputs"]["units"] = {{"wear.wear_volume", "m^3"}, {"contact.max_pressure", "Pa"}};
    write_json_file(dir + "/variants.json", workflow);
    CliResult result =
        run_tribosim("run " + shell_quote(dir + "/variants.json") + " --quiet --out " + shell_quote(dir + "/run"));
    INFO(result.output);
    REQUIRE(result.exit_code == 2);  // the overload variant's InputError
    const std::string run = dir + "/run";
    Csv all = read_csv(run + "/variants_series.csv");
    CHECK(all.header == std::vector<std::string>{"variant", "increment", "time", "load", "cycle", "wear.wear_volume",
                                                 "contact.max_pressure"});
    std::map<std::string, std::vector<std::vector<std::string>>> blocks;
    std::vector<std::string> order;
    for (const auto& row : all.rows) {
        if (order.empty() || order.back() != row[0]) order.push_back(row[0]);
        blocks[row[0]].push_back(row);
    }
    CHECK(order == std::vector<std::string>{"base", "double_k", "overload"});  // one block each
    CHECK(blocks["base"].size() == 16);
    CHECK(blocks["double_k"].size() == 16);
    CHECK(blocks["overload"].size() == 3);  // 16.5, 31, 45.5 N carried; 60 N refused
    for (const auto& name : order) {
        Csv own = read_csv(run + "/variants/" + name + "/series.csv");
        REQUIRE(own.rows.size() == blocks[name].size());
        for (std::size_t k = 0; k < own.rows.size(); ++k)
            for (std::size_t c = 1; c < all.header.size(); ++c)
                CHECK(blocks[name][k][c] == own.rows[k][own.column(all.header[c])]);
    }
    // Archard volume is linear in k: double_k wears exactly twice as much at every increment
    for (std::size_t k = 0; k < 16; ++k)
        CHECK(std::stod(blocks["double_k"][k][5]) == Approx(2 * std::stod(blocks["base"][k][5])).epsilon(1e-9));

    for (const std::string scalar : {"wear.wear_volume", "contact.max_pressure"}) {
        INFO(scalar);
        const std::string file = run + "/figures/variants/" + scalar + ".svg";
        REQUIRE(fs::exists(file));
        SvgContent svg = read_svg(file);
        CHECK(svg.tags["polyline"] == 3);  // one line per variant
        CHECK(has_text(svg, "base"));
        CHECK(has_text(svg, "double_k"));
        CHECK(has_text(svg, "overload (bad_input)"));  // its status, never silently as a result
        CHECK(has_text(svg, "load cycles, time / period (1)"));
        CHECK(has_text(svg, scalar == "wear.wear_volume" ? "wear.wear_volume (m^3)" : "contact.max_pressure (Pa)"));
    }
    // log y: decade ticks on the wear volume (1e-16 .. 1e-14 m^3)
    CHECK(has_text(read_svg(run + "/figures/variants/wear.wear_volume.svg"), "1e-15"));
}

namespace {
// flash temperature of a sphere on a flat (mu = 0.3), failed above 400 K (criterion.max_temperature)
json flash_map_workflow() {
    return json::parse(R"({
      "schema": "tribosim.workflow/1",
      "description": "Flash temperature map of a sphere on a flat",
      "parameters": {"load": 5.0, "speed": 1.0},
      "scene": {
        "grid": {"points": [16, 16], "size": [2.2e-4, 2.2e-4], "boundary": "non_periodic"},
        "materials": {"steel": {"youngs_modulus": 210e9, "poisson_ratio": 0.3, "conductivity": 45,
                                "density": 7800, "specific_heat": 470}},
        "bodies": {"ball": {"material": "steel", "bulk_temperature": 293.15},
                   "plate": {"material": "steel", "speed": "$speed", "bulk_temperature": 293.15}}
      },
      "nodes": {
        "ball_shape": {"plugin": "surface.sphere", "params": {"body": "ball", "radius": 0.01}},
        "contact": {"plugin": "contact.polonsky_keer", "params": {"tolerance": 1e-8}},
        "friction": {"plugin": "friction.constant", "params": {"mu": 0.3}},
        "thermal": {"plugin": "thermal.flash", "params": {}},
        "blok": {"plugin": "criterion.max_temperature", "params": {"critical_temperature": 400}}
      },
      "loop": {"type": "single", "load": "$load"},
      "outputs": {"scalars": ["thermal.max_temperature", "blok.failed"], "units": {"thermal.max_temperature": "K"}}
    })");
}

}  // namespace

TEST_CASE("a grid sweep map: severe points marked and left out of the contours, a bisection's transition overlaid",
          "[figures]") {
    const std::string dir = fresh_directory("figures_map");
    json workflow = flash_map_workflow();
    json bisect = workflow;
    bisect["sweep"] = {
        {"bisect",
         {{"path", "parameters.speed"}, {"low", 0.25}, {"high", 8}, {"resolution", 0.05}, {"until", "blok.failed"}}},
        {"over", {{"parameters.load", {2, 5, 10, 20}}}}};
    write_json_file(dir + "/bisect.json", bisect);
    CliResult result =
        run_tribosim("run " + shell_quote(dir + "/bisect.json") + " --quiet --out " + shell_quote(dir + "/bisect"));
    INFO(result.output);
    REQUIRE(result.exit_code == 0);

    json map = workflow;
    map["sweep"] = {{"grid", {{"parameters.load", {2, 5, 10, 20}}, {"parameters.speed", {0.5, 1, 2, 4}}}},
                    {"map",
                     {{"scalar", "thermal.max_temperature"},
                      {"x", "parameters.speed"},
                      {"y", "parameters.load"},
                      {"failed", "blok.failed"},
                      {"transition", "bisect"}}},
                    {"reference_points", {{"label", "measured"}, {"speed", {1.5, 3}}, {"load", {15, 5}}}}};
    write_json_file(dir + "/map.json", map);
    result = run_tribosim("run " + shell_quote(dir + "/map.json") + " --quiet --out " + shell_quote(dir + "/map"));
    INFO(result.output);
    REQUIRE(result.exit_code == 0);
    Csv csv = read_csv(dir + "/map/wear_map.csv");
    CHECK(csv.header == std::vector<std::string>{"parameters.speed", "parameters.load", "thermal.max_temperature",
                                                 "status", "severe"});
    REQUIRE(csv.rows.size() == 16);
    Csv transition = read_csv(dir + "/bisect/transition.csv");
    std::map<double, double> transition_speed;
    for (const auto& row : transition.rows) transition_speed[std::stod(row[0])] = std::stod(row[1]);
    int severe = 0;
    for (const auto& row : csv.rows) {
        INFO(row[0] << " m/s, " << row[1] << " N: " << row[2] << " K");
        const double speed = std::stod(row[0]), load = std::stod(row[1]), temperature = std::stod(row[2]);
        CHECK(row[3] == "ok");
        // severe exactly where the flash temperature exceeds the critical 400 K ...
        CHECK((row[4] == "1") == (temperature > 400.0));
        // ... which is above the bisected transition speed of that load (resolution 0.05 m/s)
        if (std::abs(speed - transition_speed.at(load)) > 0.05)
            CHECK((row[4] == "1") == (speed > transition_speed.at(load)));
        severe += row[4] == "1";
    }
    CHECK(severe > 0);
    CHECK(severe < 16);
    SvgContent svg = read_svg(dir + "/map/figures/wear_map.svg");
    CHECK(svg.classes["severe"] == severe);
    CHECK(svg.classes["mild"] == 16 - severe);
    CHECK(svg.classes["transition"] == 1);
    CHECK(svg.classes["reference"] == 2);
    CHECK(svg.classes["contour"] >= 1);
    CHECK(has_text(svg, "parameters.speed (m/s)"));
    CHECK(has_text(svg, "parameters.load (N)"));
    CHECK(has_text(svg, "thermal.max_temperature (K)"));
    CHECK(has_text(svg, "severe (failed)"));
    CHECK(has_text(svg, "measured"));
    CHECK(has_text(svg, "Flash temperature map of a sphere on a flat"));

    // a map needs its axes among the grid's paths; a transition line must have the map's axes
    json wrong = map;
    wrong["sweep"]["map"]["x"] = "parameters.sped";
    write_json_file(dir + "/wrong_axis.json", wrong);
    result = run_tribosim("validate " + shell_quote(dir + "/wrong_axis.json"));
    CHECK(result.exit_code == 2);
    CHECK_THAT(result.output, Catch::Contains("sweep.map.x"));
    std::ofstream(dir + "/other.csv")
        << "parameters.radius,transition,parameters.speed_low,parameters.speed_high\n1,2,1,3\n";
    wrong = map;
    wrong["sweep"]["map"]["transition"] = "other.csv";
    write_json_file(dir + "/wrong_transition.json", wrong);
    result = run_tribosim("run " + shell_quote(dir + "/wrong_transition.json") + " --quiet --out " +
                          shell_quote(dir + "/wrong"));
    CHECK(result.exit_code == 2);
    CHECK_THAT(result.output, Catch::Contains("sweep.map.transition"));
    CHECK(!fs::exists(dir + "/wrong"));
    result = run_tribosim("validate " + shell_quote(dir + "/wrong_transition.json"));  // checked before running
    CHECK(result.exit_code == 2);
    CHECK_THAT(result.output, Catch::Contains("sweep.map.transition"));
    // a scalar no point produced is reported (after the points ran, when it is first known)
    json typo = map;
    typo["sweep"]["map"]["scalar"] = "thermal.max_temprature";
    write_json_file(dir + "/typo.json", typo);
    result = run_tribosim("run " + shell_quote(dir + "/typo.json") + " --quiet --out " + shell_quote(dir + "/typo"));
    CHECK(result.exit_code == 2);
    CHECK_THAT(result.output, Catch::Contains("sweep.map.scalar") && Catch::Contains("thermal.max_temperature,"));
    CHECK(!fs::exists(dir + "/typo"));
    wrong["sweep"]["map"]["transition"] = "no_such_run";
    write_json_file(dir + "/missing_transition.json", wrong);
    result = run_tribosim("validate " + shell_quote(dir + "/missing_transition.json"));
    CHECK(result.exit_code == 2);
    CHECK_THAT(result.output, Catch::Contains("no_such_run"));
}

TEST_CASE("a log map draws log-spaced labelled contours and marks a severe point", "[figures]") {
    // value = 3e-9 * 10^(x + y); in log10(value) the iso-lines x + y = const are straight
    tribosim::kernel::MapFigure map;
    map.title = "log map";
    map.x_label = "x (m)";
    map.y_label = "y (m)";
    map.value_label = "value (1)";
    map.x = {0, 1, 2, 3};
    map.y = {0, 1, 2};
    for (double yj : map.y)
        for (double xi : map.x) map.values.push_back(3e-9 * std::pow(10.0, xi + yj));
    map.severe.assign(map.values.size(), false);
    map.severe[2 * 4 + 3] = true;  // (3, 2): the largest value, 3e-4
    map.log = true;
    const std::string dir = fresh_directory("figures_log_map");
    tribosim::kernel::write_map_svg(dir + "/map.svg", map);
    SvgContent svg = read_svg(dir + "/map.svg");
    // without the severe 3e-4, the mild values span 3e-9 .. 3e-5, more than four decades of
    // 1-2-5 steps: the decades 1e-8 .. 1e-5
    CHECK(svg.classes["contour"] == 4);
    for (const char* label : {"1e-08", "1e-07", "1e-06", "1e-05"}) CHECK(has_text(svg, label));
    CHECK(!has_text(svg, "0.0001"));
    CHECK(svg.classes["severe"] == 1);
    CHECK(svg.classes["mild"] == 11);
    CHECK(has_text(svg, "contours (log-spaced): 4 levels"));
}

TEST_CASE("cycles.csv: one row per load cycle, values at the cycle's end and at its peak load") {
    using tribosim::kernel::LoadProgram;
    using tribosim::kernel::SeriesTable;
    LoadProgram load;
    load.kind = LoadProgram::Kind::cycles;
    load.minimum = 0.0;
    load.maximum = 2.0;
    load.period = 0.4;
    // 4 increments per cycle (dt = 0.1), 2.5 cycles; t accumulates as a sum of 0.1 to test the
    // tolerance at t = k period
    SeriesTable series;
    series.columns = {"increment", "time", "load", "node.volume", "node.friction"};
    double t = 0.0, volume = 0.0;
    for (int n = 0; n < 10; ++n) {
        t += 0.1;
        volume += 1.0 + n;
        series.rows.push_back({static_cast<double>(n), t, load.at(t), volume, 0.1 * n});
    }
    const SeriesTable cycles = tribosim::kernel::cycle_table(series, load);
    REQUIRE(cycles.rows.size() == 3);
    REQUIRE(cycles.column("node.volume@peak") >= 0);
    const auto at = [&](std::size_t row, const char* name) { return cycles.rows[row][cycles.column(name)]; };
    for (std::size_t k = 0; k < 3; ++k) {
        CHECK(at(k, "cycle") == static_cast<double>(k + 1));
        CHECK(at(k, "peak_load") == Approx(2.0));
        CHECK(at(k, "peak_increment") == static_cast<double>(4 * k + 1));  // t = 0.2 + 0.4 k
        CHECK(at(k, "node.friction@peak") == Approx(0.1 * (4 * k + 1)));
    }
    CHECK(at(0, "complete") == 1.0);
    CHECK(at(1, "complete") == 1.0);
    CHECK(at(2, "complete") == 0.0);  // 2 of its 4 increments ran
    CHECK(at(0, "increments") == 4.0);
    CHECK(at(2, "increments") == 2.0);
    CHECK(at(0, "node.volume") == Approx(1 + 2 + 3 + 4));  // end of cycle 1: increments 0..3
    CHECK(at(1, "node.volume") == Approx(36.0));           // 1 + ... + 8
    CHECK(at(2, "node.volume") == Approx(55.0));
    // no cycles program: no table
    load.kind = LoadProgram::Kind::constant;
    CHECK(tribosim::kernel::cycle_table(series, load).rows.empty());
}

TEST_CASE("a map with {\"bisect\": ...} as its transition runs that bisection first, in one job", "[figures]") {
    const std::string dir = fresh_directory("figures_map_bisect");
    json bisect = flash_map_workflow();
    const json bisection = {
        {"path", "parameters.speed"}, {"low", 0.25}, {"high", 8}, {"resolution", 0.05}, {"until", "blok.failed"}};
    bisect["sweep"] = {{"bisect", bisection}, {"over", {{"parameters.load", {2, 10}}}}};
    write_json_file(dir + "/bisect.json", bisect);
    CliResult result =
        run_tribosim("run " + shell_quote(dir + "/bisect.json") + " --quiet --out " + shell_quote(dir + "/bisect"));
    INFO(result.output);
    REQUIRE(result.exit_code == 0);

    json map = flash_map_workflow();
    map["sweep"] = {{"grid", {{"parameters.load", {2, 10}}, {"parameters.speed", {0.5, 4}}}},
                    {"map",
                     {{"scalar", "thermal.max_temperature"},
                      {"x", "parameters.speed"},
                      {"y", "parameters.load"},
                      {"failed", "blok.failed"},
                      {"transition", {{"bisect", bisection}}}}}};
    write_json_file(dir + "/map.json", map);
    result = run_tribosim("validate " + shell_quote(dir + "/map.json"));
    CHECK(result.exit_code == 0);
    result = run_tribosim("run " + shell_quote(dir + "/map.json") + " --quiet --out " + shell_quote(dir + "/map"));
    INFO(result.output);
    REQUIRE(result.exit_code == 0);
    // the same bisection as a run of its own: the same transition line
    const Csv own = read_csv(dir + "/map/transition/transition.csv"),
              separate = read_csv(dir + "/bisect/transition.csv");
    REQUIRE(own.rows.size() == 2);
    REQUIRE(separate.rows.size() == 2);
    for (std::size_t r = 0; r < 2; ++r)
        for (std::size_t c = 0; c < 4; ++c) CHECK(own.rows[r][c] == separate.rows[r][c]);  // load, transition, bracket
    CHECK(fs::exists(dir + "/map/transition/figures/transition.svg"));
    CHECK(read_svg(dir + "/map/figures/wear_map.svg").classes["transition"] == 1);

    json wrong = map;
    wrong["sweep"]["map"]["transition"] = {{"bisect", {{"path", "parameters.speed"}, {"low", 1}, {"high", 0.5}}}};
    write_json_file(dir + "/wrong.json", wrong);
    result = run_tribosim("validate " + shell_quote(dir + "/wrong.json"));
    CHECK(result.exit_code == 2);
    CHECK(result.output.find("sweep.map.transition.bisect") != std::string::npos);
}
