#include "controllers/mpc/cpu_affinity.h"

namespace quadsim::mpc {

int usable_cpus() {
  cpu_set_t set;
  CPU_ZERO(&set);
  if (sched_getaffinity(0, sizeof set, &set) != 0) return 1;
  return CPU_COUNT(&set);
}

bool cpu_has_avx2() {
#if defined(__x86_64__)
  __builtin_cpu_init();
  return __builtin_cpu_supports("avx2");
#else
  return false;
#endif
}

ScopedSingleCpu::ScopedSingleCpu(int nth) {
  CPU_ZERO(&all_);
  if (sched_getaffinity(0, sizeof all_, &all_) != 0) return;
  cpu_set_t one;
  CPU_ZERO(&one);
  for (int c = 0, seen = 0; c < CPU_SETSIZE; ++c) {
    if (CPU_ISSET(c, &all_) && seen++ == nth) {
      CPU_SET(c, &one);
      pinned_ = sched_setaffinity(0, sizeof one, &one) == 0;
      return;
    }
  }
}

ScopedSingleCpu::~ScopedSingleCpu() {
  if (pinned_) sched_setaffinity(0, sizeof all_, &all_);
}

}  // namespace quadsim::mpc
