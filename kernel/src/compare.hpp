#pragma once
// Comparison of run folders (`tribosim compare`, and the variants of a run): every scalar against
// the first run (the base), the histories overlaid, the fields side by side on one colour scale
// with their difference to the base; optionally the numerical noise floor of each difference
// (the base rerun at a 10x tighter solver tolerance). docs/workflows.md, "Comparing runs".
#include <filesystem>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include <spdlog/logger.h>

#include "plugin_registry.hpp"

namespace tribosim::kernel {

struct CompareOptions {
    std::vector<std::filesystem::path> runs;  // run folders; the first is the base
    std::filesystem::path out;                // empty: runs/compare-<timestamp>
    bool force = false;
    bool noise_floor = false;
    bool quiet = false;
};

// `tribosim compare`: reads the run folders (bad input, exit 2, for a folder that is not a run
// folder of a single run), writes the comparison into a new run folder. Returns the exit code.
int compare_job(const CompareOptions& options, PluginRegistry& registry);

// The comparison files of `runs` (labelled `labels`, the first the base) written into `folder`:
// comparison.csv, figures/compare/series/<quantity>.svg, figures/compare/fields/<field>.svg and
// fields/compare/<field>.<run>-minus-<base>.npy; the histories in long format into
// `series_file` unless it is empty. `noise_floor`: per scalar, the change that a 10x tighter
// tolerance of the base causes (empty: no such column).
void write_comparison(const std::vector<std::filesystem::path>& runs, const std::vector<std::string>& labels,
                      const std::filesystem::path& folder, const std::map<std::string, double>& noise_floor,
                      const std::string& series_file, spdlog::logger& logger);

// Figures of every 2-D fields/<file>.npy of the run folders as figures/<file>.png and
// figures/<file>.svg (axes in micrometres, a colour bar with the unit), on one colour scale per
// quantity shared by all the folders and all increments (<name>_<increment>.npy).
void draw_field_figures(const std::vector<std::filesystem::path>& folders);

// The unit of a field by its name: outputs.units of the workflow, else the quantity's SI unit
// (pressure, shear_traction, stress.*: Pa; temperature.*: K; height.*, wear_depth.*, gap,
// displacement.*: m; heat_flux: W/m^2; contact_mask, friction_coefficient: 1), else empty.
std::string field_unit(const std::string& name, const std::map<std::string, std::string>& units);

}  // namespace tribosim::kernel
