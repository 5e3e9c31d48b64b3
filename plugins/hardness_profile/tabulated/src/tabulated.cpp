// Hardness vs depth from a two-column file (m, Pa), linear interpolation, constant beyond the ends.
#include <algorithm>
#include <cctype>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "tribosim/sdk.hpp"

namespace tribosim::hardness_profiles {
namespace {

class TabulatedHardness final : public tribosim::HardnessProfile {
public:
    static tribosim::ParameterSchema schema() {
        return tribosim::ParameterSchema()
            .file("file", "two columns: depth (m) and hardness (Pa); '#' starts a comment line")
            .number("tabor_factor", "1", "c in H = c * yield_stress (Tabor)", 3.0, {0.0, 1e3, true});
    }

    void configure(const tribosim::Params& params, const tribosim::Scene&) override {
        tabor_factor_ = params.number("tabor_factor");
        read(params.string("file"));
    }

    double hardness(double depth) const override {
        if (!(depth >= 0.0)) throw std::invalid_argument("hardness profile queried at negative depth");
        if (depth <= depths_.front()) return hardness_.front();
        if (depth >= depths_.back()) return hardness_.back();
        const auto upper = std::upper_bound(depths_.begin(), depths_.end(), depth);
        const std::size_t i = static_cast<std::size_t>(upper - depths_.begin());
        const double t = (depth - depths_[i - 1]) / (depths_[i] - depths_[i - 1]);
        return hardness_[i - 1] + t * (hardness_[i] - hardness_[i - 1]);
    }
    double yield_stress(double depth) const override { return hardness(depth) / tabor_factor_; }

private:
    void read(const std::string& path) {
        std::ifstream in(path);
        if (!in) throw tribosim::InputError(path, "cannot open hardness profile");
        std::string line;
        int number = 0;
        while (std::getline(in, line)) {
            ++number;
            const std::string where = path + ":" + std::to_string(number);
            std::replace(line.begin(), line.end(), ',', ' ');
            const auto first = line.find_first_not_of(" \t\r");
            if (first == std::string::npos || line[first] == '#') continue;
            std::istringstream fields(line);
            double depth = 0.0;
            double value = 0.0;
            std::string rest;
            if (!(fields >> depth >> value) || (fields >> rest))
                throw tribosim::InputError(where, "expected two numbers 'depth hardness' (m, Pa), got '" + line + "'");
            if (!(depth >= 0.0)) throw tribosim::InputError(where, "depth must be >= 0 m");
            if (!depths_.empty() && !(depth > depths_.back()))
                throw tribosim::InputError(where, "depths must increase strictly");
            if (!(value > 0.0)) throw tribosim::InputError(where, "hardness must be > 0 Pa");
            depths_.push_back(depth);
            hardness_.push_back(value);
        }
        if (depths_.size() < 2) throw tribosim::InputError(path, "needs at least two points");
    }

    std::vector<double> depths_;
    std::vector<double> hardness_;
    double tabor_factor_ = 3.0;
};

}  // namespace
}  // namespace tribosim::hardness_profiles

TRIBOSIM_PLUGIN(tribosim::hardness_profiles::TabulatedHardness, "tabulated", "1.0.0",
                "hardness vs depth from a two-column file, linear interpolation")
