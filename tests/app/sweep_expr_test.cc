// The sweep's success-criterion language (app/sweep/sweep_expr.h): precedence, each
// operator and function, strings, nested keys, every parse error with its
// message and column, type errors, missing keys, IEEE behaviour.
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <map>
#include <string>

#include "app/outputs/summary.h"
#include "app/sweep/sweep_expr.h"

using namespace quadsim;
using app::Criterion;
using app::CriterionError;
using app::Value;

namespace {

using Values = std::map<std::string, Value>;

app::CriterionLookup lookup_in(const Values& values) {
  return [&values](const std::string& key) -> std::optional<Value> {
    const auto it = values.find(key);
    if (it == values.end()) return std::nullopt;
    return it->second;
  };
}

bool eval(const std::string& text, const Values& values = {}) { return Criterion::parse(text).evaluate(lookup_in(values)); }

// The message of the CriterionError that parsing text throws ("" if none).
std::string parse_error(const std::string& text) {
  try {
    Criterion::parse(text);
  } catch (const CriterionError& e) {
    return e.what();
  }
  return "";
}

std::string eval_error(const std::string& text, const Values& values) {
  const Criterion c = Criterion::parse(text);
  try {
    c.evaluate(lookup_in(values));
  } catch (const CriterionError& e) {
    return e.what();
  }
  return "";
}

// As a sweep would read a summary: a dotted key walks nested objects.
app::CriterionLookup summary_lookup(const app::Summary& summary) {
  return [&summary](const std::string& key) -> std::optional<Value> {
    const app::Summary* node = &summary;
    for (std::size_t start = 0;;) {
      const std::size_t dot = key.find('.', start);
      const std::string part = key.substr(start, dot == std::string::npos ? std::string::npos : dot - start);
      if (!node->is_object() || !node->contains(part)) return std::nullopt;
      node = &(*node)[part];
      if (dot == std::string::npos) break;
      start = dot + 1;
    }
    if (node->is_boolean()) return Value(node->get<bool>());
    if (node->is_number()) return Value(node->get<double>());
    if (node->is_string()) return Value(node->get<std::string>());
    return std::nullopt;
  };
}

}  // namespace

TEST_CASE("criterion precedence: or < and < not < comparison < + - < * / < unary -", "[sweep_expr]") {
  CHECK(eval("1 + 2 * 3 == 7"));
  CHECK(eval("(1 + 2) * 3 == 9"));
  // not binds looser than comparison and tighter than and: (not a) and b, not not (a and b).
  CHECK_FALSE(eval("not a and b", {{"a", false}, {"b", false}}));
  CHECK(eval("not a and b", {{"a", false}, {"b", true}}));
  CHECK(eval("not 1 == 2"));
  // and binds tighter than or: true or (false and false).
  CHECK(eval("true or false and false"));
  CHECK_FALSE(eval("(true or false) and false"));
  // Left associative.
  CHECK(eval("2 - 1 - 1 == 0"));
  CHECK(eval("8 / 4 / 2 == 1"));
  CHECK(eval("-2 * -3 == 6"));
  CHECK(eval("- -2 == 2"));
  CHECK(eval("-2 + 3 == 1"));
  CHECK(eval("not not true"));
}

TEST_CASE("criterion operators, each on true and false cases", "[sweep_expr]") {
  const Values v{{"x", 2.0}, {"t", true}, {"f", false}};
  CHECK(eval("t or f", v));
  CHECK_FALSE(eval("f or f", v));
  CHECK(eval("t and t", v));
  CHECK_FALSE(eval("t and f", v));
  CHECK(eval("not f", v));
  CHECK_FALSE(eval("not t", v));
  CHECK(eval("x == 2", v));
  CHECK_FALSE(eval("x == 3", v));
  CHECK(eval("x != 3", v));
  CHECK_FALSE(eval("x != 2", v));
  CHECK(eval("x < 3", v));
  CHECK_FALSE(eval("x < 2", v));
  CHECK(eval("x <= 2", v));
  CHECK_FALSE(eval("x <= 1.5", v));
  CHECK(eval("x > 1", v));
  CHECK_FALSE(eval("x > 2", v));
  CHECK(eval("x >= 2", v));
  CHECK_FALSE(eval("x >= 2.5", v));
  CHECK(eval("x + 1 == 3", v));
  CHECK(eval("x - 5 == -3", v));
  CHECK(eval("x * 4 == 8", v));
  CHECK(eval("x / 4 == 0.5", v));
  CHECK(eval("-x == -2", v));
  CHECK(eval("t == true and f == false and t != f", v));
  CHECK(eval("1e-3 == 0.001 and 1E3 == 1000 and 2.5e+1 == 25 and 123 == 123.0"));
  CHECK(eval("1\t<\n2"));  // any white space separates tokens
}

TEST_CASE("criterion functions: abs, min, max, sqrt", "[sweep_expr]") {
  CHECK(eval("abs(-2.5) == 2.5"));
  CHECK(eval("abs(3) == 3"));
  CHECK(eval("min(1, 2) == 1 and min(2, 1) == 1"));
  CHECK(eval("max(1, 2) == 2 and max(2, 1) == 2"));
  CHECK(eval("sqrt(9) == 3"));
  CHECK(eval("abs(min(-3, 1) * max(2, 0)) == sqrt(36)"));
  CHECK(eval("max(1 + 1, 3 - 2) == 2"));
}

TEST_CASE("criterion strings in either quotes", "[sweep_expr]") {
  const Values v{{"robot", std::string("a1")}};
  CHECK(eval("robot == 'a1'", v));
  CHECK(eval("robot == \"a1\"", v));
  CHECK(eval("robot != 'laikago'", v));
  CHECK(eval("\"it's\" == \"it's\" and 'say \"hi\"' != ''"));
  CHECK(eval("'a b' == \"a b\""));
}

TEST_CASE("criterion keys: nested with dots, listed once each in order", "[sweep_expr]") {
  const Criterion c = Criterion::parse("a.b > 1 and c_2 < a.b and segments.0.vx < 1 and c_2 > 0");
  CHECK(c.identifiers() == std::vector<std::string>{"a.b", "c_2", "segments.0.vx"});
  CHECK(c.evaluate(lookup_in({{"a.b", 2.0}, {"c_2", 1.5}, {"segments.0.vx", 0.5}})));
  CHECK(c.text() == "a.b > 1 and c_2 < a.b and segments.0.vx < 1 and c_2 > 0");
  // Keywords are whole words only: these are keys.
  CHECK(Criterion::parse("notable or android or trueish").identifiers() ==
        std::vector<std::string>{"notable", "android", "trueish"});
  // A copy reads the same parsed criterion.
  const Criterion copy = c;
  CHECK(copy.text() == c.text());
  CHECK(copy.identifiers() == c.identifiers());
}

TEST_CASE("criterion parse errors name the column and what was expected", "[sweep_expr]") {
  // Empty text.
  CHECK(parse_error("") == "column 1: expected an expression, got the end of the text");
  CHECK(parse_error("   ") == "column 4: expected an expression, got the end of the text");
  // Unterminated string: the column of its opening quote.
  CHECK(parse_error("robot == 'a1") ==
        "column 10: expected a closing ' for the string starting here, got the end of the text");
  CHECK(parse_error("robot == \"a1'") ==
        "column 10: expected a closing \" for the string starting here, got the end of the text");
  // Unknown function, wrong argument count, bad argument list.
  CHECK(parse_error("floor(x) > 1") == "column 1: expected a function (abs, min, max, sqrt), got 'floor'");
  CHECK(parse_error("1 < max(x)") == "column 5: expected 2 arguments for max, got 1");
  CHECK(parse_error("abs() < 1") == "column 1: expected 1 argument for abs, got 0");
  CHECK(parse_error("abs(1, 2, 3) < 1") == "column 1: expected 1 argument for abs, got 3");
  CHECK(parse_error("min(1 2) < 1") == "column 7: expected ',' or ')' in the arguments of min, got '2'");
  // Missing operand.
  CHECK(parse_error("fell ==") == "column 8: expected an operand (a number, string, true, false, key, function "
                                  "call or '('), got the end of the text");
  CHECK(parse_error("a and or b") == "column 7: expected an operand (a number, string, true, false, key, function "
                                     "call or '('), got 'or'");
  CHECK(parse_error("1 + * 2 > 0") == "column 5: expected an operand (a number, string, true, false, key, function "
                                      "call or '('), got '*'");
  // Trailing tokens.
  CHECK(parse_error("fell == false true") == "column 15: expected an operator or the end of the text, got 'true'");
  CHECK(parse_error("a > 1)") == "column 6: expected an operator or the end of the text, got ')'");
  // Comparisons do not chain.
  CHECK(parse_error("a < b < c") == "column 7: expected 'and' or 'or' between two comparisons (they do not chain), "
                                    "got '<'");
  CHECK(parse_error("a == b != c") == "column 8: expected 'and' or 'or' between two comparisons (they do not chain), "
                                      "got '!='");
  // Unbalanced parentheses.
  CHECK(parse_error("(a > 1") == "column 7: expected ')' for the '(' at column 1, got the end of the text");
  // Characters that are no token.
  CHECK(parse_error("a = 1") == "column 3: expected '==' (one '=' is not an operator), got '='");
  CHECK(parse_error("!a") == "column 1: expected '!=' (negation is 'not'), got '!'");
  CHECK(parse_error("a & b") == "column 3: expected an operand or an operator, got '&'");
  CHECK(parse_error("a > \x01") == "column 5: expected an operand or an operator, got '\\x01'");
  CHECK(parse_error("a. > 1") == "column 3: expected a key name after '.', got ' '");
  CHECK(parse_error("a.") == "column 3: expected a key name after '.', got the end of the text");
  CHECK(parse_error("1e999 > 0") == "column 1: expected a number a double can hold, got '1e999'");
  CHECK(parse_error("x > 1e-400") == "column 5: expected a number a double can hold, got '1e-400'");
  // Too deep, for each way of nesting; one level less parses.
  const int depth = Criterion::kMaxDepth;
  const std::string too_deep_message = "expected at most " + std::to_string(depth) +
                                       " levels of nesting (parentheses, function calls, 'not', unary '-'), got more";
  CHECK(parse_error(std::string(depth, '(') + "true" + std::string(depth, ')')).empty());
  CHECK(parse_error(std::string(depth + 1, '(') + "true" + std::string(depth + 1, ')')) ==
        "column " + std::to_string(depth + 1) + ": " + too_deep_message);
  std::string nots;
  for (int i = 0; i <= depth; ++i) nots += "not ";
  CHECK(parse_error(nots + "true") == "column " + std::to_string(4 * depth + 1) + ": " + too_deep_message);
  CHECK(parse_error(std::string(depth + 1, '-') + "1 < 0") ==
        "column " + std::to_string(depth + 1) + ": " + too_deep_message);
  std::string calls;
  for (int i = 0; i <= depth; ++i) calls += "abs(";
  CHECK(parse_error(calls + "1" + std::string(depth + 1, ')') + " > 0") ==
        "column " + std::to_string(4 * depth + 1) + ": " + too_deep_message);
  // Far deeper than the stack could take without the limit: still the error.
  CHECK(parse_error(std::string(100000, '(')).find(too_deep_message) != std::string::npos);
  // A long flat chain is not nesting.
  std::string sum = "0";
  for (int i = 0; i < 10000; ++i) sum += " + 1";
  CHECK(eval(sum + " == 10000"));
}

TEST_CASE("criterion type errors: at parse time when the text shows them", "[sweep_expr]") {
  CHECK(parse_error("1 + 2") == "column 1: expected a bool as the criterion's result, got a number");
  CHECK(parse_error("'yes'") == "column 1: expected a bool as the criterion's result, got a string");
  CHECK(parse_error("1 and true") == "column 1: expected a bool operand of 'and', got a number");
  CHECK(parse_error("true or 'x'") == "column 9: expected a bool operand of 'or', got a string");
  CHECK(parse_error("not 2") == "column 5: expected a bool operand of 'not', got a number");
  CHECK(parse_error("true + 1 > 0") == "column 1: expected a number operand of '+', got a bool");
  CHECK(parse_error("-'a' < 0") == "column 2: expected a number operand of unary '-', got a string");
  CHECK(parse_error("'a' < 'b'") == "column 1: expected a number operand of '<', got a string");
  CHECK(parse_error("1 >= (1 < 2)") == "column 6: expected a number operand of '>=', got a bool");
  CHECK(parse_error("1 == true") == "column 3: expected two values of the same type for '==', got a number and a bool");
  CHECK(parse_error("abs(true) > 0") == "column 5: expected a number argument of abs, got a bool");
  CHECK(parse_error("max(1, 'x') > 0") == "column 8: expected a number argument of max, got a string");
}

TEST_CASE("criterion type errors: at evaluation, naming the value", "[sweep_expr]") {
  const Values v{{"fell", false}, {"x", 1.5}, {"robot", std::string("a1")}};
  CHECK(eval_error("x", v) == "column 1: expected a bool as the criterion's result, got number 1.5");
  CHECK(eval_error("fell + 1 > 0", v) == "column 1: expected a number operand of '+', got bool false");
  CHECK(eval_error("1 - fell > 0", v) == "column 5: expected a number operand of '-', got bool false");
  CHECK(eval_error("x and true", v) == "column 1: expected a bool operand of 'and', got number 1.5");
  CHECK(eval_error("not robot", v) == "column 5: expected a bool operand of 'not', got string 'a1'");
  CHECK(eval_error("-fell < 0", v) == "column 2: expected a number operand of unary '-', got bool false");
  CHECK(eval_error("robot < 1", v) == "column 1: expected a number operand of '<', got string 'a1'");
  CHECK(eval_error("fell == 0", v) == "column 6: expected two values of the same type for '==', got bool false and "
                                      "number 0");
  CHECK(eval_error("x != robot", v) == "column 3: expected two values of the same type for '!=', got number 1.5 "
                                       "and string 'a1'");
  CHECK(eval_error("sqrt(robot) > 0", v) == "column 6: expected a number argument of sqrt, got string 'a1'");
  // No short circuit: the type error in the right operand is reported although the left decides.
  CHECK(eval_error("true or x", v) == "column 9: expected a bool operand of 'or', got number 1.5");
  CHECK(eval_error("false and robot", v) == "column 11: expected a bool operand of 'and', got string 'a1'");
}

TEST_CASE("criterion missing key: an error naming the key, whatever else decides", "[sweep_expr]") {
  const Values v{{"fell", false}};
  CHECK(eval_error("fell == false and vx_mean_mps > 0", v) ==
        "column 19: expected key 'vx_mean_mps' in the summary, got none");
  CHECK(eval_error("true or a.b", v) == "column 9: expected key 'a.b' in the summary, got none");
}

TEST_CASE("criterion numbers follow IEEE: NaN compares false except !=, 1/0 is inf", "[sweep_expr]") {
  const Values v{{"nan", std::numeric_limits<double>::quiet_NaN()}, {"inf", std::numeric_limits<double>::infinity()}};
  CHECK_FALSE(eval("nan < 1", v));
  CHECK_FALSE(eval("nan >= 1", v));
  CHECK_FALSE(eval("nan == nan", v));
  CHECK(eval("nan != nan", v));
  CHECK_FALSE(eval("abs(nan) < 1", v));
  CHECK_FALSE(eval("min(nan, 0) < 1", v));
  CHECK_FALSE(eval("max(0, nan) < 1", v));
  CHECK(eval("1 / 0 == inf and -1 / 0 == -inf", v));
  CHECK(eval("sqrt(-1) != sqrt(-1)"));
  CHECK(eval("0 == -0"));
}

TEST_CASE("the issue's example criterion against a known summary", "[sweep_expr]") {
  const Criterion c = Criterion::parse("fell == false and abs(vx_mean_mps - vx_cmd_mps) < 0.05");
  CHECK(c.identifiers() == std::vector<std::string>{"fell", "vx_mean_mps", "vx_cmd_mps"});
  app::Summary summary = {{"fell", false}, {"vx_mean_mps", 0.48}, {"vx_cmd_mps", 0.5}, {"gait", {{"name", "trot"}}}};
  CHECK(c.evaluate(summary_lookup(summary)));
  summary["vx_mean_mps"] = 0.44;  // off by 0.06 > 0.05
  CHECK_FALSE(c.evaluate(summary_lookup(summary)));
  summary["vx_mean_mps"] = 0.5;
  summary["fell"] = true;
  CHECK_FALSE(c.evaluate(summary_lookup(summary)));
  CHECK(Criterion::parse("gait.name == 'trot'").evaluate(summary_lookup(summary)));
  summary.erase("vx_cmd_mps");
  try {
    c.evaluate(summary_lookup(summary));
    FAIL("a missing key must throw");
  } catch (const CriterionError& e) {
    CHECK(std::string(e.what()) == "column 37: expected key 'vx_cmd_mps' in the summary, got none");
  }
}
