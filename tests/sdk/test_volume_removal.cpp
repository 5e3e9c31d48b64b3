// Checks of the volume-removal numerics (sdk numerics/volume_removal) on constructed zones:
// layer bottoms, the failed run from the surface layer, and the 6-connected particle that
// breaks the surface (undercuts, diagonal contacts, subsurface zones, seeds, worn columns).
#include <catch2/catch.hpp>

#include <stdexcept>
#include <vector>

#include "tribosim/numerics/volume_removal.hpp"

using namespace tribosim;

TEST_CASE("layer bottoms are the midpoints between centres") {
    const auto bottoms = numerics::layer_bottoms({0.5e-6, 1.5e-6, 3.0e-6}, "von_mises");
    REQUIRE(bottoms.size() == 3);
    CHECK(bottoms[0] == Approx(1.0e-6));
    CHECK(bottoms[1] == Approx(2.25e-6));
    CHECK(bottoms[2] == Approx(3.75e-6));  // half a spacing below the last centre
    CHECK(numerics::layer_bottoms({0.4e-6}, "f")[0] == Approx(0.8e-6));
    CHECK_THROWS_AS(numerics::layer_bottoms({1e-6, 1e-6}, "f"), std::invalid_argument);
    CHECK_THROWS_AS(numerics::layer_bottoms({-1e-6, 1e-6}, "f"), std::invalid_argument);
}

TEST_CASE("the failed run starts at the surface layer and ends at the first intact one") {
    const std::vector<bool> column = {false, true, true, false, true};
    const auto failed = [&](int k) { return static_cast<bool>(column[k]); };
    CHECK(numerics::failed_run_end(0, 5, failed) == 0);  // intact surface layer: no run
    CHECK(numerics::failed_run_end(1, 5, failed) == 3);  // layers 1, 2
    CHECK(numerics::failed_run_end(4, 5, failed) == 5);  // to the bottom
    CHECK(numerics::failed_run_end(5, 5, failed) == 5);  // worn through the zone
}

TEST_CASE("the surface-connected set follows failed cuboids through faces only") {
    const int nx = 4, ny = 4, nz = 4;
    std::vector<unsigned char> failed(nx * ny * nz, 0);
    const auto set = [&](int i, int j, int k) { failed[(static_cast<std::size_t>(k) * nx + i) * ny + j] = 1; };
    // particle: (0,0) k = 0, 1; under (0,1) in k = 1, 2; under (0,2) in k = 2 (undercut)
    set(0, 0, 0), set(0, 0, 1), set(0, 1, 1), set(0, 1, 2), set(0, 2, 2);
    set(1, 2, 3);  // touches (0,2,2) only along an edge: not 6-connected
    // subsurface zone that never reaches a failed surface cuboid
    set(3, 3, 1), set(3, 3, 2), set(2, 3, 2);
    // a column worn down to k = 2: its surface cuboid is k = 2, failed, so it seeds
    set(2, 0, 2), set(2, 0, 3);
    std::vector<int> surface(nx * ny, 0);
    surface[2 * ny + 0] = 2;
    std::vector<unsigned char> seed(nx * ny, 1);

    numerics::SurfaceConnectedSet particle;
    particle.find(nx, ny, nz, failed, surface, seed);
    const auto& deepest = particle.deepest();
    CHECK(deepest[0 * ny + 0] == 1);
    CHECK(deepest[0 * ny + 1] == 2);  // undercut: its surface cuboid is intact
    CHECK(deepest[0 * ny + 2] == 2);
    CHECK(deepest[1 * ny + 2] == -1);  // edge contact only
    CHECK_FALSE(particle.contains(1, 2, 3));
    CHECK(deepest[3 * ny + 3] == -1);  // subsurface zone
    CHECK(deepest[2 * ny + 3] == -1);
    CHECK(deepest[2 * ny + 0] == 3);  // seeded at its worn surface
    CHECK(particle.contains(0, 1, 1));
    CHECK_FALSE(particle.contains(0, 1, 0));

    // no seed in (0,0): the particle that breaks the surface only there is not found; the worn
    // column still seeds its own
    seed[0] = 0;
    particle.find(nx, ny, nz, failed, surface, seed);
    CHECK(particle.deepest()[0 * ny + 0] == -1);
    CHECK(particle.deepest()[0 * ny + 2] == -1);
    CHECK(particle.deepest()[2 * ny + 0] == 3);
    // a column worn through the zone (surface layer nz) cannot seed
    seed[0] = 1;
    surface[0] = nz;
    particle.find(nx, ny, nz, failed, surface, seed);
    CHECK(particle.deepest()[0 * ny + 1] == -1);
    CHECK_THROWS_AS(particle.find(nx, ny, nz + 1, failed, surface, seed), std::invalid_argument);
}
