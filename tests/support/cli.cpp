#include "cli.hpp"

#include <sys/wait.h>
#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace tribosim::testing {

std::string shell_quote(const std::string& text) {
    std::string quoted = "'";
    for (char c : text) quoted += c == '\'' ? std::string("'\\''") : std::string(1, c);
    return quoted + "'";
}

CliResult run_tribosim(const std::string& arguments, const std::string& plugin_path) {
    std::string command = (plugin_path.empty() ? std::string("env -u TRIBOSIM_PLUGIN_PATH ")
                                               : "env TRIBOSIM_PLUGIN_PATH=" + shell_quote(plugin_path) + " ") +
                          shell_quote(TRIBOSIM_EXECUTABLE) + " " + arguments + " 2>&1";
    CliResult result;
    FILE* pipe = popen(command.c_str(), "r");
    if (!pipe) throw std::runtime_error("cannot run " + command);
    std::array<char, 4096> buffer{};
    std::size_t n;
    while ((n = fread(buffer.data(), 1, buffer.size(), pipe)) > 0) result.output.append(buffer.data(), n);
    int status = pclose(pipe);
    result.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    return result;
}

std::string read_file(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    if (!in) throw std::runtime_error("cannot read " + path);
    std::stringstream buffer;
    buffer << in.rdbuf();
    return buffer.str();
}

std::string fresh_directory(const std::string& name) {
    std::filesystem::path path = std::filesystem::path(TRIBOSIM_TEST_TMP) / name;
    std::filesystem::remove_all(path);
    std::filesystem::create_directories(path);
    return path.string();
}

std::vector<std::map<std::string, double>> read_csv_rows(const std::string& path) {
    std::istringstream in(read_file(path));
    std::string line;
    std::getline(in, line);
    std::vector<std::string> columns;
    {
        std::istringstream header(line);
        std::string name;
        while (std::getline(header, name, ',')) columns.push_back(name);
    }
    std::vector<std::map<std::string, double>> rows;
    while (std::getline(in, line)) {
        std::istringstream cells(line);
        std::string cell;
        std::map<std::string, double> row;
        for (std::size_t c = 0; c < columns.size() && std::getline(cells, cell, ','); ++c) {
            if (cell.empty()) continue;
            try {
                std::size_t used = 0;
                const double value = std::stod(cell, &used);
                if (used == cell.size()) row[columns[c]] = value;
            } catch (const std::exception&) {  // a text cell (status, name)
            }
        }
        rows.push_back(row);
    }
    return rows;
}

std::vector<std::map<std::string, std::string>> read_csv_text_rows(const std::string& path) {
    std::istringstream in(read_file(path));
    const auto split = [](const std::string& line) {
        std::vector<std::string> cells;
        std::stringstream stream(line);
        for (std::string cell; std::getline(stream, cell, ',');) cells.push_back(cell);
        if (!line.empty() && line.back() == ',') cells.emplace_back();
        return cells;
    };
    std::string line;
    std::getline(in, line);
    const auto header = split(line);
    std::vector<std::map<std::string, std::string>> rows;
    while (std::getline(in, line)) {
        const auto cells = split(line);
        std::map<std::string, std::string> row;
        for (std::size_t c = 0; c < header.size() && c < cells.size(); ++c) row[header[c]] = cells[c];
        rows.push_back(row);
    }
    return rows;
}

}  // namespace tribosim::testing
