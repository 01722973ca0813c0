// Ipopt 3.11.9 re-reads every option at each ReOptimizeTNLP: its
// IpoptApplication::call_optimize initialises the whole algorithm, and each
// strategy object asks its OptionsList again (a lower-cased copy of the name,
// a look-up among some 350 registered options, then among the set ones, then
// strtod of the stored text): about 8 % of an MPC solve's instructions for
// answers that cannot change between two solves. The installed headers reach
// nothing below IpoptApplication, but OptionsList's Get and Set methods are
// exported virtual functions that libipopt's vtable binds by name, so the
// definitions in ipopt_options_memo.cc take their place in a process whose
// executable (or a library loaded before libipopt into the global scope)
// carries them, as ipopt_qp.cc does for Ipopt's clocks.
//
// They pass every call through to Ipopt's own, unless the calling thread is
// inside a solve of an application whose answers are being remembered
// (ScopedOptionMemory): then the first Get of a (kind, tag, prefix) asks Ipopt
// and the next ones, in this solve and the following ones, are answered from
// memory. Ipopt reads from a copy of the application's list that it makes for
// each optimisation, so the memory belongs to the application, not to a list.
// Ipopt itself sets a few options inside OptimizeTNLP (those that
// mehrotra_algorithm and the warm start imply, on its copy): a tag set while
// remembering is never remembered again, under any prefix. A SetIfUnset of a
// tag already set sets nothing and forgets nothing. A ReadFromStream
// while remembering stops remembering altogether. A Set or read of any list
// outside a solve (as a constructor's) makes every memory start afresh at its
// next solve. Only lower-case tags without a prefix of their own, as Ipopt
// asks, are remembered.
// They are bound in the quadsim executable, in programs linking libquadsim
// and in the Python module (LD_DEBUG=bindings shows libipopt's vtable bound
// to them there too); where they are not (a host that loaded its own Ipopt
// first), nothing is remembered and Ipopt answers as always.
#pragma once

#include <functional>
#include <set>
#include <string>
#include <string_view>
#include <unordered_map>
#include <variant>

namespace quadsim::mpc {

// What one application's option look-ups answered; empty at first.
class OptionMemory {
 public:
  struct Answer {
    bool found = false;  // what the Get returned: set by the user, not the default
    std::variant<double, int, bool, std::string> value;
  };
  // The Get's kind ('s'tring, 'e'num, 'b'ool, 'n'umeric, 'i'nteger), its
  // prefix, a unit separator and its tag: "nresto.\x1fbound_push".
  using Key = std::string;
  struct KeyHash {
    using is_transparent = void;
    std::size_t operator()(std::string_view key) const { return std::hash<std::string_view>{}(key); }
  };
  std::unordered_map<Key, Answer, KeyHash, std::equal_to<>> answers;
  std::set<std::string, std::less<>> unremembered_tags;  // set while remembering: always asked
  bool remembering = true;  // false for good once an options stream was read while remembering
  long changes_seen = -1;   // Sets outside solves when the answers were learnt (none yet)
};

// Remembers into `memory` on this thread while alive (one solve); not nested.
// Every solve is in one, those that remember nothing too (a null memory):
// Ipopt's own Sets inside a solve are not changes from outside.
class ScopedOptionMemory {
 public:
  explicit ScopedOptionMemory(OptionMemory* memory);
  ~ScopedOptionMemory();
  ScopedOptionMemory(const ScopedOptionMemory&) = delete;
  ScopedOptionMemory& operator=(const ScopedOptionMemory&) = delete;
};

// Counts since the process started, over all threads.
struct IpoptOptionsMemoCounts {
  long answered_from_memory = 0;  // Gets answered without Ipopt
  long asked_ipopt = 0;           // Gets passed to Ipopt while remembering (then remembered)
  long forgotten = 0;             // tags set while remembering, and option streams read then
};
IpoptOptionsMemoCounts ipopt_options_memo_counts();

}  // namespace quadsim::mpc
