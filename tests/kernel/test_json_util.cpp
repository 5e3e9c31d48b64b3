// Requirement: workflow values may reference parameters and simple arithmetic; dot paths and
// name suggestions behave as docs/workflows.md says.
#include <catch2/catch.hpp>
#include <cmath>

#include "json_util.hpp"
#include "workflow.hpp"

using namespace tribosim::kernel;

TEST_CASE("expressions evaluate with precedence, parameters and functions") {
    json parameters = {{"load", 600.0}, {"length", 3.4e-3}, {"name", "x"}};
    CHECK(evaluate_expression("1 + 2 * 3", parameters) == 7.0);
    CHECK(evaluate_expression("(1 + 2) * 3", parameters) == 9.0);
    CHECK(evaluate_expression("2 ^ 3 ^ 2", parameters) == 512.0);  // right associative
    CHECK(evaluate_expression("-2 ^ 2", parameters) == 4.0);       // unary minus binds tighter, as documented
    CHECK(evaluate_expression("$load * 480e-6 / $length", parameters) == Approx(600.0 * 480e-6 / 3.4e-3));
    CHECK(evaluate_expression("sqrt(16) + 2 * pi", parameters) == Approx(4.0 + 2.0 * M_PI));
    CHECK_THROWS_WITH(evaluate_expression("$missing + 1", parameters), Catch::Contains("unknown parameter 'missing'"));
    CHECK_THROWS_WITH(evaluate_expression("$name + 1", parameters), Catch::Contains("not a number"));
    CHECK_THROWS_WITH(evaluate_expression("2 * (3", parameters), Catch::Contains("missing ')'"));
    CHECK_THROWS_WITH(evaluate_expression("1 / 0", parameters), Catch::Contains("not finite"));
}

TEST_CASE("dot paths find and set values; parents must exist") {
    json doc = {{"nodes", {{"contact", {{"params", {{"tolerance", 1e-8}}}}}}}, {"list", {1, 2, 3}}};
    REQUIRE(find_path(doc, "nodes.contact.params.tolerance") != nullptr);
    CHECK(find_path(doc, "list.1")->get<int>() == 2);
    CHECK(find_path(doc, "nodes.thermal") == nullptr);
    set_path(doc, "nodes.contact.params.tolerance", 1e-12);
    CHECK(doc["nodes"]["contact"]["params"]["tolerance"].get<double>() == 1e-12);
    set_path(doc, "nodes.contact.params.max_iterations", 50);
    CHECK(doc["nodes"]["contact"]["params"]["max_iterations"].get<int>() == 50);
    CHECK_THROWS_WITH(set_path(doc, "nodes.thermal.params.x", 1), Catch::Contains("'nodes.thermal' does not exist"));
}

TEST_CASE("close names are suggested, far ones are not") {
    std::vector<std::string> names{"contact.polonsky_keer", "contact.prescribed", "thermal.flash"};
    auto close = closest_names("contact.polonski_keer", names);
    REQUIRE(!close.empty());
    CHECK(close.front() == "contact.polonsky_keer");
    CHECK(closest_names("completely_different", names).empty());
    CHECK(suggestion("tolerence", {"tolerance", "max_iterations"}) == " (did you mean 'tolerance'?)");
}

TEST_CASE("--set values parse as JSON, else as strings") {
    CHECK(parse_value("600").get<int>() == 600);
    CHECK(parse_value("[1, 2]").size() == 2);
    CHECK(parse_value("contact.polonsky_keer").get<std::string>() == "contact.polonsky_keer");
    auto override = parse_override("nodes.a.params.b==1+2");
    CHECK(override.path == "nodes.a.params.b");
    CHECK(override.value.get<std::string>() == "=1+2");
    CHECK_THROWS(parse_override("novalue"));
}

TEST_CASE("load programs: constant, ramp to a maximum, triangular cycles") {
    LoadProgram ramp;
    ramp.kind = LoadProgram::Kind::ramp;
    ramp.rate = 150.0;
    ramp.to = 600.0;
    CHECK(ramp.at(1.0) == Approx(150.0));
    CHECK(ramp.at(10.0) == Approx(600.0));
    CHECK(ramp.rise_time() == Approx(4.0));
    LoadProgram cycles;
    cycles.kind = LoadProgram::Kind::cycles;
    cycles.minimum = 100.0;
    cycles.maximum = 300.0;
    cycles.period = 2.0;
    CHECK(cycles.at(0.0) == Approx(100.0));
    CHECK(cycles.at(1.0) == Approx(300.0));
    CHECK(cycles.at(0.5) == Approx(200.0));
    CHECK(cycles.at(2.5) == Approx(200.0));
}
