#include "controllers/mpc/cpu_affinity.h"

#include <fcntl.h>
#include <unistd.h>

#include <cstdio>

namespace quadsim::mpc {

int usable_cpus() {
  cpu_set_t set;
  CPU_ZERO(&set);
  if (sched_getaffinity(0, sizeof set, &set) != 0) return 1;
  return CPU_COUNT(&set);
}

bool read_thread_cpu_times(ThreadCpuTimes& out) {
  // Three numbers: nanoseconds on a CPU, nanoseconds waiting on a run queue,
  // time slices run.
  const int fd = open("/proc/thread-self/schedstat", O_RDONLY | O_CLOEXEC);
  if (fd < 0) return false;
  char text[96];
  const ssize_t n = read(fd, text, sizeof text - 1);
  close(fd);
  if (n <= 0) return false;
  text[n] = '\0';
  unsigned long long on_cpu_ns = 0, waiting_ns = 0;
  if (std::sscanf(text, "%llu %llu", &on_cpu_ns, &waiting_ns) != 2) return false;
  out.on_cpu_s = 1e-9 * static_cast<double>(on_cpu_ns);
  out.waiting_for_cpu_s = 1e-9 * static_cast<double>(waiting_ns);
  return true;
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
