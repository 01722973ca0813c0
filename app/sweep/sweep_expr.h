// A sweep's success criterion: a small expression language of our own,
// evaluated on one point's summary (docs/guides/sweeps.md, "Success criteria").
//
//   fell == false and abs(vx_mean_mps - vx_cmd_mps) < 0.05
//
// Values are numbers (double), bools and strings. Operators, lowest
// precedence first: `or`; `and`; `not`; `== != < <= > >=` (they do not
// chain: `a < b < c` is a parse error); `+ -`; `* /`; unary `-`; parentheses.
// Functions: abs(x), min(x, y), max(x, y), sqrt(x). Identifiers are summary
// keys; a dot names a nested key (`a.b` is key b inside object a).
//
// Types are checked: `and`, `or`, `not` take bools; arithmetic, unary `-` and
// `< <= > >=` take numbers; `==`, `!=` take two values of the same type; the
// whole criterion is a bool. A mismatch is an error, never a silent false:
// found at parse time where the types are known from the text (literals,
// operator results), otherwise at evaluation. Every operand is evaluated (no
// short circuit), so a missing key or a type error is reported whatever the
// other operand's value.
//
// Numbers follow IEEE 754: 1 / 0 is inf, sqrt(-1) is NaN, and comparisons
// with NaN are false, except `!=`, which is true; min and max of a NaN are
// NaN. A number literal a double cannot hold (1e999, 1e-400) is a parse error.
//
// Errors are CriterionError (an InputError) with a one-line message that
// starts with the 1-based byte column in the text:
//   "column N: expected <what>, got '<token>'"
// The caller prefixes where the text came from (file, key).
#pragma once

#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "core/input_error.h"

namespace quadsim::app {

// A value in a criterion: number, bool or string.
using Value = std::variant<double, bool, std::string>;

class CriterionError : public InputError {
 public:
  using InputError::InputError;
};

// The value of a key in the summary, or nullopt if it has none (an error
// naming the key). The key is as written, dots included ("a.b").
using CriterionLookup = std::function<std::optional<Value>(const std::string& key)>;

// A parsed criterion: immutable; copies share the parsed form.
class Criterion {
 public:
  // Nested parentheses, function arguments, `not` and unary `-` deeper than
  // this are a parse error (the parser and evaluator recurse per level).
  static constexpr int kMaxDepth = 64;

  // Throws CriterionError for a syntax error, an unknown function, a wrong
  // argument count, too deep nesting or a type error visible in the text.
  static Criterion parse(std::string_view text);

  // Every key the criterion reads, once each, in order of first appearance:
  // for checking a summary (or a sweep's first point) up front.
  const std::vector<std::string>& identifiers() const;

  // Evaluates against one summary. Throws CriterionError for a key lookup
  // does not have or a value of the wrong type, naming the column.
  bool evaluate(const CriterionLookup& lookup) const;

  // The text it was parsed from.
  const std::string& text() const;

 private:
  struct Program;
  explicit Criterion(std::shared_ptr<const Program> program);
  std::shared_ptr<const Program> program_;
};

}  // namespace quadsim::app
