#pragma once
// Run folders and the files in them. A run is written into a hidden temporary folder next to the
// target and renamed into place only when complete, so a killed run never leaves a folder that
// looks finished, and an existing folder is replaced only with --force (after success).
#include <filesystem>
#include <string>

#include "json_util.hpp"
#include "runner.hpp"
#include "workflow.hpp"

namespace tribosim::kernel {

class RunFolder {
public:
    // The file that marks a folder as a tribosim run folder; --force replaces only such folders.
    static constexpr const char* kMarker = ".tribosim-run";

    // Throws InputError if `target` exists and `force` is false, or exists and is not a run
    // folder (no marker) even with `force`.
    RunFolder(std::filesystem::path target, bool force);
    ~RunFolder();
    RunFolder(const RunFolder&) = delete;
    RunFolder& operator=(const RunFolder&) = delete;

    const std::filesystem::path& path() const { return temporary_; }  // write here
    const std::filesystem::path& target() const { return target_; }
    void commit();  // atomically move into place (replacing an old folder when forced)

private:
    std::filesystem::path target_;
    std::filesystem::path temporary_;
    bool force_;
    bool committed_ = false;
};

void write_npy(const std::filesystem::path& file, const Field& field);
void write_npy(const std::filesystem::path& file, const VolumeField& volume);  // shape (nz, nx, ny)
void write_npy(const std::filesystem::path& file, const std::vector<double>& values);
void write_text(const std::filesystem::path& file, const std::string& text);
void write_json(const std::filesystem::path& file, const json& value);
// The per-increment history of a run as written to series.csv: the runner's columns, with
// `cycle` (time / period, a real number; the load cycle of a row is its floor) inserted after
// `load` when the load program is `cycles`.
struct SeriesTable {
    std::vector<std::string> columns;
    std::vector<std::vector<double>> rows;
    // index of `name` in columns, or -1
    int column(const std::string& name) const;
};
SeriesTable series_table(const RunResult& result, const LoadProgram& load);
// One row per load cycle of a `cycles` program (empty otherwise): cycle k = 1, 2, ... holds the
// increments ending in ((k - 1) period, k period]; columns `cycle`, `complete` (1 when the cycle's
// last increment ends at k period), `increments`, `peak_load`, `peak_increment`, then every
// scalar column of `series` twice: its value at the end of the cycle (`<name>`) and at the
// cycle's first increment of peak load (`<name>@peak`).
SeriesTable cycle_table(const SeriesTable& series, const LoadProgram& load);
void write_series_csv(const std::filesystem::path& file, const SeriesTable& series);
// Writes the requested fields (and volume fields) present in the store; `suffix` e.g. "_0007".
void write_fields(const std::filesystem::path& folder, const Model& model, const Store& store,
                  const std::string& suffix, bool every_only);

json summary_json(const Model& model, const RunResult& result);
json versions_json(const Model& model);
std::string format_double(double value);

}  // namespace tribosim::kernel
