#include "controllers/mpc/ipopt_options_memo.h"

#include <dlfcn.h>

#include <algorithm>
#include <atomic>
#include <cctype>
#include <cstdio>
#include <cstdlib>
#include <iterator>
#include <string>

#include <coin/IpOptionsList.hpp>

namespace quadsim::mpc {
namespace {

using Ipopt::Index;
using Ipopt::Number;
using Ipopt::OptionsList;

// Ipopt's own definition of `mangled`, looked up in libipopt itself (not in
// the global scope, where the definitions below sit).
void* ipopt_definition(const char* mangled) {
  static void* const library = [] {
    Dl_info info{};
    void* const factory = dlsym(RTLD_DEFAULT, "IpoptApplicationFactory");
    if (factory == nullptr || dladdr(factory, &info) == 0 || info.dli_fname == nullptr) return static_cast<void*>(nullptr);
    return dlopen(info.dli_fname, RTLD_LAZY | RTLD_NOLOAD);
  }();
  void* const function = library != nullptr ? dlsym(library, mangled) : nullptr;
  if (function == nullptr) {
    // Unreachable: libipopt binds a definition below only if it names the symbol itself.
    std::fprintf(stderr, "quadsim: Ipopt's %s was not found in libipopt\n", mangled);
    std::abort();
  }
  return function;
}

// A member function of OptionsList called as a function of `this` and its
// arguments (the Itanium C++ ABI passes `this` first).
template <class Function> Function ipopt_member(const char* mangled) {
  return reinterpret_cast<Function>(ipopt_definition(mangled));
}

// Counts over all threads (relaxed: they order nothing).
std::atomic<long> answered_from_memory{0}, asked_ipopt{0}, forgotten{0};

// The memory of the application being solved on this thread, if any, and
// whether this thread is inside a solve at all (remembering or not).
thread_local OptionMemory* remembering_for = nullptr;
thread_local bool in_solve = false;

// Sets and reads of any list outside a solve (an application's constructor,
// a caller between solves): each one makes every memory start afresh.
std::atomic<long> changes_outside_solves{0};

// Only what Ipopt itself asks: lower-case tags without a prefix of their own
// (a Set's tag is matched by its lower-cased last component).
bool rememberable(const std::string& tag) {
  return std::none_of(tag.begin(), tag.end(), [](unsigned char c) { return std::isupper(c) || c == '.'; });
}

// The key of a Get (OptionMemory::Key) in `buffer`.
std::string_view key_of(char kind, const std::string& tag, const std::string& prefix, std::string& buffer) {
  buffer.assign(1, kind);
  buffer.append(prefix).append(1, '\x1f').append(tag);
  return buffer;
}

// The answer of Get `kind` for (tag, prefix): from memory when this thread is
// remembering and was asked before, else from `ask_ipopt` (then remembered).
template <class T, class Ask>
bool answer(char kind, const std::string& tag, const std::string& prefix, T& value, const Ask& ask_ipopt) {
  OptionMemory* const memory = remembering_for;
  if (memory == nullptr) return ask_ipopt(value);
  // A remembered answer is of a rememberable tag, never forgotten since (forget
  // erases a tag's answers, forget_all all of them): so the look-up, the usual
  // case, comes first, and the tag's checks only when it misses.
  thread_local std::string buffer;  // no allocation per look-up once it has grown
  const auto known = memory->answers.find(key_of(kind, tag, prefix, buffer));
  if (known != memory->answers.end()) {
    answered_from_memory.fetch_add(1, std::memory_order_relaxed);
    value = std::get<T>(known->second.value);
    return known->second.found;
  }
  if (!memory->remembering || !rememberable(tag) || memory->unremembered_tags.count(std::string_view(tag)) > 0)
    return ask_ipopt(value);
  const bool found = ask_ipopt(value);  // throws for an unknown option: nothing remembered
  // Ipopt's Get may have set this very tag (none known), or read a stream.
  if (!memory->remembering || memory->unremembered_tags.count(std::string_view(tag)) > 0) return found;
  asked_ipopt.fetch_add(1, std::memory_order_relaxed);
  std::string key;
  key_of(kind, tag, prefix, key);
  memory->answers.insert_or_assign(std::move(key), OptionMemory::Answer{found, value});
  return found;
}

// A Set of `tag` while remembering: Ipopt sets some options itself inside
// OptimizeTNLP (those mehrotra_algorithm and the warm start imply, on its copy
// of the list), so that tag's answers are never remembered again, whatever
// the prefix; the other tags' answers stay what they were.
void forget(const std::string& tag) {
  OptionMemory* const memory = remembering_for;
  if (!in_solve) changes_outside_solves.fetch_add(1, std::memory_order_relaxed);
  if (memory == nullptr || !memory->remembering) return;
  std::string name = tag.substr(tag.rfind('.') + 1);  // "resto.bound_push" sets bound_push under a prefix
  std::transform(name.begin(), name.end(), name.begin(), [](unsigned char c) { return std::tolower(c); });
  if (memory->unremembered_tags.count(name) > 0) return;  // set again in every OptimizeTNLP
  const std::string ending = '\x1f' + name;
  for (auto it = memory->answers.begin(); it != memory->answers.end();) {
    const std::string& key = it->first;
    const bool of_tag = key.size() >= ending.size() && key.compare(key.size() - ending.size(), ending.size(), ending) == 0;
    it = of_tag ? memory->answers.erase(it) : std::next(it);
  }
  memory->unremembered_tags.insert(std::move(name));
  forgotten.fetch_add(1, std::memory_order_relaxed);
}

// A read of a whole options stream while remembering: nothing is remembered again.
void forget_all() {
  OptionMemory* const memory = remembering_for;
  if (!in_solve) changes_outside_solves.fetch_add(1, std::memory_order_relaxed);
  if (memory == nullptr || !memory->remembering) return;
  memory->answers.clear();
  memory->remembering = false;
  forgotten.fetch_add(1, std::memory_order_relaxed);
}

// A Set passed to Ipopt, then forgotten while remembering.
template <class Set, class Value>
bool set_then_forget(Set ipopt, OptionsList* list, const std::string& tag, const Value& value, bool allow_clobber,
                     bool dont_print) {
  const bool set = ipopt(list, tag, value, allow_clobber, dont_print);
  forget(tag);
  return set;
}

}  // namespace

ScopedOptionMemory::ScopedOptionMemory(OptionMemory* memory) {
  // A list changed since this memory learnt its answers: learn them again.
  const long changes = changes_outside_solves.load(std::memory_order_relaxed);
  if (memory != nullptr && memory->changes_seen != changes) {
    memory->answers.clear();
    memory->changes_seen = changes;
  }
  remembering_for = memory;
  in_solve = true;
}

ScopedOptionMemory::~ScopedOptionMemory() {
  remembering_for = nullptr;
  in_solve = false;
}

IpoptOptionsMemoCounts ipopt_options_memo_counts() {
  return {answered_from_memory.load(std::memory_order_relaxed), asked_ipopt.load(std::memory_order_relaxed),
          forgotten.load(std::memory_order_relaxed)};
}

}  // namespace quadsim::mpc

// The definitions libipopt's OptionsList vtable binds to (ipopt_options_memo.h).
// Exported, so also from a -fvisibility=hidden library. Not seen: clear(),
// operator= and SetRegisteredOptions, inline in Ipopt's header; Ipopt calls
// them only while it builds an application, before a list is frozen.
namespace Ipopt {

using quadsim::mpc::answer;
using quadsim::mpc::forget;
using quadsim::mpc::forget_all;
using quadsim::mpc::ipopt_member;
using quadsim::mpc::set_then_forget;

__attribute__((visibility("default"))) bool OptionsList::GetStringValue(const std::string& tag, std::string& value,
                                                                        const std::string& prefix) const {
  using Get = bool (*)(const OptionsList*, const std::string&, std::string&, const std::string&);
  static const Get ipopt = ipopt_member<Get>(
      "_ZNK5Ipopt11OptionsList14GetStringValueERKNSt7__cxx1112basic_stringIcSt11char_traitsIcESaIcEEERS6_S8_");
  return answer('s', tag, prefix, value, [&](std::string& v) { return ipopt(this, tag, v, prefix); });
}

__attribute__((visibility("default"))) bool OptionsList::GetEnumValue(const std::string& tag, Index& value,
                                                                      const std::string& prefix) const {
  using Get = bool (*)(const OptionsList*, const std::string&, Index&, const std::string&);
  static const Get ipopt = ipopt_member<Get>(
      "_ZNK5Ipopt11OptionsList12GetEnumValueERKNSt7__cxx1112basic_stringIcSt11char_traitsIcESaIcEEERiS8_");
  return answer('e', tag, prefix, value, [&](Index& v) { return ipopt(this, tag, v, prefix); });
}

__attribute__((visibility("default"))) bool OptionsList::GetBoolValue(const std::string& tag, bool& value,
                                                                      const std::string& prefix) const {
  using Get = bool (*)(const OptionsList*, const std::string&, bool&, const std::string&);
  static const Get ipopt = ipopt_member<Get>(
      "_ZNK5Ipopt11OptionsList12GetBoolValueERKNSt7__cxx1112basic_stringIcSt11char_traitsIcESaIcEEERbS8_");
  return answer('b', tag, prefix, value, [&](bool& v) { return ipopt(this, tag, v, prefix); });
}

__attribute__((visibility("default"))) bool OptionsList::GetNumericValue(const std::string& tag, Number& value,
                                                                         const std::string& prefix) const {
  using Get = bool (*)(const OptionsList*, const std::string&, Number&, const std::string&);
  static const Get ipopt = ipopt_member<Get>(
      "_ZNK5Ipopt11OptionsList15GetNumericValueERKNSt7__cxx1112basic_stringIcSt11char_traitsIcESaIcEEERdS8_");
  return answer('n', tag, prefix, value, [&](Number& v) { return ipopt(this, tag, v, prefix); });
}

__attribute__((visibility("default"))) bool OptionsList::GetIntegerValue(const std::string& tag, Index& value,
                                                                         const std::string& prefix) const {
  using Get = bool (*)(const OptionsList*, const std::string&, Index&, const std::string&);
  static const Get ipopt = ipopt_member<Get>(
      "_ZNK5Ipopt11OptionsList15GetIntegerValueERKNSt7__cxx1112basic_stringIcSt11char_traitsIcESaIcEEERiS8_");
  return answer('i', tag, prefix, value, [&](Index& v) { return ipopt(this, tag, v, prefix); });
}

__attribute__((visibility("default"))) bool OptionsList::SetStringValue(const std::string& tag, const std::string& value,
                                                                        bool allow_clobber, bool dont_print) {
  using Set = bool (*)(OptionsList*, const std::string&, const std::string&, bool, bool);
  static const Set ipopt = ipopt_member<Set>(
      "_ZN5Ipopt11OptionsList14SetStringValueERKNSt7__cxx1112basic_stringIcSt11char_traitsIcESaIcEEES8_bb");
  return set_then_forget(ipopt, this, tag, value, allow_clobber, dont_print);
}

__attribute__((visibility("default"))) bool OptionsList::SetNumericValue(const std::string& tag, Number value,
                                                                         bool allow_clobber, bool dont_print) {
  using Set = bool (*)(OptionsList*, const std::string&, Number, bool, bool);
  static const Set ipopt = ipopt_member<Set>(
      "_ZN5Ipopt11OptionsList15SetNumericValueERKNSt7__cxx1112basic_stringIcSt11char_traitsIcESaIcEEEdbb");
  return set_then_forget(ipopt, this, tag, value, allow_clobber, dont_print);
}

__attribute__((visibility("default"))) bool OptionsList::SetIntegerValue(const std::string& tag, Index value,
                                                                         bool allow_clobber, bool dont_print) {
  using Set = bool (*)(OptionsList*, const std::string&, Index, bool, bool);
  static const Set ipopt = ipopt_member<Set>(
      "_ZN5Ipopt11OptionsList15SetIntegerValueERKNSt7__cxx1112basic_stringIcSt11char_traitsIcESaIcEEEibb");
  return set_then_forget(ipopt, this, tag, value, allow_clobber, dont_print);
}

// The SetIfUnsets forget nothing themselves: nothing when the tag was set
// already (Mehrotra's defaults, which the application sets itself), and an
// unset tag Ipopt sets through its Set, called through libipopt's PLT and so
// through the definition above, which forgets it (tested).
__attribute__((visibility("default"))) bool OptionsList::SetStringValueIfUnset(const std::string& tag,
                                                                               const std::string& value,
                                                                               bool allow_clobber, bool dont_print) {
  using Set = bool (*)(OptionsList*, const std::string&, const std::string&, bool, bool);
  static const Set ipopt = ipopt_member<Set>(
      "_ZN5Ipopt11OptionsList21SetStringValueIfUnsetERKNSt7__cxx1112basic_stringIcSt11char_traitsIcESaIcEEES8_bb");
  return ipopt(this, tag, value, allow_clobber, dont_print);  // forgets nothing itself (above)
}

__attribute__((visibility("default"))) bool OptionsList::SetNumericValueIfUnset(const std::string& tag, Number value,
                                                                                bool allow_clobber, bool dont_print) {
  using Set = bool (*)(OptionsList*, const std::string&, Number, bool, bool);
  static const Set ipopt = ipopt_member<Set>(
      "_ZN5Ipopt11OptionsList22SetNumericValueIfUnsetERKNSt7__cxx1112basic_stringIcSt11char_traitsIcESaIcEEEdbb");
  return ipopt(this, tag, value, allow_clobber, dont_print);  // forgets nothing itself (above)
}

__attribute__((visibility("default"))) bool OptionsList::SetIntegerValueIfUnset(const std::string& tag, Index value,
                                                                                bool allow_clobber, bool dont_print) {
  using Set = bool (*)(OptionsList*, const std::string&, Index, bool, bool);
  static const Set ipopt = ipopt_member<Set>(
      "_ZN5Ipopt11OptionsList22SetIntegerValueIfUnsetERKNSt7__cxx1112basic_stringIcSt11char_traitsIcESaIcEEEibb");
  return ipopt(this, tag, value, allow_clobber, dont_print);  // forgets nothing itself (above)
}

__attribute__((visibility("default"))) bool OptionsList::ReadFromStream(const Journalist& jnlst, std::istream& is) {
  using Read = bool (*)(OptionsList*, const Journalist&, std::istream&);
  static const Read ipopt = ipopt_member<Read>("_ZN5Ipopt11OptionsList14ReadFromStreamERKNS_10JournalistERSi");
  const bool read = ipopt(this, jnlst, is);
  forget_all();
  return read;
}

}  // namespace Ipopt
