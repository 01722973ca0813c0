#include "app/sweep/sweep_expr.h"

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <cstdio>

namespace quadsim::app {
namespace {

// A quoted token or value longer than this is cut in messages (fuzzed inputs can be 64 KiB).
constexpr std::size_t kMaxQuotedChars = 40;

enum class Tok {
  kNumber, kString, kKey, kTrue, kFalse, kAnd, kOr, kNot,
  kEq, kNe, kLt, kLe, kGt, kGe, kPlus, kMinus, kStar, kSlash,
  kLParen, kRParen, kComma, kEnd,
};

struct Token {
  Tok kind = Tok::kEnd;
  int column = 0;         // 1-based byte column of its first character
  std::string_view text;  // as written (quotes included for a string)
};

// The static type of an expression: known from the text, or only at evaluation (a key).
enum class Type { kNumber, kBool, kString, kUnknown };

enum class Op { kOr, kAnd, kAdd, kSub, kMul, kDiv, kEq, kNe, kLt, kLe, kGt, kGe };
enum class Fn { kAbs, kMin, kMax, kSqrt };

struct Function {
  std::string_view name;
  Fn fn;
  std::size_t arity;
};
constexpr std::array<Function, 4> kFunctions{{{"abs", Fn::kAbs, 1}, {"min", Fn::kMin, 2}, {"max", Fn::kMax, 2},
                                              {"sqrt", Fn::kSqrt, 1}}};

std::string_view op_name(Op op) {
  constexpr std::array<std::string_view, 12> kNames{"or", "and", "+", "-", "*", "/", "==", "!=", "<", "<=", ">", ">="};
  return kNames[static_cast<std::size_t>(op)];
}

std::string_view type_name(Type type) {
  constexpr std::array<std::string_view, 4> kNames{"a number", "a bool", "a string", "a value"};
  return kNames[static_cast<std::size_t>(type)];
}

Type type_of(const Value& v) {
  if (std::holds_alternative<double>(v)) return Type::kNumber;
  if (std::holds_alternative<bool>(v)) return Type::kBool;
  return Type::kString;
}

// Bytes as they can be printed on one line: non-printable ones as \xNN, long text cut.
std::string printable(std::string_view text) {
  std::string out;
  for (std::size_t i = 0; i < text.size() && i < kMaxQuotedChars; ++i) {
    const auto c = static_cast<unsigned char>(text[i]);
    if (c >= 0x20 && c < 0x7f) {
      out += static_cast<char>(c);
    } else {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\x%02x", c);
      out += buf;
    }
  }
  if (text.size() > kMaxQuotedChars) out += "...";
  return out;
}

std::string quoted(const Token& t) {
  if (t.kind == Tok::kEnd) return "the end of the text";
  std::string out = "'";
  out += printable(t.text);
  return out += "'";
}

std::string format_number(double x) {
  if (std::isnan(x)) return "nan";
  if (std::isinf(x)) return x > 0 ? "inf" : "-inf";
  char buf[32];
  const auto result = std::to_chars(buf, buf + sizeof buf, x);
  return std::string(buf, result.ptr);
}

// "number 3", "bool true", "string 'x'": a value as an error message shows it.
std::string describe(const Value& v) {
  if (const double* x = std::get_if<double>(&v)) return "number " + format_number(*x);
  if (const bool* b = std::get_if<bool>(&v)) return *b ? "bool true" : "bool false";
  return "string '" + printable(std::get<std::string>(v)) + "'";
}

[[noreturn]] void fail(int column, const std::string& message) {
  throw CriterionError("column " + std::to_string(column) + ": " + message);
}

// The one type check, at parse time (value empty: only the static type is known) and at evaluation.
void require(Type want, Type got, const std::optional<Value>& value, int column, const std::string& role) {
  if (got == Type::kUnknown || got == want) return;
  fail(column, "expected " + std::string(type_name(want)) + " " + role + ", got " +
                   (value ? describe(*value) : std::string(type_name(got))));
}

bool is_letter(char c) { return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || c == '_'; }
bool is_digit(char c) { return c >= '0' && c <= '9'; }
bool is_word(char c) { return is_letter(c) || is_digit(c); }

class Lexer {
 public:
  explicit Lexer(std::string_view text) : text_(text) {}

  Token next() {
    while (pos_ < text_.size() && (text_[pos_] == ' ' || text_[pos_] == '\t' || text_[pos_] == '\n' ||
                                   text_[pos_] == '\r'))
      ++pos_;
    const std::size_t start = pos_;
    const int column = static_cast<int>(start) + 1;
    if (pos_ == text_.size()) return {Tok::kEnd, column, {}};
    const char c = text_[pos_];
    if (is_digit(c)) return number(column);
    if (is_letter(c)) return word(column);
    if (c == '\'' || c == '"') {
      const std::size_t close = text_.find(c, pos_ + 1);
      if (close == std::string_view::npos)
        fail(column, std::string("expected a closing ") + c + " for the string starting here, got the end of the text");
      pos_ = close + 1;
      return {Tok::kString, column, text_.substr(start, pos_ - start)};
    }
    // Operators and punctuation: two-character ones first.
    const std::string_view two = text_.substr(pos_, 2);
    struct Punct {
      std::string_view text;
      Tok kind;
    };
    constexpr std::array<Punct, 13> kPuncts{{{"==", Tok::kEq}, {"!=", Tok::kNe}, {"<=", Tok::kLe}, {">=", Tok::kGe},
                                             {"<", Tok::kLt}, {">", Tok::kGt}, {"+", Tok::kPlus}, {"-", Tok::kMinus},
                                             {"*", Tok::kStar}, {"/", Tok::kSlash}, {"(", Tok::kLParen},
                                             {")", Tok::kRParen}, {",", Tok::kComma}}};
    for (const Punct& p : kPuncts) {
      if (two.starts_with(p.text)) {
        pos_ += p.text.size();
        return {p.kind, column, p.text};
      }
    }
    const std::string got = "'" + printable(text_.substr(pos_, 1)) + "'";
    if (c == '=') fail(column, "expected '==' (one '=' is not an operator), got " + got);
    if (c == '!') fail(column, "expected '!=' (negation is 'not'), got " + got);
    fail(column, "expected an operand or an operator, got " + got);
  }

 private:
  // Digits, an optional fraction, an optional exponent: 123, 0.5, 1e-3.
  Token number(int column) {
    const std::size_t start = pos_;
    auto digits = [&] {
      while (pos_ < text_.size() && is_digit(text_[pos_])) ++pos_;
    };
    digits();
    if (pos_ + 1 < text_.size() && text_[pos_] == '.' && is_digit(text_[pos_ + 1])) {
      ++pos_;
      digits();
    }
    if (pos_ < text_.size() && (text_[pos_] == 'e' || text_[pos_] == 'E')) {
      std::size_t at = pos_ + 1;
      if (at < text_.size() && (text_[at] == '+' || text_[at] == '-')) ++at;
      if (at < text_.size() && is_digit(text_[at])) {
        pos_ = at;
        digits();
      }
    }
    return {Tok::kNumber, column, text_.substr(start, pos_ - start)};
  }

  // A key (words joined by dots: a, a.b, segments.0) or a keyword.
  Token word(int column) {
    const std::size_t start = pos_;
    while (pos_ < text_.size() && is_word(text_[pos_])) ++pos_;
    while (pos_ < text_.size() && text_[pos_] == '.') {
      ++pos_;
      if (pos_ == text_.size() || !is_word(text_[pos_])) {
        const Token after{pos_ == text_.size() ? Tok::kEnd : Tok::kKey, static_cast<int>(pos_) + 1,
                          text_.substr(pos_, 1)};
        fail(after.column, "expected a key name after '.', got " + quoted(after));
      }
      while (pos_ < text_.size() && is_word(text_[pos_])) ++pos_;
    }
    const std::string_view w = text_.substr(start, pos_ - start);
    struct Keyword {
      std::string_view text;
      Tok kind;
    };
    constexpr std::array<Keyword, 5> kKeywords{
        {{"and", Tok::kAnd}, {"or", Tok::kOr}, {"not", Tok::kNot}, {"true", Tok::kTrue}, {"false", Tok::kFalse}}};
    for (const Keyword& k : kKeywords)
      if (w == k.text) return {k.kind, column, w};
    return {Tok::kKey, column, w};
  }

  std::string_view text_;
  std::size_t pos_ = 0;
};

// One node of the parsed tree; children are indices into Program::nodes.
// Left-associative chains (a + b - c, a and b and c) are one node with a list,
// so a long chain costs no recursion depth.
struct Node {
  enum class Kind { kLiteral, kKey, kNot, kNeg, kChain, kCompare, kCall };
  Kind kind = Kind::kLiteral;
  int column = 0;                 // where the expression starts
  Type type = Type::kUnknown;     // static type
  Value literal;                  // kLiteral
  std::string key;                // kKey
  Fn fn = Fn::kAbs;               // kCall
  std::vector<int> args;          // operands or arguments
  std::vector<Op> ops;            // kChain: ops[i] joins args[i] and args[i + 1]; kCompare: one
  std::vector<int> op_columns;    // column of each op
};

// == and != take two values of one type, the others two numbers: at parse time
// (values empty, static types) and at evaluation.
void check_comparison(const std::vector<Node>& nodes, const Node& node, Type left, Type right,
                      const std::optional<Value>& lv, const std::optional<Value>& rv) {
  const Op op = node.ops[0];
  if (op == Op::kEq || op == Op::kNe) {
    if (left == Type::kUnknown || right == Type::kUnknown || left == right) return;
    fail(node.op_columns[0], "expected two values of the same type for '" + std::string(op_name(op)) + "', got " +
                                 (lv ? describe(*lv) : std::string(type_name(left))) + " and " +
                                 (rv ? describe(*rv) : std::string(type_name(right))));
  }
  const std::string role = "operand of '" + std::string(op_name(op)) + "'";
  require(Type::kNumber, left, lv, nodes[node.args[0]].column, role);
  require(Type::kNumber, right, rv, nodes[node.args[1]].column, role);
}

class Parser {
 public:
  Parser(std::string_view text, std::vector<Node>& nodes, std::vector<std::string>& identifiers)
      : lexer_(text), nodes_(nodes), identifiers_(identifiers) {
    advance();
  }

  int parse() {
    if (tok_.kind == Tok::kEnd) fail(tok_.column, "expected an expression, got the end of the text");
    const int root = or_expr();
    if (tok_.kind != Tok::kEnd) fail(tok_.column, "expected an operator or the end of the text, got " + quoted(tok_));
    require(Type::kBool, nodes_[root].type, std::nullopt, nodes_[root].column, "as the criterion's result");
    return root;
  }

 private:
  // Counts one level of nesting for as long as it lives.
  class Nest {
   public:
    Nest(Parser& p, int column) : p_(p) {
      if (++p_.depth_ > Criterion::kMaxDepth)
        fail(column, "expected at most " + std::to_string(Criterion::kMaxDepth) +
                         " levels of nesting (parentheses, function calls, 'not', unary '-'), got more");
    }
    ~Nest() { --p_.depth_; }
    Nest(const Nest&) = delete;
    Nest& operator=(const Nest&) = delete;

   private:
    Parser& p_;
  };

  void advance() { tok_ = lexer_.next(); }

  int add(Node node) {
    nodes_.push_back(std::move(node));
    return static_cast<int>(nodes_.size()) - 1;
  }

  // A left-associative chain of operands at one precedence level; one operand is returned as is.
  template <typename Next, typename MatchOp>
  int chain(Next next, MatchOp match) {
    const int first = next();
    std::optional<Op> op = match(tok_.kind);
    if (!op) return first;
    Node node;
    node.kind = Node::Kind::kChain;
    node.column = nodes_[first].column;
    node.args.push_back(first);
    while (op) {
      node.ops.push_back(*op);
      node.op_columns.push_back(tok_.column);
      advance();
      node.args.push_back(next());
      op = match(tok_.kind);
    }
    const bool logical = node.ops.front() == Op::kOr || node.ops.front() == Op::kAnd;
    node.type = logical ? Type::kBool : Type::kNumber;
    for (std::size_t i = 0; i < node.args.size(); ++i) {
      const Op named = node.ops[i == 0 ? 0 : i - 1];
      require(node.type, nodes_[node.args[i]].type, std::nullopt, nodes_[node.args[i]].column,
              "operand of '" + std::string(op_name(named)) + "'");
    }
    return add(std::move(node));
  }

  int or_expr() {
    return chain([this] { return and_expr(); },
                 [](Tok t) { return t == Tok::kOr ? std::optional(Op::kOr) : std::nullopt; });
  }

  int and_expr() {
    return chain([this] { return not_expr(); },
                 [](Tok t) { return t == Tok::kAnd ? std::optional(Op::kAnd) : std::nullopt; });
  }

  int not_expr() {
    if (tok_.kind != Tok::kNot) return comparison();
    const Nest nest(*this, tok_.column);
    Node node;
    node.kind = Node::Kind::kNot;
    node.column = tok_.column;
    node.type = Type::kBool;
    advance();
    node.args.push_back(not_expr());
    require(Type::kBool, nodes_[node.args[0]].type, std::nullopt, nodes_[node.args[0]].column, "operand of 'not'");
    return add(std::move(node));
  }

  static std::optional<Op> comparison_op(Tok t) {
    switch (t) {
      case Tok::kEq: return Op::kEq;
      case Tok::kNe: return Op::kNe;
      case Tok::kLt: return Op::kLt;
      case Tok::kLe: return Op::kLe;
      case Tok::kGt: return Op::kGt;
      case Tok::kGe: return Op::kGe;
      default: return std::nullopt;
    }
  }

  int comparison() {
    const int left = sum();
    const std::optional<Op> op = comparison_op(tok_.kind);
    if (!op) return left;
    Node node;
    node.kind = Node::Kind::kCompare;
    node.column = nodes_[left].column;
    node.type = Type::kBool;
    node.ops.push_back(*op);
    node.op_columns.push_back(tok_.column);
    advance();
    const int right = sum();
    if (comparison_op(tok_.kind))
      fail(tok_.column, "expected 'and' or 'or' between two comparisons (they do not chain), got " + quoted(tok_));
    node.args = {left, right};
    check_comparison(nodes_, node, nodes_[left].type, nodes_[right].type, std::nullopt, std::nullopt);
    return add(std::move(node));
  }

  int sum() {
    return chain([this] { return product(); },
                 [](Tok t) {
                   if (t == Tok::kPlus) return std::optional(Op::kAdd);
                   if (t == Tok::kMinus) return std::optional(Op::kSub);
                   return std::optional<Op>();
                 });
  }

  int product() {
    return chain([this] { return unary(); },
                 [](Tok t) {
                   if (t == Tok::kStar) return std::optional(Op::kMul);
                   if (t == Tok::kSlash) return std::optional(Op::kDiv);
                   return std::optional<Op>();
                 });
  }

  int unary() {
    if (tok_.kind != Tok::kMinus) return primary();
    const Nest nest(*this, tok_.column);
    Node node;
    node.kind = Node::Kind::kNeg;
    node.column = tok_.column;
    node.type = Type::kNumber;
    advance();
    node.args.push_back(unary());
    require(Type::kNumber, nodes_[node.args[0]].type, std::nullopt, nodes_[node.args[0]].column,
            "operand of unary '-'");
    return add(std::move(node));
  }

  int primary() {
    const Token t = tok_;
    Node node;
    node.column = t.column;
    switch (t.kind) {
      case Tok::kNumber: {
        double x = 0.0;
        const auto [ptr, ec] = std::from_chars(t.text.data(), t.text.data() + t.text.size(), x);
        if (ec != std::errc() || ptr != t.text.data() + t.text.size())
          fail(t.column, "expected a number a double can hold, got " + quoted(t));
        node.literal = x;
        node.type = Type::kNumber;
        break;
      }
      case Tok::kString:
        node.literal = std::string(t.text.substr(1, t.text.size() - 2));
        node.type = Type::kString;
        break;
      case Tok::kTrue:
      case Tok::kFalse:
        node.literal = t.kind == Tok::kTrue;
        node.type = Type::kBool;
        break;
      case Tok::kKey:
        advance();
        if (tok_.kind == Tok::kLParen) return call(t);
        node.kind = Node::Kind::kKey;
        node.key = std::string(t.text);
        if (std::find(identifiers_.begin(), identifiers_.end(), node.key) == identifiers_.end())
          identifiers_.push_back(node.key);
        return add(std::move(node));
      case Tok::kLParen: {
        const Nest nest(*this, t.column);
        advance();
        const int inner = or_expr();
        if (tok_.kind != Tok::kRParen)
          fail(tok_.column, "expected ')' for the '(' at column " + std::to_string(t.column) + ", got " + quoted(tok_));
        advance();
        nodes_[inner].column = t.column;  // errors about the group point at its '('
        return inner;
      }
      default:
        fail(t.column, "expected an operand (a number, string, true, false, key, function call or '('), got " +
                           quoted(t));
    }
    advance();
    return add(std::move(node));
  }

  // name(arg, ...), the '(' current.
  int call(const Token& name) {
    const Nest nest(*this, name.column);
    const Function* f = nullptr;
    for (const Function& candidate : kFunctions)
      if (candidate.name == name.text) f = &candidate;
    if (!f) fail(name.column, "expected a function (abs, min, max, sqrt), got " + quoted(name));
    Node node;
    node.kind = Node::Kind::kCall;
    node.column = name.column;
    node.type = Type::kNumber;
    node.fn = f->fn;
    advance();
    if (tok_.kind != Tok::kRParen) {
      node.args.push_back(or_expr());
      while (tok_.kind == Tok::kComma) {
        advance();
        node.args.push_back(or_expr());
      }
      if (tok_.kind != Tok::kRParen)
        fail(tok_.column, "expected ',' or ')' in the arguments of " + std::string(f->name) + ", got " + quoted(tok_));
    }
    if (node.args.size() != f->arity)
      fail(name.column, "expected " + std::to_string(f->arity) + (f->arity == 1 ? " argument" : " arguments") +
                            " for " + std::string(f->name) + ", got " + std::to_string(node.args.size()));
    advance();
    for (const int arg : node.args)
      require(Type::kNumber, nodes_[arg].type, std::nullopt, nodes_[arg].column,
              "argument of " + std::string(f->name));
    return add(std::move(node));
  }

  Lexer lexer_;
  std::vector<Node>& nodes_;
  std::vector<std::string>& identifiers_;
  Token tok_;
  int depth_ = 0;
};

Value evaluate_node(const std::vector<Node>& nodes, int index, const CriterionLookup& lookup) {
  const Node& node = nodes[index];
  // Every operand first (no short circuit), each checked where it was written.
  std::vector<Value> args;
  args.reserve(node.args.size());
  for (const int arg : node.args) args.push_back(evaluate_node(nodes, arg, lookup));
  auto number = [&](std::size_t i, const std::string& role) {
    require(Type::kNumber, type_of(args[i]), args[i], nodes[node.args[i]].column, role);
    return std::get<double>(args[i]);
  };
  auto boolean = [&](std::size_t i, const std::string& role) {
    require(Type::kBool, type_of(args[i]), args[i], nodes[node.args[i]].column, role);
    return std::get<bool>(args[i]);
  };
  switch (node.kind) {
    case Node::Kind::kLiteral:
      return node.literal;
    case Node::Kind::kKey: {
      std::optional<Value> v = lookup(node.key);
      if (!v) fail(node.column, "expected key '" + printable(node.key) + "' in the summary, got none");
      return std::move(*v);
    }
    case Node::Kind::kNot:
      return !boolean(0, "operand of 'not'");
    case Node::Kind::kNeg:
      return -number(0, "operand of unary '-'");
    case Node::Kind::kChain: {
      const bool logical = node.ops.front() == Op::kOr || node.ops.front() == Op::kAnd;
      auto role = [&](std::size_t i) { return "operand of '" + std::string(op_name(node.ops[i == 0 ? 0 : i - 1])) + "'"; };
      if (logical) {
        bool acc = boolean(0, role(0));
        for (std::size_t i = 1; i < args.size(); ++i) {
          const bool b = boolean(i, role(i));
          acc = node.ops[i - 1] == Op::kAnd ? (acc && b) : (acc || b);
        }
        return acc;
      }
      double acc = number(0, role(0));
      for (std::size_t i = 1; i < args.size(); ++i) {
        const double x = number(i, role(i));
        switch (node.ops[i - 1]) {
          case Op::kAdd: acc += x; break;
          case Op::kSub: acc -= x; break;
          case Op::kMul: acc *= x; break;
          default: acc /= x; break;
        }
      }
      return acc;
    }
    case Node::Kind::kCompare: {
      check_comparison(nodes, node, type_of(args[0]), type_of(args[1]), args[0], args[1]);
      const Op op = node.ops[0];
      // std::variant compares doubles with == and !=: IEEE, NaN == NaN is false.
      if (op == Op::kEq) return args[0] == args[1];
      if (op == Op::kNe) return args[0] != args[1];
      const double a = std::get<double>(args[0]);
      const double b = std::get<double>(args[1]);
      switch (op) {
        case Op::kLt: return a < b;
        case Op::kLe: return a <= b;
        case Op::kGt: return a > b;
        default: return a >= b;
      }
    }
    case Node::Kind::kCall: {
      const std::string role = "argument of " + std::string(kFunctions[static_cast<std::size_t>(node.fn)].name);
      switch (node.fn) {
        case Fn::kAbs: return std::fabs(number(0, role));
        case Fn::kSqrt: return std::sqrt(number(0, role));
        // fmin/fmax would drop a NaN; a NaN argument must stay visible in the result.
        case Fn::kMin: {
          const double a = number(0, role), b = number(1, role);
          return std::isnan(a) || std::isnan(b) ? std::nan("") : std::fmin(a, b);
        }
        case Fn::kMax: {
          const double a = number(0, role), b = number(1, role);
          return std::isnan(a) || std::isnan(b) ? std::nan("") : std::fmax(a, b);
        }
      }
    }
  }
  return false;  // unreachable: every kind returns above
}

}  // namespace

struct Criterion::Program {
  std::string text;
  std::vector<std::string> identifiers;
  std::vector<Node> nodes;
  int root = 0;
};

Criterion::Criterion(std::shared_ptr<const Program> program) : program_(std::move(program)) {}

Criterion Criterion::parse(std::string_view text) {
  auto program = std::make_shared<Program>();
  program->text = std::string(text);
  Parser parser(program->text, program->nodes, program->identifiers);
  program->root = parser.parse();
  return Criterion(std::move(program));
}

const std::vector<std::string>& Criterion::identifiers() const { return program_->identifiers; }

const std::string& Criterion::text() const { return program_->text; }

bool Criterion::evaluate(const CriterionLookup& lookup) const {
  const Node& root = program_->nodes[program_->root];
  const Value v = evaluate_node(program_->nodes, program_->root, lookup);
  require(Type::kBool, type_of(v), v, root.column, "as the criterion's result");
  return std::get<bool>(v);
}

}  // namespace quadsim::app
