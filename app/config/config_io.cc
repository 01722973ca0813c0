#include "app/config/config_io.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>
#include <sstream>
#include <map>

#include <yaml-cpp/eventhandler.h>

namespace quadsim::config {

std::string scalar_text(const YAML::Node& node) {
  if (!node) return "(missing)";
  if (node.IsScalar()) return "'" + node.Scalar() + "'";
  if (node.IsSequence()) return "(a list)";
  if (node.IsMap()) return "(a mapping)";
  return "(null)";
}

std::string yaml_number(double x) {
  if (std::isnan(x)) return ".nan";
  if (std::isinf(x)) return x > 0 ? ".inf" : "-.inf";
  return number_text(x);
}

namespace {

// Length of the valid UTF-8 sequence at text[i], 0 when it is not one (RFC 3629:
// no overlong forms, no surrogates, nothing above U+10FFFF).
std::size_t utf8_sequence(std::string_view text, std::size_t i) {
  const auto byte = [&](std::size_t k) { return static_cast<unsigned char>(text[k]); };
  const unsigned char b = byte(i);
  if (b < 0x80) return 1;
  std::size_t n = 0;
  unsigned lo = 0x80, hi = 0xbf;  // allowed range of the second byte
  if (b >= 0xc2 && b <= 0xdf) n = 2;
  else if (b >= 0xe0 && b <= 0xef) n = 3, lo = b == 0xe0 ? 0xa0 : 0x80, hi = b == 0xed ? 0x9f : 0xbf;
  else if (b >= 0xf0 && b <= 0xf4) n = 4, lo = b == 0xf0 ? 0x90 : 0x80, hi = b == 0xf4 ? 0x8f : 0xbf;
  else return 0;
  if (i + n > text.size()) return 0;
  if (byte(i + 1) < lo || byte(i + 1) > hi) return 0;
  for (std::size_t k = 2; k < n; ++k)
    if (byte(i + k) < 0x80 || byte(i + k) > 0xbf) return 0;
  return n;
}

std::string hex_digits(unsigned char b) {
  constexpr const char* kDigits = "0123456789abcdef";
  return {kDigits[b >> 4], kDigits[b & 0xf]};
}

}  // namespace

std::string utf8_problem(std::string_view text) {
  for (std::size_t i = 0; i < text.size();) {
    const std::size_t n = utf8_sequence(text, i);
    if (n == 0) return "byte 0x" + hex_digits(static_cast<unsigned char>(text[i])) + " at offset " + std::to_string(i);
    i += n;
  }
  return {};
}

std::string printable(std::string_view text) {
  std::string out;
  for (std::size_t i = 0; i < text.size();) {
    const std::size_t n = utf8_sequence(text, i);
    if (n == 0) {
      out += "\\x" + hex_digits(static_cast<unsigned char>(text[i]));
      ++i;
    } else {
      out.append(text.substr(i, n));
      i += n;
    }
  }
  return out;
}

namespace {

// Levenshtein distance: insertions, deletions and substitutions.
std::size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t above = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diagonal = above;
    }
  }
  return row[b.size()];
}

// A suggestion this many edits away or fewer still reads as a slip, not another word.
constexpr std::size_t kMaxSuggestionEdits = 2;
// A prefix this long or longer names a key by its beginning ("dt" for "dt_s").
constexpr std::size_t kMinSuggestionPrefix = 2;

}  // namespace

std::string closest_name(const std::string& word, const std::vector<std::string>& candidates) {
  std::string best;
  std::size_t best_distance = std::numeric_limits<std::size_t>::max();
  for (const std::string& c : candidates) {
    if (c == word) continue;
    const std::size_t d = edit_distance(word, c);
    const bool close = (d <= kMaxSuggestionEdits && d < word.size()) ||
                       (word.size() >= kMinSuggestionPrefix && c.starts_with(word));
    if (close && d < best_distance) {
      best = c;
      best_distance = d;
    }
  }
  return best;
}

std::string did_you_mean(const std::string& word, const std::vector<std::string>& candidates) {
  const std::string best = closest_name(word, candidates);
  return best.empty() ? std::string() : " (did you mean '" + best + "'?)";
}

bool overridden_by(const std::string& key_path, const std::vector<std::string>& overridden) {
  for (const auto& o : overridden)
    if (key_path.starts_with(o) && (key_path.size() == o.size() || key_path[o.size()] == '.' || key_path[o.size()] == '['))
      return true;
  return false;
}

ConfigReader::ConfigReader(YAML::Node node, std::filesystem::path file, std::string path,
                           const std::vector<std::string>* overridden)
    : node_(std::move(node)), file_(std::move(file)), path_(std::move(path)), overridden_(overridden) {}

InputError ConfigReader::error_at(const std::string& key_path, const std::string& problem) const {
  if (overridden_ && overridden_by(key_path, *overridden_)) return input_error(kCommandLine, "--set " + key_path, problem);
  return input_error(file_.string(), key_path, problem);
}

InputError ConfigReader::error(const char* key, const YAML::Node& value, const std::string& expected) const {
  return error_at(join(key), "value " + scalar_text(value) + ", " + expected);
}

YAML::Node ConfigReader::take(const char* key) {
  known_.emplace_back(key);
  const YAML::Node child = node_[key];
  if (child && child.IsNull()) return YAML::Node();
  return child;
}

double ConfigReader::number(const char* key, const YAML::Node& node, Range r) const {
  double x = 0.0;
  if (!node.IsScalar()) throw error(key, node, "expected " + r.describe());
  try {
    x = node.as<double>();
  } catch (const YAML::Exception&) {
    throw error(key, node, "expected " + r.describe());
  }
  if (!r.contains(x)) throw error(key, node, "expected " + r.describe());
  return x;
}

void ConfigReader::field(const char* key, double& x, Range r) {
  if (const YAML::Node n = take(key)) x = number(key, n, r);
}

template <typename I>
I ConfigReader::integer(const char* key, const YAML::Node& n, Range r) const {
  static_assert(sizeof(I) < sizeof(long long) || std::is_signed_v<I>, "I must fit in long long");
  constexpr auto kMin = static_cast<long long>(std::numeric_limits<I>::min());
  constexpr auto kMax = static_cast<long long>(std::numeric_limits<I>::max());
  long long v = 0;
  try {
    v = n.as<long long>();  // wider than I, so a value out of I's range is seen, not wrapped
  } catch (const YAML::Exception&) {
    throw error(key, n, "expected an integer");
  }
  if (v < kMin || v > kMax)
    throw error(key, n, "expected an integer from " + std::to_string(kMin) + " to " + std::to_string(kMax) + " (its type's range)");
  if (!r.contains(static_cast<double>(v))) throw error(key, n, "expected an integer, " + r.describe());
  return static_cast<I>(v);
}

void ConfigReader::field(const char* key, int& x, Range r) {
  if (const YAML::Node n = take(key)) x = integer<int>(key, n, r);
}

void ConfigReader::field(const char* key, unsigned& x, Range r) {
  if (const YAML::Node n = take(key)) x = integer<unsigned>(key, n, r);
}

void ConfigReader::field(const char* key, bool& x) {
  const YAML::Node n = take(key);
  if (!n) return;
  try {
    x = n.as<bool>();
  } catch (const YAML::Exception&) {
    throw error(key, n, "expected true or false");
  }
}

void ConfigReader::field(const char* key, std::string& x) {
  const YAML::Node n = take(key);
  if (!n) return;
  if (!n.IsScalar()) throw error(key, n, "expected a string");
  // Strings reach summary.json and file names; JSON text is UTF-8.
  if (const std::string bad = utf8_problem(n.Scalar()); !bad.empty())
    throw error_at(join(key), "value '" + printable(n.Scalar()) + "' is not valid UTF-8 (" + bad + ")");
  x = n.Scalar();
}

void ConfigReader::field(const char* key, std::string& x, const Choice& choice) {
  const YAML::Node n = take(key);
  if (!n) return;
  std::string allowed;
  for (const auto& a : choice.allowed) allowed += (allowed.empty() ? "" : ", ") + a;
  if (!n.IsScalar() || std::find(choice.allowed.begin(), choice.allowed.end(), n.Scalar()) == choice.allowed.end())
    throw error(key, n, std::string("expected one of: ") + allowed +
                            (n.IsScalar() ? did_you_mean(n.Scalar(), choice.allowed) : std::string()));
  x = n.Scalar();
}

void ConfigReader::field(const char* key, FilePath& x) {
  const YAML::Node n = take(key);
  if (!n || n.IsNull()) return;  // null: unset (how ConfigWriter writes an unset path)
  if (!n.IsScalar()) throw error(key, n, "expected a file path");
  // Paths are recorded in summary.json, which is UTF-8 text (see main.cc's check of command-line paths).
  if (const std::string bad = utf8_problem(n.Scalar()); !bad.empty())
    throw error_at(join(key), "path '" + printable(n.Scalar()) + "' is not valid UTF-8 (" + bad + ")");
  // "" is an unset path (as the writer emits one); whoever needs it says so.
  if (n.Scalar().empty()) {
    x.path.clear();
    return;
  }
  std::filesystem::path p(n.Scalar());
  if (p.is_relative()) p = file_.parent_path() / p;
  x.path = std::filesystem::absolute(p).lexically_normal();
  // A relative path takes this file's directory (or the working directory's) bytes as well.
  if (const std::string bad = utf8_problem(x.path.string()); !bad.empty())
    throw error_at(join(key), "path '" + printable(x.path.string()) + "' is not valid UTF-8 (" + bad + ")");
}

void ConfigReader::field(const char* key, Vec3& x, Range r) {
  const YAML::Node n = take(key);
  if (!n) return;
  if (!n.IsSequence() || n.size() != 3) throw error(key, n, "expected a list of 3 numbers");
  for (std::size_t i = 0; i < 3; ++i) {
    const std::string item = std::string(key) + "[" + std::to_string(i) + "]";
    x[static_cast<int>(i)] = number(item.c_str(), n[i], r);
  }
}

bool ConfigReader::numbers(const char* key, double* out, int count, Range r) {
  const YAML::Node n = take(key);
  if (!n) return false;
  const auto size = static_cast<std::size_t>(count);
  if (!n.IsSequence() || n.size() != size) throw error(key, n, "expected a list of " + std::to_string(count) + " numbers");
  for (std::size_t i = 0; i < size; ++i) {
    const std::string item = std::string(key) + "[" + std::to_string(i) + "]";
    out[i] = number(item.c_str(), n[i], r);
  }
  return true;
}

bool ConfigReader::present(const char* key) {
  const YAML::Node n = node_[key];
  if (!n.IsDefined()) return false;
  if (n.IsNull()) {
    take(key);
    return false;
  }
  return true;
}

void ConfigReader::field(const char* key, std::vector<double>& x, Range r) {
  const YAML::Node n = take(key);
  if (!n) return;
  if (!n.IsSequence()) throw error(key, n, "expected a list of numbers");
  x.clear();
  for (std::size_t i = 0; i < n.size(); ++i) {
    const std::string item = std::string(key) + "[" + std::to_string(i) + "]";
    x.push_back(number(item.c_str(), n[i], r));
  }
}

void ConfigReader::field(const char* key, std::vector<std::string>& x) {
  const YAML::Node n = take(key);
  if (!n) return;
  if (!n.IsSequence()) throw error(key, n, "expected a list of strings");
  x.clear();
  for (std::size_t i = 0; i < n.size(); ++i) {
    if (!n[i].IsScalar()) throw error(key, n[i], "expected a list of strings");
    const std::string item = join(key) + "[" + std::to_string(i) + "]";
    if (const std::string bad = utf8_problem(n[i].Scalar()); !bad.empty())
      throw error_at(item, "value '" + printable(n[i].Scalar()) + "' is not valid UTF-8 (" + bad + ")");
    x.push_back(n[i].Scalar());
  }
}

std::string flow_text(const YAML::Node& node) {
  YAML::Emitter out;
  out.SetDoublePrecision(17);
  out << YAML::Flow << node;
  return out.c_str();
}

void ConfigReader::field(const char* key, YamlText& x) {
  const YAML::Node n = take(key);
  if (!n) return;
  x.text = flow_text(n);
}

void ConfigReader::field(const char* key, std::vector<YamlText>& x) {
  const YAML::Node n = take(key);
  if (!n) return;
  if (!n.IsSequence()) throw error(key, n, "expected a list of values");
  x.clear();
  for (std::size_t i = 0; i < n.size(); ++i) x.push_back({flow_text(n[i])});
}

void ConfigReader::finish() const {
  for (const auto& kv : node_) {
    // A mapping or list as a key ("? [a]: 1") has no name to look up (as<string> would throw).
    if (!kv.first.IsScalar())
      throw error_at(path_.empty() ? "(top level)" : path_,
                     "line " + std::to_string(kv.first.Mark().line + 1) + ": a key that is not a plain name");
    const std::string key = kv.first.as<std::string>();
    if (std::find(known_.begin(), known_.end(), key) != known_.end()) continue;
    std::string allowed;
    for (const auto& k : known_) allowed += (allowed.empty() ? "" : ", ") + k;
    throw error_at(join(key.c_str()), "unknown key" + did_you_mean(key, known_) + "; expected one of: " + allowed);
  }
}

namespace {

// Finds a key given twice in one mapping, and counts the nodes with every alias
// expanded, from the parser's events (a walk of the loaded tree would revisit
// aliased nodes, and yaml-cpp keeps only the first of two keys).
class DuplicateKeyFinder : public YAML::EventHandler {
 public:
  explicit DuplicateKeyFinder(std::string file) : file_(std::move(file)) {}

  void OnDocumentStart(const YAML::Mark&) override {}
  void OnDocumentEnd() override {}
  void OnNull(const YAML::Mark& mark, YAML::anchor_t anchor) override { leaf(mark, nullptr, anchor, 1); }
  // An alias stands for its anchor's whole node, as every reader of the tree sees it.
  void OnAlias(const YAML::Mark& mark, YAML::anchor_t anchor) override { leaf(mark, nullptr, 0, anchor_nodes_[anchor]); }
  void OnScalar(const YAML::Mark& mark, const std::string&, YAML::anchor_t anchor, const std::string& value) override {
    leaf(mark, &value, anchor, 1);
  }
  void OnSequenceStart(const YAML::Mark& mark, const std::string&, YAML::anchor_t anchor, YAML::EmitterStyle::value) override {
    open(mark, false, anchor);
  }
  void OnSequenceEnd() override { close(); }
  void OnMapStart(const YAML::Mark& mark, const std::string&, YAML::anchor_t anchor, YAML::EmitterStyle::value) override {
    open(mark, true, anchor);
  }
  void OnMapEnd() override { close(); }

 private:
  struct Frame {
    bool is_map = false;
    bool expect_key = true;  // a map's next node is a key
    std::size_t items = 0;   // a list's nodes so far
    std::string path;        // key path, as ConfigReader names it
    std::string key;         // a map's last key
    std::map<std::string, int> key_lines;
    YAML::anchor_t anchor = 0;
    YAML::Mark mark;
    std::size_t nodes = 1;   // nodes of the subtree so far, aliases expanded (this one included)
  };

  // Adds n expanded nodes where the parser is; refuses the file once the whole exceeds the limit.
  void count(std::size_t n, const YAML::Mark& mark) {
    std::size_t& into = stack_.empty() ? top_nodes_ : stack_.back().nodes;
    into = std::min(into + n, kMaxYamlNodes + 1);  // saturating: ten levels of ten aliases overflow nothing
    check(mark);
  }
  void check(const YAML::Mark& mark) const {
    std::size_t total = top_nodes_;
    for (const Frame& f : stack_) total = std::min(total + f.nodes, kMaxYamlNodes + 1);
    if (total > kMaxYamlNodes)
      throw input_error(file_, "line " + std::to_string(mark.line + 1),
                        "its aliases (*name) expand to more than " + std::to_string(kMaxYamlNodes) +
                            " nodes (the limit, a guard against a \"billion laughs\" file); expected a config "
                            "of at most that many values and keys once every alias is expanded");
  }

  std::string join(const std::string& path, const std::string& key) const { return path.empty() ? key : path + "." + key; }
  // A node starts: a scalar key of a map is checked against the map's other keys.
  void begin(const YAML::Mark& mark, const std::string* scalar) {
    if (stack_.empty()) return;
    Frame& f = stack_.back();
    if (!f.is_map || !f.expect_key) return;
    f.key = scalar ? *scalar : "(a complex key)";
    if (!scalar) return;
    const auto [it, fresh] = f.key_lines.emplace(*scalar, mark.line + 1);
    if (!fresh)
      throw input_error(file_, join(f.path, *scalar),
                        "key given twice in one mapping, on lines " + std::to_string(it->second) + " and " +
                            std::to_string(mark.line + 1) + "; expected each key once");
  }
  // A node ends: a map alternates key and value, a list counts.
  void end() {
    if (stack_.empty()) return;
    Frame& f = stack_.back();
    if (f.is_map) f.expect_key = !f.expect_key;
    else ++f.items;
  }
  void leaf(const YAML::Mark& mark, const std::string* scalar, YAML::anchor_t anchor, std::size_t nodes) {
    begin(mark, scalar);
    if (anchor != 0) anchor_nodes_[anchor] = nodes;
    count(nodes, mark);
    end();
  }
  void open(const YAML::Mark& mark, bool is_map, YAML::anchor_t anchor) {
    std::string path;
    if (!stack_.empty()) {
      const Frame& p = stack_.back();
      path = p.is_map ? join(p.path, p.key) : p.path + "[" + std::to_string(p.items) + "]";
    }
    begin(mark, nullptr);
    Frame f;
    f.is_map = is_map;
    f.path = std::move(path);
    f.anchor = anchor;
    f.mark = mark;
    stack_.push_back(std::move(f));
    check(mark);
  }
  void close() {
    const Frame f = std::move(stack_.back());
    stack_.pop_back();
    if (f.anchor != 0) anchor_nodes_[f.anchor] = f.nodes;
    count(f.nodes, f.mark);
    end();
  }

  std::string file_;
  std::vector<Frame> stack_;
  std::map<YAML::anchor_t, std::size_t> anchor_nodes_;  // expanded size of each anchored node
  std::size_t top_nodes_ = 0;                           // nodes of the closed top-level subtrees
};

}  // namespace

YAML::Node load_yaml(const std::filesystem::path& file) {
  // The error_code form: a name too long or unreadable is "not found", not an exception.
  std::error_code ec;
  if (!std::filesystem::is_regular_file(file, ec)) throw input_error(file.string(), "(file)", "not found");
  std::ifstream in(file, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  if (!in && !in.eof()) throw input_error(file.string(), "(file)", "cannot read it");
  return load_yaml_text(text.str(), file.string());
}

YAML::Node load_yaml_text(const std::string& text, const std::string& label) {
  const std::filesystem::path file(label);
  try {
    YAML::Node root = YAML::Load(text);
    std::istringstream in(text);
    YAML::Parser parser(in);
    DuplicateKeyFinder finder(file.string());
    // The first document only, as LoadFile reads: on some malformed input (a stray '}') yaml-cpp's
    // HandleNextDocument keeps returning true without consuming anything (found by all three fuzzers).
    parser.HandleNextDocument(finder);
    return root;
  } catch (const YAML::ParserException& e) {
    throw input_error(file.string(), "line " + std::to_string(e.mark.line + 1), "malformed YAML: " + e.msg);
  } catch (const YAML::Exception& e) {
    throw input_error(file.string(), "(file)", std::string("cannot read YAML: ") + e.what());
  }
}

Override parse_override(const std::string& assignment) {
  const auto eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0)
    throw input_error(kCommandLine, "--set " + assignment, "expected key.path=value");
  Override o;
  o.key = assignment.substr(0, eq);
  const auto bad = [&](const std::string& problem) { return input_error(kCommandLine, "--set " + o.key, problem); };
  // key := name ('[' digits ']')* ('.' name ('[' digits ']')*)*
  std::size_t i = 0;
  while (i < o.key.size()) {
    const std::size_t name_end = std::min(o.key.find_first_of(".[]", i), o.key.size());
    if (name_end == i) throw bad("expected a key name at offset " + std::to_string(i) + " (key.path[index].key=value)");
    o.steps.push_back({o.key.substr(i, name_end - i), 0, false});
    i = name_end;
    while (i < o.key.size() && o.key[i] == '[') {
      const std::size_t close = o.key.find(']', i);
      if (close == std::string::npos) throw bad("'[' without ']'");
      const std::string digits = o.key.substr(i + 1, close - i - 1);
      KeyStep step{"", 0, true};
      const auto [ptr, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), step.index);
      if (digits.empty() || ec != std::errc() || ptr != digits.data() + digits.size())
        throw bad("index '" + digits + "' is not a list index (0, 1, 2, ...)");
      o.steps.push_back(step);
      i = close + 1;
    }
    if (i == o.key.size()) break;
    if (o.key[i] != '.') throw bad("unexpected '" + std::string(1, o.key[i]) + "' at offset " + std::to_string(i));
    if (++i == o.key.size()) throw bad("the key ends with '.'");
  }
  try {
    o.value = YAML::Load(assignment.substr(eq + 1));
    // The value's own keys and aliases, checked as a file's are (a bomb fits on a command line).
    std::istringstream in(assignment.substr(eq + 1));
    YAML::Parser parser(in);
    DuplicateKeyFinder finder(std::string(kCommandLine) + ": --set " + o.key);
    parser.HandleNextDocument(finder);
  } catch (const YAML::Exception& e) {
    throw bad("value is not valid YAML: " + e.msg);
  }
  return o;
}

std::string key_path(const Override& o) {
  std::string path;
  for (const KeyStep& s : o.steps)
    path += s.is_index ? "[" + std::to_string(s.index) + "]" : (path.empty() ? "" : ".") + s.name;
  return path;
}

void SchemaWalker::finish() const {
  if (found_) return;
  std::string allowed;
  for (const auto& k : known_) allowed += (allowed.empty() ? "" : ", ") + k;
  throw fail("unknown key '" + o_.steps[step_].name + "'" + (at_.empty() ? "" : " in " + at_) +
             did_you_mean(o_.steps[step_].name, known_) + "; expected one of: " + allowed);
}

InputError SchemaWalker::fail(const std::string& problem) const {
  return input_error(kCommandLine, "--set " + o_.key, problem);
}

namespace {


// A deep copy in which every use of an alias is a node of its own (keys keep their marks).
YAML::Node unshared(const YAML::Node& n, std::size_t& budget, const std::filesystem::path& file) {
  if (budget-- == 0)
    throw input_error(file.string(), "(file)", "its aliases (*name) expand to more than " + std::to_string(kMaxYamlNodes) +
                                                   " nodes (the limit)");
  switch (n.Type()) {
    case YAML::NodeType::Map: {
      YAML::Node out(YAML::NodeType::Map);
      for (const auto& kv : n) out.force_insert(kv.first, unshared(kv.second, budget, file));
      return out;
    }
    case YAML::NodeType::Sequence: {
      YAML::Node out(YAML::NodeType::Sequence);
      for (const auto& item : n) out.push_back(unshared(item, budget, file));
      return out;
    }
    case YAML::NodeType::Scalar: {
      YAML::Node out(n.Scalar());
      out.SetTag(n.Tag());
      return out;
    }
    case YAML::NodeType::Null: return YAML::Node(YAML::NodeType::Null);
    default: return YAML::Node();
  }
}

}  // namespace

void write_override(YAML::Node& root, const std::filesystem::path& file, const Override& o) {
  // Aliases share one node: assigning through one would change every use.
  std::size_t budget = kMaxYamlNodes;
  root = unshared(root, budget, file);
  // yaml-cpp nodes are handles: walk with reset() so assignment edits the tree, not a copy.
  YAML::Node node;
  node.reset(root);
  std::string at;
  for (std::size_t i = 0; i < o.steps.size(); ++i) {
    const KeyStep& s = o.steps[i];
    const bool last = i + 1 == o.steps.size();
    YAML::Node child;
    if (s.is_index) {
      const std::size_t length = node.IsSequence() ? node.size() : 0;
      if (s.index >= length)
        throw input_error(kCommandLine, "--set " + o.key,
                          "index " + std::to_string(s.index) + " is past the end of " + at +
                              (node.IsSequence() ? ", which has " + std::to_string(length) + (length == 1 ? " item" : " items") + " in "
                                                 : ", which is not given in ") +
                              file.string() + (length == 0 ? " (set the whole list: " + at + "=[...])" : ""));
      at += "[" + std::to_string(s.index) + "]";
      if (last) {
        node[s.index] = o.value;
        return;
      }
      child = node[s.index];
    } else {
      at += (at.empty() ? "" : ".") + s.name;
      if (last) {
        node[s.name] = o.value;
        return;
      }
      child = node[s.name];
    }
    const bool next_is_index = o.steps[i + 1].is_index;
    if (!child || child.IsNull()) {
      // A section the file leaves out takes its defaults; a list it leaves out has no element to set.
      if (!next_is_index) {
        if (s.is_index) node[s.index] = YAML::Node(YAML::NodeType::Map);
        else node[s.name] = YAML::Node(YAML::NodeType::Map);
        child = s.is_index ? node[s.index] : node[s.name];
      }
    } else if (next_is_index ? !child.IsSequence() : !child.IsMap()) {
      throw input_error(file.string(), at, "value " + scalar_text(child) + ", expected " +
                                               (next_is_index ? "a list" : "a mapping") + " (--set " + o.key + ")");
    }
    node.reset(child);
  }
}

}  // namespace quadsim::config
