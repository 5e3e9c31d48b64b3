// contact.prescribed: exact load of the uniform rectangle, Hertz p0 and load, file import
// (text and .npy), shear = mu p, errors (README "Validation").
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <numbers>

#include "tribosim/testing.hpp"

using namespace tribosim;
using tribosim::testing::make_params;
using tribosim::testing::make_scene;
using tribosim::testing::steel;
using tribosim::testing::TestContext;

TEST_CASE("Uniform rectangle carries exactly the load", "[contact.prescribed]") {
    TestContext context(make_scene(40, 30, 1e-6, Boundary::non_periodic, steel(), steel()));
    context.load_value = 2.0;
    auto node = testing::linked_plugin<ContactModel>();
    // half-widths not on cell boundaries: partial cells get their covered share
    node->configure(
        make_params(
            testing::linked_schema(),
            {{"shape", std::string("uniform")}, {"half_width_x", 7.3e-6}, {"half_width_y", 4.6e-6}, {"friction", 0.2}}),
        context.scene());
    node->run(context);
    CHECK(context.scalar("load") == Approx(2.0).epsilon(1e-12));
    CHECK(context.scalar("max_pressure") == Approx(2.0 / (4.0 * 7.3e-6 * 4.6e-6)).epsilon(1e-12));
    const Field& pressure = context.fields.at("pressure");
    CHECK((context.fields.at("shear_traction") - 0.2 * pressure).abs().maxCoeff() == 0.0);
    CHECK((pressure - pressure.colwise().reverse().eval()).abs().maxCoeff() < 1e-6 * pressure.maxCoeff());
}

TEST_CASE("Hertz ellipse and strip: p0 and load", "[contact.prescribed]") {
    const double a = 40e-6, b = 25e-6, load = 3.0;
    TestContext context(make_scene(200, 200, 0.5e-6, Boundary::non_periodic, steel(), steel()));
    context.load_value = load;
    auto node = testing::linked_plugin<ContactModel>();
    node->configure(make_params(testing::linked_schema(), {{"half_width_x", a}, {"half_width_y", b}}), context.scene());
    node->run(context);
    const double p0 = 3.0 * load / (2.0 * std::numbers::pi * a * b);
    CHECK(context.scalar("max_pressure") == Approx(p0).epsilon(2e-4));  // nearest cell centre at dx/2
    CHECK(context.scalar("load") == Approx(load).epsilon(5e-3));        // midpoint sampling of a sqrt edge
    CHECK(context.scalar("contact_width") == Approx(2.0 * a).margin(1e-6));

    TestContext line(make_scene(100, 8, 1e-6, Boundary::line_contact, steel(), steel()));
    line.load_value = 1.0;
    auto strip = testing::linked_plugin<ContactModel>();
    strip->configure(make_params(testing::linked_schema(), {{"half_width_x", 30e-6}, {"pressure", 1e9}}), line.scene());
    strip->run(line);
    CHECK(line.scalar("max_pressure") == Approx(1e9 * std::sqrt(1.0 - 0.25 / 900.0)).epsilon(1e-12));
    CHECK(line.scalar("load") / line.scene().grid.length_y() ==
          Approx(std::numbers::pi / 2.0 * 1e9 * 30e-6).epsilon(5e-3));  // p0 pi a / 2 per length
}

TEST_CASE("Pressure from text and .npy files", "[contact.prescribed]") {
    TestContext context(make_scene(2, 3, 1e-6, Boundary::non_periodic, steel(), steel()));
    {
        std::ofstream text("prescribed_test.csv");
        text << "# pressure in Pa\n1e6, 2e6, 3e6\n\n4e6 5e6 6e6\n";
    }
    auto node = testing::linked_plugin<ContactModel>();
    node->configure(
        make_params(testing::linked_schema(),
                    {{"shape", std::string("file")}, {"file", std::string("prescribed_test.csv")}, {"scale", 2.0}}),
        context.scene());
    node->run(context);
    CHECK(context.fields.at("pressure")(1, 2) == 12e6);
    CHECK(context.scalar("load") == Approx(42e6 * 1e-12).epsilon(1e-12));
    {
        // a Fortran-ordered float64 array [[1, 2, 3], [4, 5, 6]]
        std::ofstream npy("prescribed_test.npy", std::ios::binary);
        std::string header = "{'descr': '<f8', 'fortran_order': True, 'shape': (2, 3), }";
        while ((10 + header.size() + 1) % 64 != 0) header += ' ';
        header += '\n';
        npy.write("\x93NUMPY\x01\x00", 8);
        const unsigned short length = static_cast<unsigned short>(header.size());
        npy.write(reinterpret_cast<const char*>(&length), 2);
        npy.write(header.data(), static_cast<std::streamsize>(header.size()));
        for (double v : {1.0, 4.0, 2.0, 5.0, 3.0, 6.0}) npy.write(reinterpret_cast<const char*>(&v), 8);
    }
    auto from_npy = testing::linked_plugin<ContactModel>();
    from_npy->configure(make_params(testing::linked_schema(),
                                    {{"shape", std::string("file")}, {"file", std::string("prescribed_test.npy")}}),
                        context.scene());
    from_npy->run(context);
    CHECK(context.fields.at("pressure")(0, 1) == 2.0);
    CHECK(context.fields.at("pressure")(1, 0) == 4.0);
    // wrong size, ragged rows
    TestContext bigger(make_scene(4, 4, 1e-6, Boundary::non_periodic, steel(), steel()));
    auto wrong = testing::linked_plugin<ContactModel>();
    CHECK_THROWS_AS(
        wrong->configure(make_params(testing::linked_schema(),
                                     {{"shape", std::string("file")}, {"file", std::string("prescribed_test.csv")}}),
                         bigger.scene()),
        ParameterError);
    {
        std::ofstream text("prescribed_ragged.csv");
        text << "1 2 3\n4 5\n";
    }
    CHECK_THROWS_WITH(
        wrong->configure(make_params(testing::linked_schema(),
                                     {{"shape", std::string("file")}, {"file", std::string("prescribed_ragged.csv")}}),
                         context.scene()),
        Catch::Contains("prescribed_ragged.csv:2"));
    std::remove("prescribed_test.csv");
    std::remove("prescribed_test.npy");
    std::remove("prescribed_ragged.csv");
}

TEST_CASE("Missing geometry is a parameter error", "[contact.prescribed]") {
    TestContext context(make_scene(8, 8, 1e-6, Boundary::non_periodic, steel(), steel()));
    auto node = testing::linked_plugin<ContactModel>();
    CHECK_THROWS_AS(node->configure(make_params(testing::linked_schema(), {}), context.scene()), ParameterError);
    CHECK_THROWS_AS(
        node->configure(make_params(testing::linked_schema(), {{"shape", std::string("file")}}), context.scene()),
        ParameterError);
}
