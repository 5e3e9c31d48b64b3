// The fused Polonsky-Keer solver against the textbook loop of tests/support (the reference
// model of the contact family): the same converged pressure on small rough grids, with and
// without the hardness cap and the preconditioner, for both direction updates.
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>

#include "reference_polonsky_keer.hpp"
#include "tribosim/numerics/polonsky_keer.hpp"
#include "tribosim/numerics/random_surface.hpp"

using namespace tribosim;
using namespace tribosim::numerics;
using tribosim::testing::boussinesq_inverse;
using tribosim::testing::reference_polonsky_keer;
using tribosim::testing::ReferenceContactSettings;

TEST_CASE("The fused solver converges to the textbook Polonsky-Keer pressure", "[polonsky_keer][reference]") {
    const int n = GENERATE(32, 64);
    const bool capped = GENERATE(false, true);
    const bool preconditioned = GENERATE(false, true);
    const auto update =
        GENERATE(ContactSettings::DirectionUpdate::polak_ribiere, ContactSettings::DirectionUpdate::restart);
    CAPTURE(n, capped, preconditioned, update == ContactSettings::DirectionUpdate::polak_ribiere);
    Grid grid;
    grid.nx = grid.ny = n;
    grid.dx = grid.dy = 1e-6;
    grid.boundary = Boundary::non_periodic;
    const Field surface = gaussian_random_surface(grid, 0.27e-6, 5e-6, 3);
    const Field separation = surface.maxCoeff() - surface;
    const ElasticPair steel{210e9, 0.3, 210e9, 0.3};
    PolonskyKeerSolver solver(grid, steel);

    ContactSettings settings;
    settings.load = 250e6 * grid.area();
    // 4 GPa caps about two thirds of the contact nodes
    settings.hardness = capped ? 4e9 : std::numeric_limits<double>::infinity();
    settings.tolerance = 1e-12;
    settings.preconditioned = preconditioned;
    settings.direction_update = update;
    Field pressure = grid.zeros();
    const ContactResult result = solver.solve(separation, settings, pressure);
    REQUIRE(result.converged);

    ReferenceContactSettings textbook;
    textbook.pressure_sum = settings.load / grid.cell_area();
    textbook.hardness = settings.hardness;
    textbook.tolerance = settings.tolerance;
    const KernelSpectrum inverse = boussinesq_inverse(solver.convolution(), solver.composite_modulus());
    if (preconditioned) textbook.preconditioner = &inverse;
    Field reference = grid.zeros();
    const auto expected =
        reference_polonsky_keer(solver.convolution(), solver.normal_kernel(), separation, textbook, reference);
    CAPTURE(result.iterations, expected.iterations, result.capped_points);
    REQUIRE(expected.converged);
    if (capped) CHECK(result.capped_points > result.contact_points / 2);
    CHECK(result.capped_points == (reference >= settings.hardness).count());
    CHECK(result.contact_points == (reference > 0.0).count());
    CHECK((pressure - reference).abs().maxCoeff() <= 1e-7 * reference.maxCoeff());
}
