// numerics/field_expression.hpp: closed forms, precedence and associativity, the field path equal
// to the scalar path cell by cell, the fields named, and bad input (position named, bounded
// length and nesting).
#include <catch2/catch.hpp>

#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "tribosim/errors.hpp"
#include "tribosim/numerics/field_expression.hpp"

using namespace tribosim;
using namespace tribosim::numerics;

namespace {

double scalar(const std::string& text, const std::map<std::string, double>& constants = {}) {
    const FieldExpression expression(text, constants);
    REQUIRE(expression.field_names().empty());
    return expression.evaluate(std::span<const double>{});
}

std::string error_of(const std::string& text) {
    try {
        FieldExpression expression(text, {{"k0", 1.0}});
    } catch (const ParameterError& error) {
        CHECK(error.where() == "expression");
        return error.message();
    }
    FAIL("no error for '" << text << "'");
    return {};
}

}  // namespace

TEST_CASE("numbers, constants, precedence and right-associative powers", "[field_expression]") {
    CHECK(scalar("1 + 2 * 3") == 7.0);
    CHECK(scalar("(1 + 2) * 3") == 9.0);
    CHECK(scalar("8 / 4 / 2") == 1.0);    // left-associative
    CHECK(scalar("8 - 4 - 2") == 2.0);    // left-associative
    CHECK(scalar("2 ^ 3 ^ 2") == 512.0);  // 2^(3^2), not (2^3)^2 = 64
    CHECK(scalar("-2 ^ 2") == -4.0);      // the sign binds looser than ^
    CHECK(scalar("2 ^ -1") == 0.5);
    CHECK(scalar("2 * -3") == -6.0);
    CHECK(scalar("--3") == 3.0);
    CHECK(scalar("+3 - -3") == 6.0);
    CHECK(scalar("1.5e3 + .5 + 2.") == 1502.5);
    CHECK(scalar("2.5E-1") == 0.25);
    CHECK(scalar("pi") == std::numbers::pi);
    CHECK(scalar("cos(pi)") == -1.0);
    CHECK(scalar("sqrt(16) + abs(-2) + exp(0) + log(1) + sin(0)") == 7.0);
    CHECK(scalar("min(3, -1) + max(3, -1)") == 2.0);
    CHECK(scalar("max(min(1, 2), 0.5) ^ 2") == 1.0);
    CHECK(scalar("k0 * exp(-Ea / (8.314 * 300))", {{"k0", 2e-15}, {"Ea", 5e4}}) ==
          Approx(2e-15 * std::exp(-5e4 / (8.314 * 300))).epsilon(1e-15));
    // a dotted name is one constant, not a product
    CHECK(scalar("a.b * 2", {{"a.b", 1.5}}) == 3.0);
    // a division by zero is no compile error: the caller detects the infinity
    CHECK(std::isinf(scalar("1 / 0")));
}

TEST_CASE("the fields an expression names, once each, in order of first use", "[field_expression]") {
    const FieldExpression expression("temperature.pin * pressure + temperature.pin / k0 - friction_coefficient",
                                     {{"k0", 2.0}});
    REQUIRE(expression.field_names() ==
            std::vector<std::string>{"temperature.pin", "pressure", "friction_coefficient"});
    const std::vector<double> values{300.0, 1e9, 0.1};
    CHECK(expression.evaluate(values) == 300.0 * 1e9 + 300.0 / 2.0 - 0.1);
    CHECK(FieldExpression("pi * 2", {}).field_names().empty());
}

TEST_CASE("over a grid: closed forms and the scalar program cell by cell", "[field_expression]") {
    const Eigen::Index rows = 7, cols = 5;
    Field temperature(rows, cols), pressure(rows, cols);
    for (Eigen::Index i = 0; i < rows; ++i)
        for (Eigen::Index j = 0; j < cols; ++j) {
            temperature(i, j) = 300.0 + 25.0 * i + 3.0 * j;
            pressure(i, j) = 1e8 * (1.0 + i * cols + j);
        }
    const std::map<std::string, double> constants{{"k0", 3e-14}, {"Ea", 4.2e4}, {"R", 8.314}};

    SECTION("Arrhenius coefficient") {
        FieldExpression expression("k0 * exp(-Ea / (R * temperature.pin))", constants);
        const Field* fields[] = {&temperature};
        Field k;
        expression.evaluate(fields, rows, cols, k);
        REQUIRE(k.rows() == rows);
        REQUIRE(k.cols() == cols);
        for (Eigen::Index index = 0; index < k.size(); ++index)
            CHECK(k(index) == Approx(3e-14 * std::exp(-4.2e4 / (8.314 * temperature(index)))).epsilon(1e-14));
    }
    SECTION("every operation, the vectorised result equal to the scalar program") {
        const std::string texts[] = {
            "temperature.pin + pressure * 1e-9 - 2",
            "-(temperature.pin / pressure) ^ 0.5 + sqrt(pressure) * 2 ^ -3",
            "max(min(temperature.pin, 350), pressure * 3e-6) - abs(sin(temperature.pin) * cos(pressure))",
            "log(pressure) / log(temperature.pin) + exp(-temperature.pin / 100)",
            "2 ^ (temperature.pin / 100) ^ 0.5",
            "3 - temperature.pin",
            "1 / pressure",
            "min(1, temperature.pin) + max(temperature.pin, 1)",
            "k0 * 2",  // no field: a constant grid
        };
        Field result;
        for (const std::string& text : texts) {
            INFO(text);
            FieldExpression expression(text, constants);
            std::vector<const Field*> fields;
            for (const std::string& name : expression.field_names())
                fields.push_back(name == "pressure" ? &pressure : &temperature);
            expression.evaluate(fields, rows, cols, result);
            expression.evaluate(fields, rows, cols, result);  // the work arrays reused
            REQUIRE(result.rows() == rows);
            for (Eigen::Index index = 0; index < result.size(); ++index) {
                std::vector<double> values;
                for (const Field* field : fields) values.push_back((*field)(index));
                CHECK(result(index) == Approx(expression.evaluate(values)).epsilon(1e-14));
            }
        }
    }
    SECTION("a non-finite cell is found and described") {
        FieldExpression expression("log(temperature.pin - 400)", {});
        const Field* fields[] = {&temperature};
        Field result;
        expression.evaluate(fields, rows, cols, result);
        const auto bad = first_cell_outside(result, -std::numeric_limits<double>::infinity());
        REQUIRE(bad.has_value());
        CHECK(*bad == 0);  // T = 300 K at cell (0, 0)
        CHECK(describe_cell(expression, fields, result, *bad) == "cell (0, 0) = nan where temperature.pin = 300");
        // from row 5 on T > 400 K: log finite
        CHECK(!first_cell_outside(result.bottomRows(2), -std::numeric_limits<double>::infinity()).has_value());
        CHECK(first_cell_outside(temperature, 301.0) == 0);
        CHECK(!first_cell_outside(temperature, 300.0).has_value());
    }
    SECTION("an expression not compiled is a logic error, not a crash") {
        FieldExpression empty;
        Field result;
        CHECK_THROWS_AS(empty.evaluate(std::span<const Field* const>{}, rows, cols, result), std::logic_error);
        CHECK_THROWS_AS(empty.evaluate(std::span<const double>{}), std::logic_error);
    }
    SECTION("fields of another shape are refused") {
        FieldExpression expression("temperature.pin * 2", {});
        const Field small = Field::Zero(2, 2);
        const Field* fields[] = {&small};
        Field result;
        CHECK_THROWS_AS(expression.evaluate(fields, rows, cols, result), std::invalid_argument);
        CHECK_THROWS_AS(expression.evaluate(std::span<const Field* const>{}, rows, cols, result),
                        std::invalid_argument);
    }
}

TEST_CASE("bad expressions name the position", "[field_expression]") {
    CHECK(error_of("") == "expression '', character 1: empty expression");
    CHECK(error_of("1 +") == "expression '1 +', character 4: unexpected end (a number, name or '(' expected)");
    CHECK(error_of("(1 + 2") == "expression '(1 + 2', character 7: missing ')' for the '(' at character 1");
    CHECK(error_of("1 + 2)") == "expression '1 + 2)', character 6: unexpected ')'");
    CHECK(error_of("2 * # 3") == "expression '2 * # 3', character 5: unexpected '#'");
    CHECK(error_of("foo(2)") ==
          "expression 'foo(2)', character 1: unknown function 'foo' (sqrt exp log sin cos abs "
          "min max)");
    CHECK(error_of("min(2)") == "expression 'min(2)', character 1: min takes 2 arguments, not 1");
    CHECK(error_of("exp(1, 2)") == "expression 'exp(1, 2)', character 1: exp takes 1 argument, not 2");
    CHECK(error_of("exp + 1") == "expression 'exp + 1', character 1: function 'exp' without '(' and arguments");
    CHECK(error_of("1.5e") == "expression '1.5e', character 4: exponent of the number without digits");
    CHECK(error_of("2k0") == "expression '2k0', character 1: bad number '2k'");
    CHECK(error_of("1e400") == "expression '1e400', character 1: number 1e400 overflows a double");
    CHECK(error_of("3 < 4").find("character 3: unexpected '<'") != std::string::npos);  // no comparisons
    CHECK(error_of(". + 1").find("character 1: '.' is not a number") != std::string::npos);
    CHECK(error_of("1 2").find("character 3: unexpected '2'") != std::string::npos);
}

TEST_CASE("length and nesting are bounded; deep input is an error, not a stack overflow", "[field_expression]") {
    const int limit = FieldExpression::kMaxNesting;
    // at the limit: accepted
    CHECK(scalar(std::string(limit - 1, '(') + "1" + std::string(limit - 1, ')')) == 1.0);
    CHECK(scalar(std::string(limit - 1, '-') + "1") == -1.0);  // odd count of signs
    for (const std::string& deep : {std::string(100000, '('), std::string(limit, '(') + "1" + std::string(limit, ')'),
                                    std::string(999, '-') + "1"}) {
        const std::string message = error_of(deep.substr(0, std::min<std::size_t>(deep.size(), 1000)));
        CHECK(message.find("nested deeper than 200 levels") != std::string::npos);
    }
    std::string powers = "2";
    for (int i = 0; i < 300; ++i) powers += "^1";
    CHECK(error_of(powers).find("nested deeper than 200 levels") != std::string::npos);
    std::string long_sum = "1";
    while (long_sum.size() < 1001) long_sum += "+1";
    CHECK(error_of(long_sum).find("character 1001: longer than 1000 characters (1001)") != std::string::npos);
    CHECK(error_of(std::string(100000, '(')).find("longer than 1000 characters") != std::string::npos);
    // a long flat sum within the limits: no nesting, 500 terms
    std::string flat = "1";
    for (int i = 1; i < 450; ++i) flat += "+1";
    CHECK(scalar(flat) == 450.0);
}
