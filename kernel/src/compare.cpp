#include "compare.hpp"

#include <algorithm>
#include <cmath>
#include <ctime>
#include <fstream>
#include <iostream>
#include <set>
#include <sstream>

#include <spdlog/sinks/basic_file_sink.h>
#include <spdlog/sinks/stdout_color_sinks.h>

#include "figures.hpp"
#include "job.hpp"
#include "model.hpp"
#include "output.hpp"
#include "tribosim/numerics/npy.hpp"

namespace tribosim::kernel {

namespace fs = std::filesystem;

namespace {

// What a run folder holds that a comparison reads.
struct RunRecord {
    fs::path folder;
    std::string status;
    std::map<std::string, double> scalars;
    SeriesTable series;  // empty for a single solve
    json workflow;       // workflow.json (resolved)
};

SeriesTable read_series_csv(const fs::path& file) {
    SeriesTable table;
    std::ifstream in(file);
    std::string line;
    if (!in || !std::getline(in, line)) return table;
    table.columns = split_csv_line(line);
    while (std::getline(in, line)) {
        if (line.empty()) continue;
        const auto cells = split_csv_line(line);
        std::vector<double> row(table.columns.size(), NAN);
        for (std::size_t c = 0; c < cells.size() && c < row.size(); ++c) {
            try {
                if (!cells[c].empty()) row[c] = std::stod(cells[c]);
            } catch (const std::exception&) {
            }
        }
        table.rows.push_back(std::move(row));
    }
    return table;
}

// A run folder of a single run (summary.json with scalars); InputError naming the folder else.
RunRecord read_run(const fs::path& folder) {
    RunRecord run;
    run.folder = folder;
    const fs::path summary_file = folder / "summary.json";
    std::ifstream in(summary_file);
    if (!fs::is_directory(folder))
        throw InputError(folder.string(), "is not a folder (give run folders: tribosim run --out DIR)");
    if (!in)
        throw InputError(folder.string(),
                         "has no summary.json: not the folder of a single run (for a run with variants, compare its "
                         "variants/<name>/ folders; a sweep's points are in points/)");
    json summary;
    try {
        summary = json::parse(in);
    } catch (const std::exception& error) {
        throw InputError(summary_file.string(), std::string("cannot be read: ") + error.what());
    }
    run.status = summary.value("status", std::string("unknown"));
    if (summary.contains("scalars") && summary["scalars"].is_object())
        for (const auto& [name, value] : summary["scalars"].items())
            run.scalars[name] = value.is_number() ? value.get<double>() : NAN;
    run.series = read_series_csv(folder / "series.csv");
    if (std::ifstream workflow(folder / "workflow.json"); workflow) {
        try {
            run.workflow = json::parse(workflow);
        } catch (const std::exception&) {
        }
    }
    return run;
}

std::map<std::string, std::string> units_of(const json& workflow) {
    std::map<std::string, std::string> units;
    if (workflow.is_object() && workflow.contains("outputs") && workflow["outputs"].is_object() &&
        workflow["outputs"].contains("units") && workflow["outputs"]["units"].is_object())
        for (const auto& [name, unit] : workflow["outputs"]["units"].items())
            if (unit.is_string()) units[name] = unit.get<std::string>();
    return units;
}

std::string labelled(const std::string& name, const std::string& unit) {
    return unit.empty() ? name : name + " (" + unit + ")";
}

// The cell size of a run's grid (scene.grid spacing, or size / points); (0, 0) when unknown.
std::pair<double, double> cell_size(const json& workflow) {
    try {
        const json& grid = workflow.at("scene").at("grid");
        if (grid.contains("spacing")) return {grid["spacing"][0].get<double>(), grid["spacing"][1].get<double>()};
        return {grid.at("size")[0].get<double>() / grid.at("points")[0].get<double>(),
                grid.at("size")[1].get<double>() / grid.at("points")[1].get<double>()};
    } catch (const std::exception&) {
        return {0.0, 0.0};
    }
}

// The quantity of a field file stem: "pressure_00007" -> "pressure".
std::string quantity_of(const std::string& stem) {
    const auto underscore = stem.rfind('_');
    if (underscore != std::string::npos && stem.size() - underscore == 6 &&
        std::all_of(stem.begin() + static_cast<long>(underscore) + 1, stem.end(), ::isdigit))
        return stem.substr(0, underscore);
    return stem;
}

// The 2-D fields of a run folder: file stem -> field (volume fields and depth files left out).
std::map<std::string, fs::path> field_files(const fs::path& folder) {
    std::map<std::string, fs::path> files;
    std::error_code error;
    if (!fs::is_directory(folder / "fields", error)) return files;
    for (const auto& entry : fs::directory_iterator(folder / "fields", error)) {
        const fs::path file = entry.path();
        if (file.extension() != ".npy" || file.stem().extension() == ".depths") continue;
        files[file.stem().string()] = file;
    }
    return files;
}

bool read_surface_field(const fs::path& file, Field& field) {
    try {
        const auto array = numerics::read_npy(file.string());
        if (array.shape.size() != 2) return false;
        field = numerics::read_npy_field(file.string());
        return true;
    } catch (const std::exception&) {
        return false;
    }
}

std::string timestamp() {
    std::time_t now = std::time(nullptr);
    char buffer[32];
    std::strftime(buffer, sizeof buffer, "%Y%m%d-%H%M%S", std::localtime(&now));
    return buffer;
}

}  // namespace

std::string field_unit(const std::string& name, const std::map<std::string, std::string>& units) {
    if (auto it = units.find(name); it != units.end()) return it->second;
    const std::string quantity = name.substr(0, name.find('.'));
    static const std::map<std::string, std::string> known = {{"pressure", "Pa"},
                                                             {"shear_traction", "Pa"},
                                                             {"stress", "Pa"},
                                                             {"temperature", "K"},
                                                             {"height", "m"},
                                                             {"wear_depth", "m"},
                                                             {"gap", "m"},
                                                             {"displacement", "m"},
                                                             {"heat_flux", "W/m^2"},
                                                             {"contact_mask", "1"},
                                                             {"friction_coefficient", "1"}};
    if (auto it = known.find(quantity); it != known.end()) return it->second;
    return "";
}

void draw_field_figures(const std::vector<fs::path>& folders) {
    // the shared scale per quantity: every folder, every increment
    std::map<std::string, std::pair<double, double>> ranges;
    Field field;
    for (const auto& folder : folders)
        for (const auto& [stem, file] : field_files(folder)) {
            if (!read_surface_field(file, field)) continue;
            const auto [low, high] = finite_range(field);
            auto& range = ranges.try_emplace(quantity_of(stem), INFINITY, -INFINITY).first->second;
            range.first = std::min(range.first, low);
            range.second = std::max(range.second, high);
        }
    for (const auto& folder : folders) {
        json workflow;
        if (std::ifstream in(folder / "workflow.json"); in) {
            try {
                workflow = json::parse(in);
            } catch (const std::exception&) {
            }
        }
        const auto units = units_of(workflow);
        const auto [dx, dy] = cell_size(workflow);
        for (const auto& [stem, file] : field_files(folder)) {
            if (!read_surface_field(file, field)) continue;
            const auto [low, high] = ranges.at(quantity_of(stem));
            if (!(low <= high)) continue;  // no finite value anywhere
            fs::create_directories(folder / "figures");
            write_field_png(folder / "figures" / (stem + ".png"), field, low, high);
            if (dx > 0 && dy > 0) {
                const std::string quantity = quantity_of(stem);
                FieldFigureRow row{{{stem, field}}, low, high, labelled(quantity, field_unit(quantity, units)), false};
                write_field_svg(folder / "figures" / (stem + ".svg"), folder.filename().string() + ": " + stem, dx, dy,
                                {row});
            }
        }
    }
}

namespace {

// comparison.csv: one row per scalar and run (long format).
void write_scalar_comparison(const std::vector<RunRecord>& runs, const std::vector<std::string>& labels,
                             const fs::path& folder, const std::map<std::string, double>& noise_floor) {
    const RunRecord& base = runs.front();
    const bool with_floor = !noise_floor.empty();
    std::set<std::string> scalars;
    for (const auto& run : runs)
        for (const auto& [name, value] : run.scalars) scalars.insert(name);
    std::ostringstream csv;
    csv << "scalar,run,status,value,base,difference,relative_difference";
    if (with_floor) csv << ",noise_floor,above_noise";
    csv << "\n";
    for (const auto& name : scalars) {
        auto b = base.scalars.find(name);
        const bool have_base = b != base.scalars.end() && std::isfinite(b->second);
        auto floor = noise_floor.find(name);
        for (std::size_t r = 0; r < runs.size(); ++r) {
            auto v = runs[r].scalars.find(name);
            const bool have = v != runs[r].scalars.end() && std::isfinite(v->second);
            csv << name << "," << labels[r] << "," << runs[r].status << "," << (have ? format_double(v->second) : "")
                << "," << (have_base ? format_double(b->second) : "") << ",";
            const double difference = have && have_base ? v->second - b->second : NAN;
            csv << (std::isfinite(difference) ? format_double(difference) : "") << ",";
            if (std::isfinite(difference) && b->second != 0.0) csv << format_double(difference / std::abs(b->second));
            if (with_floor) {
                const bool known = floor != noise_floor.end() && std::isfinite(floor->second);
                csv << "," << (known ? format_double(floor->second) : "") << ",";
                if (known && std::isfinite(difference)) csv << (std::abs(difference) > floor->second ? "yes" : "no");
            }
            csv << "\n";
        }
    }
    write_text(folder / "comparison.csv", csv.str());
}

// The histories: in long format into `series_file` (unless empty), one figure per quantity.
void write_series_comparison(const std::vector<RunRecord>& runs, const std::vector<std::string>& labels,
                             const fs::path& folder, const std::string& series_file,
                             const std::map<std::string, std::string>& units) {
    const std::set<std::string> loop_columns = {"increment", "time", "load", "sliding_distance", "cycle"};
    std::vector<std::string> quantities;
    for (const auto& run : runs)
        for (const auto& column : run.series.columns)
            if (!loop_columns.count(column) &&
                std::find(quantities.begin(), quantities.end(), column) == quantities.end())
                quantities.push_back(column);
    if (!series_file.empty()) {
        std::ostringstream long_csv;
        long_csv << "run,increment,quantity,value\n";
        for (std::size_t r = 0; r < runs.size(); ++r) {
            const SeriesTable& series = runs[r].series;
            const int increment = series.column("increment");
            for (const auto& row : series.rows)
                for (std::size_t c = 0; c < series.columns.size(); ++c) {
                    if (static_cast<int>(c) == increment) continue;
                    long_csv << labels[r] << "," << (increment >= 0 ? format_double(row[increment]) : "") << ","
                             << series.columns[c] << "," << format_double(row[c]) << "\n";
                }
        }
        write_text(folder / series_file, long_csv.str());
    }
    bool sliding = false;
    for (const auto& run : runs)
        if (int c = run.series.column("sliding_distance"); c >= 0)
            for (const auto& row : run.series.rows) sliding = sliding || (std::isfinite(row[c]) && row[c] != 0.0);
    const std::string x_column = sliding ? "sliding_distance" : "increment";
    if (!quantities.empty()) fs::create_directories(folder / "figures" / "compare" / "series");
    for (const auto& quantity : quantities) {
        std::vector<HistoryLine> lines;
        for (std::size_t r = 0; r < runs.size(); ++r) {
            HistoryLine line{labels[r], runs[r].status, {}, {}};
            const int cx = runs[r].series.column(x_column), cy = runs[r].series.column(quantity);
            if (cx >= 0 && cy >= 0)
                for (const auto& row : runs[r].series.rows) {
                    line.x.push_back(row[cx]);
                    line.y.push_back(row[cy]);
                }
            lines.push_back(std::move(line));
        }
        auto unit = units.find(quantity);
        write_history_svg(folder / "figures" / "compare" / "series" / (quantity + ".svg"), "compared: " + quantity,
                          sliding ? "sliding distance (m)" : "increment",
                          labelled(quantity, unit == units.end() ? "" : unit->second), lines, false);
    }
}

// The final fields side by side on one scale, the differences to the base below on a symmetric one.
void write_field_comparison(const std::vector<RunRecord>& runs, const std::vector<std::string>& labels,
                            const fs::path& folder, const std::map<std::string, std::string>& units,
                            spdlog::logger& logger) {
    const RunRecord& base = runs.front();
    const auto [dx, dy] = cell_size(base.workflow);
    for (const auto& [stem, base_file] : field_files(base.folder)) {
        if (quantity_of(stem) != stem) continue;  // the final fields; not every increment's
        Field base_field;
        if (!read_surface_field(base_file, base_field)) continue;
        FieldFigureRow values, differences;
        values.value_label = labelled(stem, field_unit(stem, units));
        differences.value_label = labelled(stem + " - " + labels[0], field_unit(stem, units));
        differences.diverging = true;
        double low = INFINITY, high = -INFINITY, largest_difference = 0.0;
        for (std::size_t r = 0; r < runs.size(); ++r) {
            Field field;
            const fs::path file = runs[r].folder / "fields" / (stem + ".npy");
            if (!fs::exists(file) || !read_surface_field(file, field)) {
                logger.warn("compare: {} has no field '{}'", labels[r], stem);
                continue;
            }
            const auto [l, h] = finite_range(field);
            low = std::min(low, l);
            high = std::max(high, h);
            values.panels.push_back({labels[r], field});
            if (r == 0) continue;
            if (field.rows() != base_field.rows() || field.cols() != base_field.cols()) {
                logger.warn("compare: field '{}' of {} is {} x {}, the base's {} x {}: no difference map", stem,
                            labels[r], field.rows(), field.cols(), base_field.rows(), base_field.cols());
                continue;
            }
            Field difference = field - base_field;
            const auto [dl, dh] = finite_range(difference);
            if (dl <= dh) largest_difference = std::max({largest_difference, std::abs(dl), std::abs(dh)});
            fs::create_directories(folder / "fields" / "compare");
            write_npy(folder / "fields" / "compare" / (stem + "." + labels[r] + "-minus-" + labels[0] + ".npy"),
                      difference);
            differences.panels.push_back({labels[r] + " - " + labels[0], std::move(difference)});
        }
        if (values.panels.size() < 2 || !(low <= high) || !(dx > 0 && dy > 0)) continue;
        values.low = low;
        values.high = high;
        differences.low = -(largest_difference > 0 ? largest_difference : 1.0);
        differences.high = -differences.low;
        std::vector<FieldFigureRow> rows{values};
        if (!differences.panels.empty()) rows.push_back(differences);
        fs::create_directories(folder / "figures" / "compare" / "fields");
        write_field_svg(folder / "figures" / "compare" / "fields" / (stem + ".svg"), "compared: " + stem, dx, dy, rows);
    }
}

}  // namespace

void write_comparison(const std::vector<fs::path>& folders, const std::vector<std::string>& labels,
                      const fs::path& folder, const std::map<std::string, double>& noise_floor,
                      const std::string& series_file, spdlog::logger& logger) {
    std::vector<RunRecord> runs;
    for (const auto& run_folder : folders) runs.push_back(read_run(run_folder));
    const auto units = units_of(runs.front().workflow);
    write_scalar_comparison(runs, labels, folder, noise_floor);
    write_series_comparison(runs, labels, folder, series_file, units);
    write_field_comparison(runs, labels, folder, units, logger);
}

int compare_job(const CompareOptions& options, PluginRegistry& registry) {
    std::vector<std::string> labels;
    std::vector<fs::path> folders;
    try {
        if (options.runs.size() < 2)
            throw InputError("compare", "give at least two run folders (the first is the base)");
        for (const auto& run : options.runs) {
            read_run(run);  // every folder checked before anything is written
            fs::path folder = fs::absolute(run).lexically_normal();
            if (folder.filename().empty()) folder = folder.parent_path();
            std::string label = folder.filename().string();
            for (int k = 2; std::find(labels.begin(), labels.end(), label) != labels.end(); ++k)
                label = folder.filename().string() + "_" + std::to_string(k);
            labels.push_back(label);
            folders.push_back(folder);
        }
    } catch (const InputError& error) {
        std::cerr << "error: " << error.what() << std::endl;
        return kExitBadInput;
    }
    // the base rerun at a 10x tighter tolerance: its workflow and model checked before the folder
    std::unique_ptr<Model> tight;
    if (options.noise_floor) {
        try {
            const fs::path file = folders.front() / "workflow.json";
            Workflow workflow = read_workflow(file);
            if (workflow.sweep.is_object() || workflow.variants.is_object())
                throw InputError(file.string(), "the base is a sweep or a variant set; compare one of its runs");
            auto model = build_model(workflow, registry);
            std::vector<Override> overrides;
            for (const auto& node : model->nodes) {
                if (!node.needed || !node.params.has("tolerance")) continue;
                try {
                    overrides.push_back(
                        {"nodes." + node.spec.id + ".params.tolerance", 0.1 * node.params.number("tolerance")});
                } catch (const std::exception&) {
                    // a `tolerance` that is not a number: not a solver tolerance
                }
            }
            for (std::size_t g = 0; g < workflow.loop.coupling.size(); ++g)
                overrides.push_back(
                    {"loop.coupling." + std::to_string(g) + ".tolerance", 0.1 * workflow.loop.coupling[g].tolerance});
            if (overrides.empty())
                throw InputError("--noise-floor",
                                 "the base's nodes have no 'tolerance' parameter (and no coupled group): no solver "
                                 "tolerance to tighten");
            tight = build_model(read_workflow(file, overrides), registry);
        } catch (const InputError& error) {
            std::cerr << "error: " << error.what() << std::endl;
            return kExitBadInput;
        }
    }
    const fs::path out = options.out.empty() ? fs::path("runs") / ("compare-" + timestamp()) : options.out;
    std::unique_ptr<RunFolder> folder;
    try {
        folder = std::make_unique<RunFolder>(out, options.force);
    } catch (const InputError& error) {
        std::cerr << "error: " << error.what() << std::endl;
        return kExitBadInput;
    }
    std::vector<spdlog::sink_ptr> sinks;
    auto console = std::make_shared<spdlog::sinks::stderr_color_sink_mt>();
    console->set_level(options.quiet ? spdlog::level::warn : spdlog::level::info);
    console->set_pattern("%^[%l]%$ %v");
    sinks.push_back(console);
    auto file_sink = std::make_shared<spdlog::sinks::basic_file_sink_mt>((folder->path() / "log.txt").string(), true);
    file_sink->set_level(spdlog::level::debug);
    file_sink->set_pattern("[%Y-%m-%d %H:%M:%S.%e] [%n] [%l] %v");
    sinks.push_back(file_sink);
    auto logger = std::make_shared<spdlog::logger>("tribosim", sinks.begin(), sinks.end());
    logger->set_level(spdlog::level::debug);
    try {
        json runs = json::array();
        for (std::size_t r = 0; r < folders.size(); ++r)
            runs.push_back({{"label", labels[r]}, {"folder", folders[r].string()}});
        write_json(folder->path() / "compare.json", {{"base", labels[0]}, {"runs", runs}});
        for (std::size_t r = 0; r < folders.size(); ++r)
            logger->info("compare: {} = {}{}", labels[r], folders[r].string(), r == 0 ? " (base)" : "");
        std::map<std::string, double> floor;
        if (tight) {
            const fs::path rerun = folder->path() / "noise_floor";
            fs::create_directories(rerun);
            logger->info("noise floor: the base rerun at a 10x tighter tolerance into noise_floor/");
            const RunResult result = run_model_into(*tight, rerun, logger);
            if (result.status != RunStatus::ok)
                throw std::runtime_error("the noise-floor rerun of the base ended " +
                                         std::string(to_string(result.status)) + ": " + result.message);
            const RunRecord base = read_run(folders.front());
            for (const auto& [name, value] : result.scalars)
                if (auto b = base.scalars.find(name); b != base.scalars.end())
                    floor[name] = std::abs(value - b->second);
        }
        write_comparison(folders, labels, folder->path(), floor, "series.csv", *logger);
        logger->flush();
        folder->commit();
        std::cout << "results: " << fs::absolute(out).lexically_normal().string() << std::endl;
    } catch (const InputError& error) {
        std::cerr << "error: " << error.what() << std::endl;
        return kExitBadInput;
    } catch (const std::exception& error) {
        std::cerr << "error: " << error.what() << std::endl;
        return kExitFailure;
    }
    return kExitOk;
}

}  // namespace tribosim::kernel
