// The CPUs this process may run on, and pinning it to one of them for a
// while: how AsyncMpc decides where to solve, and how its tests and
// `quadsim bench trot` measure the one-CPU case. And whether the CPU has
// AVX2: which kernel the sparse LDL^T's dense block and H x run.
#pragma once

#include <sched.h>

namespace quadsim::mpc {

// CPUs in this thread's affinity mask; 1 if it cannot be read.
int usable_cpus();

// The calling thread's time on a CPU and, separately, its time runnable but
// waiting for one (the kernel's run queue), since the thread started, in
// seconds; from /proc/thread-self/schedstat. A thread that waits for a CPU
// for a good share of the wall time is on a machine with no core free.
struct ThreadCpuTimes {
  double on_cpu_s = 0.0;
  double waiting_for_cpu_s = 0.0;
};
// False where the kernel does not keep the figures (no schedstat file).
bool read_thread_cpu_times(ThreadCpuTimes& out);

// Whether this CPU runs AVX2 instructions (false off x86-64).
bool cpu_has_avx2();

// Pins the calling thread (and the threads and processes it starts meanwhile,
// which inherit the mask) to the nth CPU (from 0) of its affinity mask;
// restores the mask when destroyed. pinned() is false when the mask could not
// be read or set, or has no nth CPU.
class ScopedSingleCpu {
 public:
  explicit ScopedSingleCpu(int nth = 0);
  ~ScopedSingleCpu();
  ScopedSingleCpu(const ScopedSingleCpu&) = delete;
  ScopedSingleCpu& operator=(const ScopedSingleCpu&) = delete;
  bool pinned() const { return pinned_; }
  // CPUs of the mask before pinning.
  int cpus_before() const { return CPU_COUNT(&all_); }

 private:
  cpu_set_t all_;
  bool pinned_ = false;
};

}  // namespace quadsim::mpc
