#pragma once
// Runs the tribosim executable as a user would and captures what it prints.
#include <map>
#include <string>
#include <vector>

namespace tribosim::testing {

struct CliResult {
    int exit_code = -1;
    std::string output;  // stdout and stderr together
};

// `arguments` are appended to the executable path (shell-quoted by the caller where needed);
// `plugin_path` sets TRIBOSIM_PLUGIN_PATH (empty: unset).
CliResult run_tribosim(const std::string& arguments, const std::string& plugin_path = "");
std::string shell_quote(const std::string& text);
std::string read_file(const std::string& path);
// A fresh empty directory under the build tree's temporary folder.
std::string fresh_directory(const std::string& name);
// A numeric CSV file with a header line (series.csv, sweep tables): one map column -> value per
// row; empty and non-numeric cells are left out.
std::vector<std::map<std::string, double>> read_csv_rows(const std::string& path);
// The same with every cell as text (a variant or status column), keyed by column name.
std::vector<std::map<std::string, std::string>> read_csv_text_rows(const std::string& path);

}  // namespace tribosim::testing
