// A plain tree of values, the shape of a JSON document: what
// Simulation::summary() returns (the figures of summary.json), without tying
// the public API to any JSON library.
#pragma once

#include <cstdint>
#include <map>
#include <stdexcept>
#include <string>
#include <variant>
#include <vector>

namespace quadsim {

class Value {
 public:
  using Array = std::vector<Value>;
  using Object = std::map<std::string, Value>;  // keys in sorted order, as summary.json writes them
  using Data = std::variant<std::nullptr_t, bool, std::int64_t, double, std::string, Array, Object>;

  Value() = default;  // null
  Value(Data data) : data_(std::move(data)) {}

  // What it holds. A null is a figure with no samples (a run that fell before
  // its evaluation window has no mean velocity), never a 0.
  bool is_null() const { return std::holds_alternative<std::nullptr_t>(data_); }
  bool is_bool() const { return std::holds_alternative<bool>(data_); }
  bool is_integer() const { return std::holds_alternative<std::int64_t>(data_); }
  bool is_number() const { return is_integer() || std::holds_alternative<double>(data_); }
  bool is_string() const { return std::holds_alternative<std::string>(data_); }
  bool is_array() const { return std::holds_alternative<Array>(data_); }
  bool is_object() const { return std::holds_alternative<Object>(data_); }

  // The value as that type; throws std::runtime_error naming the type held otherwise.
  bool as_bool() const { return get<bool>("a bool"); }
  std::int64_t as_integer() const { return get<std::int64_t>("an integer"); }
  // An integer or a floating-point number, as a double.
  double as_number() const {
    if (is_integer()) return static_cast<double>(std::get<std::int64_t>(data_));
    return get<double>("a number");
  }
  const std::string& as_string() const { return get<std::string>("a string"); }
  const Array& as_array() const { return get<Array>("an array"); }
  const Object& as_object() const { return get<Object>("an object"); }

  // An object's member; throws std::out_of_range naming the key when it has none.
  const Value& operator[](const std::string& key) const {
    const Object& o = as_object();
    const auto it = o.find(key);
    if (it == o.end()) throw std::out_of_range("no key '" + key + "'");
    return it->second;
  }
  bool contains(const std::string& key) const { return is_object() && as_object().count(key) > 0; }
  const Data& data() const { return data_; }

 private:
  template <class T>
  const T& get(const char* wanted) const {
    if (const T* v = std::get_if<T>(&data_)) return *v;
    throw std::runtime_error(std::string("quadsim::Value: expected ") + wanted);
  }
  Data data_;
};

}  // namespace quadsim
