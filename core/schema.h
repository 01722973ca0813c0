// The vocabulary of a config struct's visit function, without any YAML.
//
// A struct that is read from a file lists its fields once:
//   template <class V> void visit(V& v) { v("dt_s", dt_s, between(1e-5, 0.01)); ... }
// app/config/config_io.h reads and writes such structs; a controller's parameter
// struct carries its own visit, so its defaults live in one place. The rules
// across fields are a check() beside the visit, returning an optional Problem.
#pragma once

#include <filesystem>
#include <limits>
#include <string>
#include <tuple>
#include <type_traits>
#include <utility>
#include <vector>

#include "core/types.h"

namespace quadsim::config {

// Allowed closed/open interval for a number. Finite values only.
struct Range {
  double lo = -std::numeric_limits<double>::infinity();
  double hi = std::numeric_limits<double>::infinity();
  bool lo_open = false;
  bool hi_open = false;
  std::string describe() const;
  bool contains(double x) const;
};
inline Range any() { return {}; }
inline Range positive() { return {0.0, std::numeric_limits<double>::infinity(), true, false}; }
inline Range non_negative() { return {0.0, std::numeric_limits<double>::infinity(), false, false}; }
inline Range between(double lo, double hi) { return {lo, hi, false, false}; }
inline Range at_least(double lo) { return {lo, std::numeric_limits<double>::infinity(), false, false}; }

// A number in shortest round-trip form ("1e-09", "0.001", "1e+17"), for messages.
std::string number_text(double x);

// A string field restricted to a set of names.
struct Choice {
  std::vector<std::string> allowed;
};

// A YAML value of any shape kept as its text (flow style: "0.5", "trot",
// "[0, 150, 0]"), for values whose type only a later reader knows: a sweep's
// axis values are checked by the scenario's own schema, through --set.
struct YamlText {
  std::string text;
};

// A path written relative to the YAML file that names it; stored absolute.
struct FilePath {
  std::filesystem::path path;
};

// An enum field: its YAML names, in the order the message lists them.
template <typename E>
struct Names {
  std::vector<std::pair<E, const char*>> names;
  // The YAML name of a value ("?" for one the list lacks).
  const char* operator()(E value) const {
    for (const auto& [v, n] : names)
      if (v == value) return n;
    return "?";
  }
};

// What a struct's check() finds wrong across its fields (the rules one
// field's range cannot say): the key it blames, relative to the struct, and
// the rest of the one-line message, the value and what was expected. The
// reader that calls check() adds the file and the key's path (the command
// line's, when --set wrote the key).
struct Problem {
  std::string key;
  std::string text;
};

// A PerLeg<T> read and written as a mapping with one section per leg, keyed by
// the legs' names: in a visit, `PerLegSections<T> s{legs}; v("legs", s, "...")`.
template <typename T>
struct PerLegSections {
  PerLeg<T>& legs;
  template <class V> void visit(V& v) {
    static constexpr const char* kDocs[kNumLegs] = {"front right leg", "front left leg", "rear right leg", "rear left leg"};
    for (Leg leg : kAllLegs) v(name(leg).data(), legs[index(leg)], kDocs[index(leg)]);
  }
};

// Whether a visit argument is a key's doc string (a literal or a const char*).
template <typename A>
inline constexpr bool kIsDoc = std::is_convertible_v<const A&, const char*>;

// The doc string of a visit call's arguments after the field ("" when there is none).
template <typename... A>
const char* doc_of(const A&... args) {
  const char* doc = "";
  ((doc = [&] {
     if constexpr (kIsDoc<A>) return static_cast<const char*>(args);
     else return doc;
   }()),
   ...);
  return doc;
}

// Calls f with args less a trailing doc string: what a visitor that reads or
// writes values passes on to its per-type overloads.
template <typename F, typename... A>
void without_doc(F&& f, const A&... args) {
  if constexpr (sizeof...(A) > 0 && kIsDoc<typename decltype((std::type_identity<A>{}, ...))::type>) {
    const auto all = std::forward_as_tuple(args...);
    [&]<std::size_t... I>(std::index_sequence<I...>) { f(std::get<I>(all)...); }(std::make_index_sequence<sizeof...(A) - 1>());
  } else {
    f(args...);
  }
}

}  // namespace quadsim::config
