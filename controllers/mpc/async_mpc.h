// Runs ConvexMpc::solve on an owned worker thread so that physics can go on.
//
// Use: submit(input, apply_time_s) at simulated time t, keep stepping physics,
// and at simulated time apply_time_s (e.g. t + one MPC period) call collect(),
// which blocks until the solve is done. The result depends only on the
// sequence of inputs, never on thread timing, so runs are bit-identical to
// solving synchronously, as long as the budget policy is
// BudgetPolicy::kCountOnly (the default). With kFallBack a slow solve
// falls back, and the result depends on the machine.
//
// A worker thread pays only while a core is free for it. Where none is, it
// competes with the caller for a CPU and adds two context switches, futex
// calls and colder caches to every solve, so the asynchronous MPC would cost
// more than the synchronous one. Placement::kAuto therefore solves on the
// caller's thread (Where::kCaller, inside submit) when no core is free:
//  - for good, when the process's affinity allows one CPU (taskset, a
//    one-core container, a sweep worker pinned to its core);
//  - for a spell, when the caller's thread, over the last
//    AutoPlacement::kWindowSubmits solves on the worker, spent more than
//    AutoPlacement::kNoCoreFreeWaitShare of the time it was runnable
//    waiting for a CPU (on the kernel's run queue, not running), as it does
//    when other programs keep every core busy. After the spell the worker is
//    tried again; each spell that ends in a failed try is twice the last.
// The result is the same either way: one ConvexMpc, fed the same inputs in
// the same order.
#pragma once

#include <condition_variable>
#include <functional>
#include <mutex>
#include <optional>
#include <thread>

#include "controllers/mpc/convex_mpc.h"
#include "controllers/mpc/cpu_affinity.h"

namespace quadsim::mpc {

class AsyncMpc {
 public:
  // Where the solves run.
  enum class Where { kWorker, kCaller };
  // kAuto: on the worker while a core is free for it, else on the caller (above).
  enum class Placement { kAuto, kWorker, kCaller };

  // kAuto's rule, fed at every submit; public for its test.
  class AutoPlacement {
   public:
    // Solves move to the caller above this share of the caller's runnable
    // time spent waiting for a CPU (three busy threads on two CPUs wait 1/3
    // of theirs each).
    static constexpr double kNoCoreFreeWaitShare = 0.15;
    // Solves on the worker between two judgements of the share.
    static constexpr int kWindowSubmits = 16;
    // The first spell on the caller, and the longest (spells double).
    static constexpr int kFirstSpellSubmits = 64;
    static constexpr int kLongestSpellSubmits = 4096;
    // Where this submit's solve runs. share_since_last() returns the share of
    // its runnable time since the previous call that the caller's thread
    // spent waiting for a CPU; it is called at the first submit (to start the
    // clock), at the end of each window on the worker and of each spell on
    // the caller.
    Where submit(const std::function<double()>& share_since_last);
    int next_spell_submits() const { return spell_; }

   private:
    Where where_ = Where::kWorker;
    bool started_ = false;
    int count_ = 0;  // submits of the current window or spell
    int spell_ = kFirstSpellSubmits;
  };

  // How many solves ran on the worker and on the caller's thread.
  struct SolveCounts {
    long on_worker = 0;
    long on_caller = 0;
  };

  explicit AsyncMpc(const MpcParams& params, Placement placement = Placement::kAuto);
  ~AsyncMpc();  // finishes a running solve, then joins the worker
  AsyncMpc(const AsyncMpc&) = delete;
  AsyncMpc& operator=(const AsyncMpc&) = delete;

  // Starts a solve. Throws std::logic_error if one is pending (not collected).
  void submit(const MpcInput& input, double apply_time_s);
  bool pending() const { return pending_; }
  // Simulated time at which the pending result is to be applied, s.
  double apply_time_s() const { return apply_time_s_; }
  // Waits for the pending solve and returns it. Throws std::logic_error if none.
  MpcResult collect();
  // Statistics of the underlying MPC; waits for a pending solve first.
  MpcStats stats();
  // Where the last solve ran, or the pending one runs; for the one after,
  // kAuto may decide otherwise at its submit.
  Where where() const { return where_; }
  // Solves since construction, by where they ran.
  SolveCounts solve_counts() const { return counts_; }

 private:
  void run();
  // The share of its runnable time since the last call that the calling
  // thread spent waiting for a CPU.
  double waiting_share_since_last();

  ConvexMpc mpc_;
  std::mutex mutex_;
  std::condition_variable cv_;
  std::optional<MpcInput> job_;       // set by submit, taken by the worker
  std::optional<MpcResult> result_;   // set by the worker, taken by collect
  bool stop_ = false;
  bool pending_ = false;              // caller side: submitted, not collected
  double apply_time_s_ = 0.0;
  Where where_ = Where::kWorker;
  bool adaptive_ = false;             // kAuto with a worker: auto_ may move the solves
  AutoPlacement auto_;
  ThreadCpuTimes judged_;             // the caller's times at auto_'s last look
  SolveCounts counts_;
  std::thread worker_;                // last member: starts after the others exist (none for kCaller)
};

}  // namespace quadsim::mpc
