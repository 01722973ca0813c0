// Strict YAML <-> plain structs.
//
// A config struct lists its fields once, in `template <class V> void visit(V& v)`,
// calling v("key", field, range) for each. ConfigReader fills the struct from
// YAML (unknown keys, wrong types and out-of-range values are InputErrors that
// name file, key, value and what was expected); ConfigWriter emits every field,
// defaults included. YAML keys therefore always equal the struct fields.
#pragma once

#include <cmath>
#include <filesystem>
#include <limits>
#include <optional>
#include <set>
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

class ConfigReader {
 public:
  ConfigReader(YAML::Node node, std::filesystem::path file, std::string path);

  // Parses a whole file into a visitable struct (throws InputError).
  template <typename T>
  static void read_file(const std::filesystem::path& file, T& out, const YAML::Node& root);

  void operator()(const char* key, double& x, Range r = any());
  void operator()(const char* key, int& x, Range r = any());
  void operator()(const char* key, unsigned& x, Range r = any());
  void operator()(const char* key, bool& x);
  void operator()(const char* key, std::string& x);
  void operator()(const char* key, std::string& x, const Choice& choice);
  void operator()(const char* key, FilePath& x);
  void operator()(const char* key, Vec3& x, Range r = any());
  // A fixed-size matrix as a list of rows() * cols() numbers, row by row.
  template <int R, int C>
    requires(R * C != 3 || C != 1)
  void operator()(const char* key, Eigen::Matrix<double, R, C>& x, Range r = any()) {
    double v[R * C];
    if (!numbers(key, v, R * C, r)) return;
    for (int i = 0; i < R; ++i)
      for (int j = 0; j < C; ++j) x(i, j) = v[i * C + j];
  }
  // Absent or null: unset (the default then comes from elsewhere, e.g. the robot model).
  template <typename T, typename... Constraint>
  void operator()(const char* key, std::optional<T>& x, const Constraint&... c) {
    if (!present(key)) {
      x.reset();
      return;
    }
    T value{};
    if (x) value = *x;
    (*this)(key, value, c...);
    x = value;
  }
  void operator()(const char* key, std::vector<double>& x, Range r = any());
  void operator()(const char* key, std::vector<std::string>& x);
  void operator()(const char* key, YamlText& x);
  // A list of YAML values of any shape.
  void operator()(const char* key, std::vector<YamlText>& x);
  // An enum, written in YAML as one of its names.
  template <typename E>
    requires std::is_enum_v<E>
  void operator()(const char* key, E& x, const Names<E>& names) {
    Choice choice;
    std::string text;
    for (const auto& [value, name] : names.names) {
      choice.allowed.emplace_back(name);
      if (value == x) text = name;
    }
    (*this)(key, text, choice);
    for (const auto& [value, name] : names.names)
      if (text == name) x = value;
  }

  template <typename T>
    requires requires(T t, ConfigReader& r) { t.visit(r); }
  void operator()(const char* key, T& section) {
    const YAML::Node child = take(key);
    if (!child) return;
    if (!child.IsMap()) throw error(key, child, "expected a mapping");
    ConfigReader sub(child, file_, join(key));
    section.visit(sub);
    sub.finish();
  }

  template <typename T>
    requires requires(T t, ConfigReader& r) { t.visit(r); }
  void operator()(const char* key, std::vector<T>& items) {
    const YAML::Node child = take(key);
    if (!child) return;
    if (!child.IsSequence()) throw error(key, child, "expected a list");
    items.clear();
    for (std::size_t i = 0; i < child.size(); ++i) {
      if (!child[i].IsMap()) throw error(key, child[i], "expected a list of mappings");
      T item;
      ConfigReader sub(child[i], file_, join(key) + "[" + std::to_string(i) + "]");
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

 private:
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
};

class ConfigWriter {
 public:
  explicit ConfigWriter(YAML::Emitter& out) : out_(out) {}

  template <typename T, typename... Constraint>
  void operator()(const char* key, const T& x, const Constraint&...) {
    out_ << YAML::Key << key << YAML::Value;
    write(x);
  }
  template <typename E>
    requires std::is_enum_v<E>
  void operator()(const char* key, const E& x, const Names<E>& names) {
    out_ << YAML::Key << key << YAML::Value;
    for (const auto& [value, name] : names.names)
      if (value == x) write(std::string(name));
  }

 private:
  void write(double x) { out_ << x; }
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
      for (int j = 0; j < C; ++j) out_ << x(i, j);
    out_ << YAML::EndSeq;
  }
  template <typename T>
  void write(const std::optional<T>& x) {
    if (x) write(*x);
    else out_ << YAML::Null;
  }
  void write(const std::vector<double>& x) {
    out_ << YAML::Flow << YAML::BeginSeq;
    for (double v : x) out_ << v;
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

// Loads a YAML file; a missing file or malformed YAML is an InputError.
YAML::Node load_yaml(const std::filesystem::path& file);

// Applies "a.b.c=value" overrides (value parsed as YAML) to a loaded tree.
void apply_override(YAML::Node& root, const std::filesystem::path& file, const std::string& assignment);

template <typename T>
std::string to_yaml(const T& config) {
  YAML::Emitter out;
  out.SetDoublePrecision(17);
  out << YAML::BeginMap;
  ConfigWriter w(out);
  const_cast<T&>(config).visit(w);
  out << YAML::EndMap;
  return std::string(out.c_str()) + "\n";
}

template <typename T>
void ConfigReader::read_file(const std::filesystem::path& file, T& out, const YAML::Node& root) {
  if (!root.IsMap()) throw input_error(file.string(), "(top level)", "expected a mapping of keys");
  ConfigReader r(root, file, "");
  out.visit(r);
  r.finish();
}

}  // namespace quadsim::config
