#include <catch2/catch.hpp>

#include <cstdio>
#include <filesystem>
#include <fstream>

#include "tribosim/testing.hpp"

using namespace tribosim;

namespace {
std::string write_file(const std::string& name, const std::string& text) {
    const auto path = std::filesystem::temp_directory_path() / ("tribosim_tabulated_" + name);
    std::ofstream(path) << text;
    return path.string();
}
std::unique_ptr<HardnessProfile> load(const std::string& path) {
    const Scene scene = testing::make_scene(4, 4, 1e-6, Boundary::non_periodic, testing::steel(), testing::steel());
    auto profile = testing::linked_plugin<HardnessProfile>();
    profile->configure(testing::make_params(testing::linked_schema(), {{"file", path}}), scene);
    return profile;
}
std::string error_of(const std::string& path) {
    try {
        load(path);
    } catch (const InputError& error) {
        return error.where();
    }
    return "no error";
}
}  // namespace

TEST_CASE("tabulated hardness interpolates linearly and holds the end values") {
    const auto path = write_file("good.txt", "# depth hardness\n\n0 7.0e9\n2e-7, 6.0e9\n1e-6\t6.8e9\n");
    const auto profile = load(path);
    CHECK(profile->hardness(0.0) == Approx(7.0e9));
    CHECK(profile->hardness(1e-7) == Approx(6.5e9));
    CHECK(profile->hardness(6e-7) == Approx(6.4e9));
    CHECK(profile->hardness(5e-6) == Approx(6.8e9));
    CHECK(profile->yield_stress(1e-7) == Approx(6.5e9 / 3.0));
}

TEST_CASE("tabulated hardness: a bad file names file and line") {
    const auto bad_number = write_file("bad_number.txt", "0 7e9\n1e-7 abc\n");
    CHECK(error_of(bad_number) == bad_number + ":2");
    const auto decreasing = write_file("decreasing.txt", "# c\n0 7e9\n2e-7 6e9\n1e-7 6e9\n");
    CHECK(error_of(decreasing) == decreasing + ":4");
    const auto negative = write_file("negative.txt", "0 7e9\n1e-7 -6e9\n");
    CHECK(error_of(negative) == negative + ":2");
    const auto three = write_file("three.txt", "0 7e9 1\n");
    CHECK(error_of(three) == three + ":1");
    const auto single = write_file("single.txt", "0 7e9\n");
    CHECK(error_of(single) == single);
    CHECK(error_of("/nonexistent/profile.txt") == "/nonexistent/profile.txt");
}
