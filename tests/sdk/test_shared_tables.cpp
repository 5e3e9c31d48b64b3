// numerics/shared_tables: a table stored once is found under its key (the first one stored wins);
// only the tables stored since the fork are exported; an export read back into an empty store
// gives the same tables; a truncated or foreign file adds nothing. MovingHeatSourceKernel::shared
// equals the kernel it would build, and FlashTemperature::use_kernel solves without building one;
// shared_random_surface equals random_surface.
#include <catch2/catch.hpp>

#include <cstdio>
#include <filesystem>
#include <fstream>

#include "tribosim/numerics/flash_temperature.hpp"
#include "tribosim/numerics/moving_heat_source.hpp"
#include "tribosim/numerics/random_surface.hpp"
#include "tribosim/numerics/shared_tables.hpp"

using namespace tribosim;
using namespace tribosim::numerics;
namespace fs = std::filesystem;

namespace {

std::string temporary_file(const std::string& name) {
    const fs::path folder = fs::temp_directory_path() / "tribosim_shared_tables_test";
    fs::create_directories(folder);
    return (folder / name).string();
}

}  // namespace

TEST_CASE("shared tables: stored once, found, exported since the fork and read back", "[shared_tables]") {
    clear_shared_tables();
    CHECK(find_shared_table("a") == nullptr);
    const SharedTable a = store_shared_table("a", {1.0, 2.0, 3.0});
    CHECK(find_shared_table("a") == a);
    CHECK(store_shared_table("a", {9.0}) == a);  // the first one stays
    CHECK(*find_shared_table("a") == std::vector<double>{1.0, 2.0, 3.0});
    CHECK(shared_tables_count() == 1);
    CHECK(shared_tables_doubles() == 3);
    // find or compute: computed once
    int computed = 0;
    const auto compute = [&] {
        ++computed;
        return std::vector<double>{7.0};
    };
    CHECK(*shared_table("d", compute) == std::vector<double>{7.0});
    CHECK(*shared_table("d", compute) == std::vector<double>{7.0});
    CHECK(computed == 1);
    CHECK(shared_table("a", compute) == a);
    CHECK(computed == 1);
    clear_shared_tables();
    store_shared_table("a", {1.0, 2.0, 3.0});

    // what a point's process exports: only what it stored after the fork
    mark_shared_tables_inherited();
    const std::string nothing = temporary_file("nothing.bin");
    fs::remove(nothing);
    CHECK(export_new_shared_tables(nothing));
    CHECK_FALSE(fs::exists(nothing));
    store_shared_table("b", {4.0, 5.0});
    store_shared_table("c", {});
    const std::string file = temporary_file("tables.bin");
    REQUIRE(export_new_shared_tables(file));

    clear_shared_tables();
    REQUIRE(import_shared_tables(file));
    CHECK(shared_tables_count() == 2);
    CHECK(find_shared_table("a") == nullptr);
    CHECK(*find_shared_table("b") == std::vector<double>{4.0, 5.0});
    CHECK(find_shared_table("c")->empty());
    // imported tables are inherited, not new: nothing to export
    fs::remove(nothing);
    CHECK(export_new_shared_tables(nothing));
    CHECK_FALSE(fs::exists(nothing));

    // a truncated file, a foreign one, a missing one: nothing added
    clear_shared_tables();
    const auto size = fs::file_size(file);
    fs::resize_file(file, size - 4);
    CHECK_FALSE(import_shared_tables(file));
    {
        std::ofstream foreign(file, std::ios::binary | std::ios::trunc);
        foreign << "not a table file";
    }
    CHECK_FALSE(import_shared_tables(file));
    CHECK_FALSE(import_shared_tables(temporary_file("missing.bin")));
    CHECK(shared_tables_count() == 0);
    clear_shared_tables();
}

TEST_CASE("a shared moving-heat-source kernel equals the one it would build", "[shared_tables]") {
    clear_shared_tables();
    const Grid grid{.nx = 24, .ny = 1, .dx = 2e-6, .dy = 4.8e-4, .boundary = Boundary::line_contact};
    const HeatedBody disk{.speed = 1.5, .conductivity = 45.0, .diffusivity = 1.25e-5, .heating_time = 0.5};
    const MovingHeatSourceKernel built(grid, disk);
    const auto first = MovingHeatSourceKernel::shared(grid, disk);
    CHECK(shared_tables_count() == 1);
    const auto second = MovingHeatSourceKernel::shared(grid, disk);
    CHECK(shared_tables_count() == 1);  // found, not built again
    for (const auto& kernel : {first, second}) {
        CHECK(kernel->panels() == built.panels());
        CHECK(kernel->reached_tolerance() == built.reached_tolerance());
        CHECK(kernel->max_error_estimate() == built.max_error_estimate());
        CHECK(kernel->body() == disk);
        CHECK(kernel->grid() == grid);
        for (int di = -(grid.nx - 1); di < grid.nx; ++di) CHECK(kernel->coefficient(di, 0) == built.coefficient(di, 0));
    }
    // another heating time is another kernel
    HeatedBody later = disk;
    later.heating_time = 1e-6;  // shorter than the transit time: cooler
    CHECK(MovingHeatSourceKernel::shared(grid, later)->coefficient(0, 0) < 0.9 * built.coefficient(0, 0));
    CHECK(shared_tables_count() == 2);

    // FlashTemperature with the shared kernels solves as with its own, building none
    const FlashBody pin{{.speed = 0.0, .conductivity = 45.0, .diffusivity = 1.25e-5, .heating_time = 0.5}, 300.0};
    const FlashBody lower{disk, 300.0};
    Field heat = Field::Zero(grid.nx, 1), contact = Field::Zero(grid.nx, 1);
    for (int i = 8; i < 16; ++i) {
        heat(i, 0) = 1e8;
        contact(i, 0) = 1.0;
    }
    const FlashOptions options;
    FlashTemperature own(grid), given(grid);
    given.use_kernel(MovingHeatSourceKernel::shared(grid, pin.heated, options.quadrature));
    given.use_kernel(MovingHeatSourceKernel::shared(grid, lower.heated, options.quadrature));
    Field t1, t2, f1, u1, u2, g1;
    own.solve(pin, lower, heat, contact, options, t1, t2, f1);
    given.solve(pin, lower, heat, contact, options, u1, u2, g1);
    CHECK(given.kernel_builds() == 0);
    CHECK(own.kernel_builds() == 2);
    CHECK((t1 - u1).abs().maxCoeff() == 0.0);
    CHECK((t2 - u2).abs().maxCoeff() == 0.0);
    const Grid other{.nx = 12, .ny = 1, .dx = 2e-6, .dy = 4.8e-4, .boundary = Boundary::line_contact};
    CHECK_THROWS_AS(given.use_kernel(MovingHeatSourceKernel::shared(other, disk)), std::invalid_argument);
    clear_shared_tables();
}

TEST_CASE("a shared random surface equals the one random_surface generates", "[shared_tables]") {
    clear_shared_tables();
    const Grid grid{.nx = 32, .ny = 24, .dx = 1e-6, .dy = 1e-6, .boundary = Boundary::periodic};
    RandomSurfaceSpec spec;
    spec.rq = 2e-7;
    spec.correlation_length_x = spec.correlation_length_y = 4e-6;
    spec.seed = 11;
    const Field generated = random_surface(grid, spec);
    CHECK((shared_random_surface(grid, spec) - generated).abs().maxCoeff() == 0.0);
    CHECK((shared_random_surface(grid, spec) - generated).abs().maxCoeff() == 0.0);
    CHECK(shared_tables_count() == 1);
    spec.seed = 12;  // another seed, another surface
    CHECK((shared_random_surface(grid, spec) - generated).abs().maxCoeff() > 1e-8);
    CHECK(shared_tables_count() == 2);
    clear_shared_tables();
}
