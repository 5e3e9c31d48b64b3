// numerics/tribochemical_wear.hpp: the base-material profiles (presets against their printed
// polynomials, the table's exact trapezoid integral), the checks of coverage and of the fraction
// range, both instance-height forms, and the chord-length rule on hand-made masks.
#include <catch2/catch.hpp>

#include <stdexcept>

#include "tribosim/numerics/tribochemical_wear.hpp"

using namespace tribosim;
using namespace tribosim::numerics;

TEST_CASE("the sign-corrected Paper H profile: F(70 nm) = 8.63 nm, 35 % iron at 70 nm", "[tribochemical_wear]") {
    const BaseMaterialProfile profile = base_material_profile_preset("paper_h_corrected");
    const double d = 70e-9;
    // F(d) = 2.83e13 d^3 - 4.5e19 d^4 (Paper H eq. 6 with the signs swapped), by hand
    CHECK(profile.cumulative(d) == Approx(2.83e13 * 3.43e-22 - 4.5e19 * 2.401e-29).epsilon(1e-12));
    CHECK(profile.cumulative(d) == Approx(8.626e-9).epsilon(1e-4));
    CHECK(profile.fraction(d) == Approx(8.49e13 * 4.9e-15 - 1.8e20 * 3.43e-22).epsilon(1e-12));
    CHECK(profile.fraction(d) == Approx(0.3543).epsilon(1e-3));
    CHECK(profile.fraction(0.0) == 0.0);
    // as printed (4.5e19 d^4 - 2.83e13 d^3) it is the negative of F: below zero up to 629 nm
    CHECK(4.5e19 * 2.401e-29 - 2.83e13 * 3.43e-22 == Approx(-profile.cumulative(d)).epsilon(1e-12));
    CHECK(2.83e13 / 4.5e19 == Approx(628.9e-9).epsilon(1e-3));
    // F' = f (central difference)
    const double z = 40e-9, h = 1e-12;
    CHECK((profile.cumulative(z + h) - profile.cumulative(z - h)) / (2 * h) ==
          Approx(profile.fraction(z)).epsilon(1e-6));
    REQUIRE_NOTHROW(profile.check(70e-9));
    REQUIRE_NOTHROW(profile.check(120e-9));
    CHECK_THROWS_AS(profile.check(150e-9), std::invalid_argument);  // f(150 nm) = 1.30
}

TEST_CASE("the Paper G profile in nm: W_perc(70 nm) = 0.1 %", "[tribochemical_wear]") {
    const BaseMaterialProfile profile = base_material_profile_preset("paper_g");
    const double d_nm = 70.0;
    CHECK(profile.cumulative(d_nm * 1e-9) == Approx((1.75e-7 * d_nm * d_nm + 0.001 * d_nm) * 1e-9).epsilon(1e-12));
    CHECK(instance_height(profile, 70e-9, 70e-9, InstanceHeightForm::literal) ==
          Approx((1.75e-7 * 4900.0 + 0.07) / 70.0 * 70e-9).epsilon(1e-12));
    CHECK(profile.cumulative(70e-9) / 70e-9 == Approx(1.0123e-3).epsilon(1e-4));
    CHECK_THROWS_AS(base_material_profile_preset("paper_x"), std::invalid_argument);
}

TEST_CASE("a table profile integrates exactly and is checked", "[tribochemical_wear]") {
    const BaseMaterialProfile profile = BaseMaterialProfile::table({0.0, 20e-9, 70e-9}, {0.0, 0.1, 0.6});
    CHECK(profile.fraction(10e-9) == Approx(0.05).epsilon(1e-14));
    CHECK(profile.fraction(45e-9) == Approx(0.35).epsilon(1e-14));
    CHECK(profile.cumulative(20e-9) == Approx(0.5 * 0.1 * 20e-9).epsilon(1e-14));
    CHECK(profile.cumulative(45e-9) == Approx(1e-9 + 0.5 * (0.1 + 0.35) * 25e-9).epsilon(1e-14));
    CHECK(profile.cumulative(1.0) == profile.cumulative(70e-9));  // clamped at the end of the data
    REQUIRE_NOTHROW(profile.check(70e-9));
    CHECK_THROWS_AS(profile.check(80e-9), std::invalid_argument);  // short of the layer
    CHECK_THROWS_AS(BaseMaterialProfile::table({0.0, 70e-9}, {0.0, 1.1}).check(70e-9), std::invalid_argument);
    // a point beyond the layer is not judged
    REQUIRE_NOTHROW(BaseMaterialProfile::table({0.0, 70e-9, 100e-9}, {0.0, 0.5, 1.5}).check(70e-9));
    CHECK_THROWS_AS(BaseMaterialProfile::table({1e-9, 70e-9}, {0.0, 0.5}), std::invalid_argument);
    CHECK_THROWS_AS(BaseMaterialProfile::table({0.0, 0.0}, {0.0, 0.5}), std::invalid_argument);
    CHECK_THROWS_AS(BaseMaterialProfile::table({0.0, 1e-9}, {0.0}), std::invalid_argument);
    // a polynomial with an interior maximum above 1: f = 4 z/h (1 - z/h) peaks at 1 at z = h/2... scaled 1.2
    const double h = 100e-9;
    const auto bump = BaseMaterialProfile::polynomial({0.0, 4.8 / h, -4.8 / (h * h)}, 1.0);
    CHECK(bump.fraction(h) == Approx(0.0).margin(1e-12));
    CHECK_THROWS_AS(bump.check(h), std::invalid_argument);  // only the stationary point shows it
}

TEST_CASE("instance height: integral and literal forms", "[tribochemical_wear]") {
    const BaseMaterialProfile profile = BaseMaterialProfile::table({0.0, 70e-9}, {0.0, 0.35});
    const double delta = 7e-9;
    const double F = 0.35 / 70e-9 * delta * delta / 2.0;
    CHECK(instance_height(profile, delta, 70e-9, InstanceHeightForm::integral) == Approx(F).epsilon(1e-14));
    CHECK(instance_height(profile, delta, 70e-9, InstanceHeightForm::literal) ==
          Approx(F / 70e-9 * delta).epsilon(1e-14));
    CHECK(instance_height(profile, 0.0, 70e-9, InstanceHeightForm::integral) == 0.0);
    CHECK(instance_height_form_from_string("literal") == InstanceHeightForm::literal);
    CHECK_THROWS_AS(instance_height_form_from_string("direct"), std::invalid_argument);
}

TEST_CASE("chord lengths along x on a hand-made mask", "[tribochemical_wear]") {
    Field mask = Field::Zero(6, 3);              // x along rows
    mask(0, 0) = mask(1, 0) = mask(5, 0) = 1.0;  // y_0: runs {0,1} and {5}; one run through a periodic seam
    mask(2, 1) = mask(3, 1) = mask(4, 1) = 1.0;  // y_1: one run of 3
    const ChordStatistics open = contact_chords_along_x(mask, 2e-6, false);
    CHECK(open.runs == 3);
    CHECK(open.cells == 6);
    CHECK(open.mean_length == Approx(2.0 * 2e-6).epsilon(1e-14));
    const ChordStatistics periodic = contact_chords_along_x(mask, 2e-6, true);
    CHECK(periodic.runs == 2);
    CHECK(periodic.mean_length == Approx(3.0 * 2e-6).epsilon(1e-14));
    mask.col(2).setOnes();  // a whole periodic line is one run of 6
    CHECK(contact_chords_along_x(mask, 1.0, true).runs == 3);
    CHECK(contact_chords_along_x(mask, 1.0, true).mean_length == Approx(12.0 / 3.0).epsilon(1e-14));
    CHECK(contact_chords_along_x(Field::Zero(4, 4), 1.0, false).mean_length == 0.0);
}
