#include "app/config_io.h"

#include <algorithm>

namespace quadsim::config {

std::string scalar_text(const YAML::Node& node) {
  if (!node) return "(missing)";
  if (node.IsScalar()) return "'" + node.Scalar() + "'";
  if (node.IsSequence()) return "(a list)";
  if (node.IsMap()) return "(a mapping)";
  return "(null)";
}

ConfigReader::ConfigReader(YAML::Node node, std::filesystem::path file, std::string path)
    : node_(std::move(node)), file_(std::move(file)), path_(std::move(path)) {}

InputError ConfigReader::error(const char* key, const YAML::Node& value, const std::string& expected) const {
  return input_error(file_.string(), join(key), "value " + scalar_text(value) + ", " + expected);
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

void ConfigReader::operator()(const char* key, double& x, Range r) {
  if (const YAML::Node n = take(key)) x = number(key, n, r);
}

void ConfigReader::operator()(const char* key, int& x, Range r) {
  const YAML::Node n = take(key);
  if (!n) return;
  long v = 0;
  try {
    v = n.as<long>();
  } catch (const YAML::Exception&) {
    throw error(key, n, "expected an integer");
  }
  if (!r.contains(static_cast<double>(v))) throw error(key, n, "expected an integer, " + r.describe());
  x = static_cast<int>(v);
}

void ConfigReader::operator()(const char* key, unsigned& x, Range r) {
  int v = static_cast<int>(x);
  Range nonneg = r;
  nonneg.lo = std::max(nonneg.lo, 0.0);
  (*this)(key, v, nonneg);
  x = static_cast<unsigned>(v);
}

void ConfigReader::operator()(const char* key, bool& x) {
  const YAML::Node n = take(key);
  if (!n) return;
  try {
    x = n.as<bool>();
  } catch (const YAML::Exception&) {
    throw error(key, n, "expected true or false");
  }
}

void ConfigReader::operator()(const char* key, std::string& x) {
  const YAML::Node n = take(key);
  if (!n) return;
  if (!n.IsScalar()) throw error(key, n, "expected a string");
  x = n.Scalar();
}

void ConfigReader::operator()(const char* key, std::string& x, const Choice& choice) {
  const YAML::Node n = take(key);
  if (!n) return;
  std::string allowed;
  for (const auto& a : choice.allowed) allowed += (allowed.empty() ? "" : ", ") + a;
  if (!n.IsScalar() || std::find(choice.allowed.begin(), choice.allowed.end(), n.Scalar()) == choice.allowed.end())
    throw error(key, n, "expected one of: " + allowed);
  x = n.Scalar();
}

void ConfigReader::operator()(const char* key, FilePath& x) {
  const YAML::Node n = take(key);
  if (!n || n.IsNull()) return;  // null: unset (how ConfigWriter writes an unset path)
  if (!n.IsScalar()) throw error(key, n, "expected a file path");
  // "" is an unset path (as the writer emits one); whoever needs it says so.
  if (n.Scalar().empty()) {
    x.path.clear();
    return;
  }
  std::filesystem::path p(n.Scalar());
  if (p.is_relative()) p = file_.parent_path() / p;
  x.path = std::filesystem::absolute(p).lexically_normal();
}

void ConfigReader::operator()(const char* key, Vec3& x, Range r) {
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

void ConfigReader::operator()(const char* key, std::vector<double>& x, Range r) {
  const YAML::Node n = take(key);
  if (!n) return;
  if (!n.IsSequence()) throw error(key, n, "expected a list of numbers");
  x.clear();
  for (std::size_t i = 0; i < n.size(); ++i) {
    const std::string item = std::string(key) + "[" + std::to_string(i) + "]";
    x.push_back(number(item.c_str(), n[i], r));
  }
}

void ConfigReader::operator()(const char* key, std::vector<std::string>& x) {
  const YAML::Node n = take(key);
  if (!n) return;
  if (!n.IsSequence()) throw error(key, n, "expected a list of strings");
  x.clear();
  for (std::size_t i = 0; i < n.size(); ++i) {
    if (!n[i].IsScalar()) throw error(key, n[i], "expected a list of strings");
    x.push_back(n[i].Scalar());
  }
}

std::string flow_text(const YAML::Node& node) {
  YAML::Emitter out;
  out.SetDoublePrecision(17);
  out << YAML::Flow << node;
  return out.c_str();
}

void ConfigReader::operator()(const char* key, YamlText& x) {
  const YAML::Node n = take(key);
  if (!n) return;
  x.text = flow_text(n);
}

void ConfigReader::operator()(const char* key, std::vector<YamlText>& x) {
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
      throw input_error(file_.string(), path_.empty() ? "(top level)" : path_,
                        "line " + std::to_string(kv.first.Mark().line + 1) + ": a key that is not a plain name");
    const std::string key = kv.first.as<std::string>();
    if (std::find(known_.begin(), known_.end(), key) != known_.end()) continue;
    std::string allowed;
    for (const auto& k : known_) allowed += (allowed.empty() ? "" : ", ") + k;
    throw input_error(file_.string(), join(key.c_str()), "unknown key; expected one of: " + allowed);
  }
}

YAML::Node load_yaml(const std::filesystem::path& file) {
  // The error_code form: a name too long or unreadable is "not found", not an exception.
  std::error_code ec;
  if (!std::filesystem::is_regular_file(file, ec)) throw input_error(file.string(), "(file)", "not found");
  try {
    return YAML::LoadFile(file.string());
  } catch (const YAML::ParserException& e) {
    throw input_error(file.string(), "line " + std::to_string(e.mark.line + 1), "malformed YAML: " + e.msg);
  } catch (const YAML::Exception& e) {
    throw input_error(file.string(), "(file)", std::string("cannot read YAML: ") + e.what());
  }
}

void apply_override(YAML::Node& root, const std::filesystem::path& file, const std::string& assignment) {
  const auto eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0)
    throw input_error(file.string(), "--set " + assignment, "expected key.path=value");
  const std::string path = assignment.substr(0, eq);
  YAML::Node value;
  try {
    value = YAML::Load(assignment.substr(eq + 1));
  } catch (const YAML::Exception& e) {
    throw input_error(file.string(), "--set " + path, "value is not valid YAML: " + e.msg);
  }
  std::vector<std::string> keys;
  std::stringstream ss(path);
  for (std::string k; std::getline(ss, k, '.');) keys.push_back(k);
  // yaml-cpp nodes are handles: walk with reset() so assignment edits the tree, not a copy.
  YAML::Node node;
  node.reset(root);
  for (std::size_t i = 0; i + 1 < keys.size(); ++i) {
    if (!node[keys[i]] || !node[keys[i]].IsMap()) node[keys[i]] = YAML::Node(YAML::NodeType::Map);
    YAML::Node next = node[keys[i]];
    node.reset(next);
  }
  node[keys.back()] = value;
}

}  // namespace quadsim::config
