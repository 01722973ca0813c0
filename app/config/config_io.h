// Strict YAML <-> plain structs.
//
// A config struct lists its fields once, in `template <class V> void visit(V& v)`,
// calling v("key", field, range) for each. ConfigReader fills the struct from
// YAML (unknown keys, wrong types and out-of-range values are InputErrors that
// name file, key, value and what was expected); ConfigWriter emits every field,
// defaults included. YAML keys therefore always equal the struct fields.
//
// --set overrides ("a.b[1].c=value") are checked against the same visit
// functions (SchemaWalker), so a key the schema lacks blames the command line.
#pragma once

#include <cmath>
#include <filesystem>
#include <limits>
#include <optional>
#include <set>
#include <string_view>
#include <sstream>
#include <string>
#include <type_traits>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "core/schema.h"
#include "core/types.h"
#include "core/input_error.h"

namespace quadsim::config {

std::string scalar_text(const YAML::Node& node);

// Empty when text is valid UTF-8; else what is wrong ("byte 0xff at offset 6").
std::string utf8_problem(std::string_view text);
// text with every byte that is not valid UTF-8 written as \xNN, for messages.
std::string printable(std::string_view text);

// The candidate closest to word when one is close (at most 2 edits and fewer
// than word has letters, or word begins it); else "".
std::string closest_name(const std::string& word, const std::vector<std::string>& candidates);
// " (did you mean 'x'?)" for closest_name's x; "" when there is none.
std::string did_you_mean(const std::string& word, const std::vector<std::string>& candidates);

// Where a message blames a key that a --set override wrote.
inline constexpr const char* kCommandLine = "command line";

class ConfigReader {
 public:
  // overridden: the key paths --set wrote ("physics.dt_s", "locomotion.commands[1]");
  // an error at or below one of them names the command line, not the file.
  ConfigReader(YAML::Node node, std::filesystem::path file, std::string path,
               const std::vector<std::string>* overridden = nullptr);

  // Parses a whole file into a visitable struct (throws InputError).
  template <typename T>
  static void read_file(const std::filesystem::path& file, T& out, const YAML::Node& root,
                        const std::vector<std::string>* overridden = nullptr);

  // v(key, field, constraints..., doc): the doc string is for app/cli/schema_doc.h, not for reading.
  template <typename T, typename... A>
  void operator()(const char* key, T& x, const A&... a) {
    without_doc([&](const auto&... c) { field(key, x, c...); }, a...);
  }

  // One field of each type (what operator() calls).
  void field(const char* key, double& x, Range r = any());
  void field(const char* key, int& x, Range r = any());
  void field(const char* key, unsigned& x, Range r = any());
  void field(const char* key, bool& x);
  void field(const char* key, std::string& x);
  void field(const char* key, std::string& x, const Choice& choice);
  void field(const char* key, FilePath& x);
  void field(const char* key, Vec3& x, Range r = any());
  // A fixed-size matrix as a list of rows() * cols() numbers, row by row.
  template <int R, int C>
    requires(R * C != 3 || C != 1)
  void field(const char* key, Eigen::Matrix<double, R, C>& x, Range r = any()) {
    double v[R * C];
    if (!numbers(key, v, R * C, r)) return;
    for (int i = 0; i < R; ++i)
      for (int j = 0; j < C; ++j) x(i, j) = v[i * C + j];
  }
  // Absent or null: unset (the default then comes from elsewhere, e.g. the robot model).
  template <typename T, typename... Constraint>
  void field(const char* key, std::optional<T>& x, const Constraint&... c) {
    if (!present(key)) {
      x.reset();
      return;
    }
    T value{};
    if (x) value = *x;
    field(key, value, c...);
    x = value;
  }
  void field(const char* key, std::vector<double>& x, Range r = any());
  void field(const char* key, std::vector<std::string>& x);
  void field(const char* key, YamlText& x);
  // A list of YAML values of any shape.
  void field(const char* key, std::vector<YamlText>& x);
  // An enum, written in YAML as one of its names.
  template <typename E>
    requires std::is_enum_v<E>
  void field(const char* key, E& x, const Names<E>& names) {
    Choice choice;
    std::string text;
    for (const auto& [value, name] : names.names) {
      choice.allowed.emplace_back(name);
      if (value == x) text = name;
    }
    field(key, text, choice);
    for (const auto& [value, name] : names.names)
      if (text == name) x = value;
  }

  template <typename T>
    requires requires(T t, ConfigReader& r) { t.visit(r); }
  void field(const char* key, T& section) {
    const YAML::Node child = take(key);
    if (!child) return;
    if (!child.IsMap()) throw error(key, child, "expected a mapping");
    ConfigReader sub(child, file_, join(key), overridden_);
    section.visit(sub);
    sub.finish();
  }

  template <typename T>
    requires requires(T t, ConfigReader& r) { t.visit(r); }
  void field(const char* key, std::vector<T>& items) {
    const YAML::Node child = take(key);
    if (!child) return;
    if (!child.IsSequence()) throw error(key, child, "expected a list");
    items.clear();
    for (std::size_t i = 0; i < child.size(); ++i) {
      if (!child[i].IsMap()) throw error(key, child[i], "expected a list of mappings");
      T item;
      ConfigReader sub(child[i], file_, join(key) + "[" + std::to_string(i) + "]", overridden_);
      item.visit(sub);
      sub.finish();
      items.push_back(std::move(item));
    }
  }

  // Rejects keys no field consumed.
  void finish() const;
  const std::filesystem::path& file() const { return file_; }
  std::string join(const char* key) const { return path_.empty() ? key : path_ + "." + key; }
  InputError error(const char* key, const YAML::Node& value, const std::string& expected) const;
  // "<file>: <key path>: <problem>", or "command line: --set <key path>: ..." for a key --set wrote.
  InputError error_at(const std::string& key_path, const std::string& problem) const;

 private:
  // Reads an integer of type I, range-checked in I itself before any conversion.
  template <typename I>
  I integer(const char* key, const YAML::Node& node, Range r) const;
  YAML::Node take(const char* key);
  // Reads n numbers of a list into out; false when the key is absent.
  bool numbers(const char* key, double* out, int n, Range r);
  // Whether the key is there and not null (a null is consumed).
  bool present(const char* key);
  double number(const char* key, const YAML::Node& node, Range r) const;

  YAML::Node node_;
  std::filesystem::path file_;
  std::string path_;
  std::vector<std::string> known_;
  const std::vector<std::string>* overridden_ = nullptr;
};

// Whether key_path lies at or below one of the overridden key paths (see ConfigReader).
bool overridden_by(const std::string& key_path, const std::vector<std::string>& overridden);

// A double as YAML text: its shortest round-trip form (number_text: 0.3, not the emitter's
// 0.29999999999999999), and .inf, -.inf, .nan as YAML spells them.
std::string yaml_number(double x);

class ConfigWriter {
 public:
  explicit ConfigWriter(YAML::Emitter& out) : out_(out) {}

  template <typename T, typename... A>
  void operator()(const char* key, const T& x, const A&... a) {
    without_doc([&](const auto&... c) { put(key, x, c...); }, a...);
  }

 private:
  template <typename T, typename... Constraint>
  void put(const char* key, const T& x, const Constraint&...) {
    out_ << YAML::Key << key << YAML::Value;
    write(x);
  }
  template <typename E>
    requires std::is_enum_v<E>
  void put(const char* key, const E& x, const Names<E>& names) {
    out_ << YAML::Key << key << YAML::Value;
    for (const auto& [value, name] : names.names)
      if (value == x) write(std::string(name));
  }

  void write(double x) { out_ << yaml_number(x); }
  void write(int x) { out_ << x; }
  void write(unsigned x) { out_ << x; }
  void write(bool x) { out_ << x; }
  void write(const std::string& x) { out_ << YAML::DoubleQuoted << x; }
  // An unset path is written as null, which reads back as unset.
  void write(const FilePath& x) {
    if (x.path.empty()) out_ << YAML::Null;
    else out_ << YAML::DoubleQuoted << x.path.string();
  }
  void write(const YamlText& x) { out_ << YAML::Load(x.text); }
  void write(const std::vector<YamlText>& x) {
    out_ << YAML::Flow << YAML::BeginSeq;
    for (const auto& v : x) write(v);
    out_ << YAML::EndSeq;
  }
  template <int R, int C>
  void write(const Eigen::Matrix<double, R, C>& x) {
    out_ << YAML::Flow << YAML::BeginSeq;
    for (int i = 0; i < R; ++i)
      for (int j = 0; j < C; ++j) write(x(i, j));
    out_ << YAML::EndSeq;
  }
  template <typename T>
  void write(const std::optional<T>& x) {
    if (x) write(*x);
    else out_ << YAML::Null;
  }
  void write(const std::vector<double>& x) {
    out_ << YAML::Flow << YAML::BeginSeq;
    for (double v : x) write(v);
    out_ << YAML::EndSeq;
  }
  void write(const std::vector<std::string>& x) {
    out_ << YAML::Flow << YAML::BeginSeq;
    for (const auto& v : x) out_ << v;
    out_ << YAML::EndSeq;
  }
  template <typename T>
    requires requires(T t, ConfigWriter& w) { t.visit(w); }
  void write(const T& section) {
    out_ << YAML::BeginMap;
    const_cast<T&>(section).visit(*this);
    out_ << YAML::EndMap;
  }
  template <typename T>
    requires requires(T t, ConfigWriter& w) { t.visit(w); }
  void write(const std::vector<T>& items) {
    out_ << YAML::BeginSeq;
    for (const auto& item : items) write(item);
    out_ << YAML::EndSeq;
  }

  YAML::Emitter& out_;
};

// A node as one line of flow-style YAML ("[0, 150, 0]", "trot", "0.5").
std::string flow_text(const YAML::Node& node);

// The most nodes (keys and values, aliases expanded) a YAML file may hold:
// aliases may multiply a small file ("billion laughs"), and --set, which
// expands them, and every reader would pay for it. The largest shipped file has
// under 1000; a sweep's value lists stay far below this.
inline constexpr std::size_t kMaxYamlNodes = 100000;

// Loads a YAML file; a missing file, malformed YAML, a key given twice in one
// mapping (yaml-cpp would keep the first silently) or more than kMaxYamlNodes
// nodes once its aliases are expanded (counted from the parser's events, so a
// bomb is refused at once, as it is read) is an InputError.
YAML::Node load_yaml(const std::filesystem::path& file);
// The same checks for YAML text; `label` names it in messages.
YAML::Node load_yaml_text(const std::string& text, const std::string& label);

// One step of a --set key: a field name, or a list index ("a.b[1][2].c" is a, b, [1], [2], c).
struct KeyStep {
  std::string name;       // empty for an index
  std::size_t index = 0;  // for an index
  bool is_index = false;
};

// "key.path=value", split; the value parsed as YAML. Throws InputError naming --set.
struct Override {
  std::string key;  // as written, e.g. "locomotion.commands[1].vx_mps"
  std::vector<KeyStep> steps;
  YAML::Node value;
};
Override parse_override(const std::string& assignment);

// Checks an override's key against a visitable struct's fields (throws
// InputError "command line: --set <key>: ..." for an unknown key, an index on a
// field that is not a list, or a missing index where a list of mappings is).
class SchemaWalker {
 public:
  SchemaWalker(const Override& o, std::size_t step, std::string at) : o_(o), step_(step), at_(std::move(at)) {}

  template <typename T, typename... Constraint>
  void operator()(const char* key, T& field, const Constraint&...) {
    known_.emplace_back(key);
    if (found_ || o_.steps[step_].name != key) return;
    found_ = true;
    descend(field, step_ + 1, at_.empty() ? std::string(key) : at_ + "." + key);
  }
  // After the visit: throws when no field matched.
  void finish() const;

 private:
  template <typename T> struct is_optional : std::false_type {};
  template <typename T> struct is_optional<std::optional<T>> : std::true_type {};
  template <typename T> struct is_vector : std::false_type {};
  template <typename T> struct is_vector<std::vector<T>> : std::true_type {};
  template <typename T>
  static constexpr bool kVisitable = requires(T t, SchemaWalker& w) { t.visit(w); };

  template <typename T>
  void descend(T& field, std::size_t step, const std::string& at) const {
    const bool end = step == o_.steps.size();
    if constexpr (is_optional<T>::value) {
      typename T::value_type value{};
      descend(value, step, at);
    } else if constexpr (requires { T::RowsAtCompileTime; }) {
      leaf_list(step, at);
    } else if constexpr (is_vector<T>::value) {
      if constexpr (kVisitable<typename T::value_type>) {
        if (end) return;
        if (!o_.steps[step].is_index) throw fail(at + " is a list; expected " + at + "[index]." + o_.steps[step].name);
        typename T::value_type item{};
        descend(item, step + 1, at + "[" + std::to_string(o_.steps[step].index) + "]");
      } else {
        leaf_list(step, at);
      }
    } else if constexpr (kVisitable<T>) {  // after Eigen, whose matrices have a visit() too
      if (end) return;
      if (o_.steps[step].is_index) throw fail(at + " is a mapping, not a list");
      SchemaWalker sub(o_, step, at);
      field.visit(sub);
      sub.finish();
    } else if (!end) {
      throw fail(at + " is a single value, not a " + (o_.steps[step].is_index ? "list" : "mapping"));
    }
  }
  // A list of numbers or names: the whole list, or one element of it.
  void leaf_list(std::size_t step, const std::string& at) const {
    if (step == o_.steps.size()) return;
    if (!o_.steps[step].is_index) throw fail(at + " is a list of values, not a mapping");
    if (step + 1 != o_.steps.size()) throw fail(at + "[" + std::to_string(o_.steps[step].index) + "] is a single value");
  }
  InputError fail(const std::string& problem) const;

  const Override& o_;
  std::size_t step_;
  std::string at_;
  bool found_ = false;
  std::vector<std::string> known_;
};

// Writes one override into a loaded tree: the one element its key names, its
// aliases expanded first so that no other use of a shared node changes.
// Throws InputError for an index past the end of a list (naming its length).
void write_override(YAML::Node& root, const std::filesystem::path& file, const Override& o);

// The key path an override wrote, in ConfigReader's form ("a.b[1].c").
std::string key_path(const Override& o);

// Parses "key.path=value", checks the key against T's schema, then writes it.
template <typename T>
void apply_override(YAML::Node& root, const std::filesystem::path& file, const std::string& assignment) {
  const Override o = parse_override(assignment);
  T schema{};
  SchemaWalker walker(o, 0, "");
  schema.visit(walker);
  walker.finish();
  write_override(root, file, o);
}

template <typename T>
std::string to_yaml(const T& config) {
  YAML::Emitter out;
  out << YAML::BeginMap;
  ConfigWriter w(out);
  const_cast<T&>(config).visit(w);
  out << YAML::EndMap;
  return std::string(out.c_str()) + "\n";
}

template <typename T>
void ConfigReader::read_file(const std::filesystem::path& file, T& out, const YAML::Node& root,
                             const std::vector<std::string>* overridden) {
  if (!root.IsMap()) throw input_error(file.string(), "(top level)", "expected a mapping of keys");
  ConfigReader r(root, file, "", overridden);
  out.visit(r);
  r.finish();
}

}  // namespace quadsim::config
