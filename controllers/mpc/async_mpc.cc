#include "controllers/mpc/async_mpc.h"

#include <algorithm>
#include <stdexcept>

#include "controllers/mpc/cpu_affinity.h"

namespace quadsim::mpc {
namespace {

AsyncMpc::Where place(AsyncMpc::Placement p) {
  if (p == AsyncMpc::Placement::kWorker) return AsyncMpc::Where::kWorker;
  if (p == AsyncMpc::Placement::kCaller) return AsyncMpc::Where::kCaller;
  return usable_cpus() >= 2 ? AsyncMpc::Where::kWorker : AsyncMpc::Where::kCaller;
}

}  // namespace

AsyncMpc::Where AsyncMpc::AutoPlacement::submit(const std::function<double()>& share_since_last) {
  if (!started_) {
    started_ = true;
    share_since_last();
  }
  ++count_;
  if (where_ == Where::kWorker && count_ > kWindowSubmits) {
    count_ = 1;
    if (share_since_last() > kNoCoreFreeWaitShare)
      where_ = Where::kCaller;
    else
      spell_ = kFirstSpellSubmits;  // a window passed on the worker: the next spell starts short
  } else if (where_ == Where::kCaller && count_ > spell_) {
    count_ = 1;
    share_since_last();  // the worker's window starts now
    where_ = Where::kWorker;
    spell_ = std::min(2 * spell_, kLongestSpellSubmits);  // the next, should this try fail
  }
  return where_;
}

AsyncMpc::AsyncMpc(const MpcParams& params, Placement placement) : mpc_(params), where_(place(placement)) {
  if (where_ != Where::kWorker) return;
  ThreadCpuTimes times;
  adaptive_ = placement == Placement::kAuto && read_thread_cpu_times(times);
  worker_ = std::thread([this] { run(); });
}

double AsyncMpc::waiting_share_since_last() {
  ThreadCpuTimes times;
  if (!read_thread_cpu_times(times)) return 0.0;
  const double on_cpu_s = times.on_cpu_s - judged_.on_cpu_s;
  const double waiting_s = times.waiting_for_cpu_s - judged_.waiting_for_cpu_s;
  judged_ = times;
  // Clamped: a share measured across two submitting threads means nothing.
  return on_cpu_s + waiting_s > 0.0 ? std::clamp(waiting_s / (on_cpu_s + waiting_s), 0.0, 1.0) : 0.0;
}

AsyncMpc::~AsyncMpc() {
  if (!worker_.joinable()) return;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
  }
  cv_.notify_all();
  worker_.join();
}

void AsyncMpc::submit(const MpcInput& input, double apply_time_s) {
  if (pending_) throw std::logic_error("AsyncMpc::submit: the previous result was not collected");
  // Nothing is pending, so the worker is idle: either thread may solve next.
  if (adaptive_) where_ = auto_.submit([this] { return waiting_share_since_last(); });
  if (where_ == Where::kCaller) {
    ++counts_.on_caller;
    result_ = mpc_.solve(input);
    pending_ = true;
    apply_time_s_ = apply_time_s;
    return;
  }
  ++counts_.on_worker;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    job_ = input;
  }
  pending_ = true;
  apply_time_s_ = apply_time_s;
  cv_.notify_all();
}

MpcResult AsyncMpc::collect() {
  if (!pending_) throw std::logic_error("AsyncMpc::collect: nothing was submitted");
  if (where_ == Where::kCaller) {
    pending_ = false;
    MpcResult r = std::move(*result_);
    result_.reset();
    return r;
  }
  std::unique_lock<std::mutex> lock(mutex_);
  cv_.wait(lock, [this] { return result_.has_value(); });
  MpcResult r = std::move(*result_);
  result_.reset();
  pending_ = false;
  return r;
}

MpcStats AsyncMpc::stats() {
  if (!worker_.joinable()) return mpc_.stats();
  std::unique_lock<std::mutex> lock(mutex_);
  cv_.wait(lock, [this] { return !job_.has_value() && (!pending_ || result_.has_value()); });
  return mpc_.stats();
}

void AsyncMpc::run() {
  std::unique_lock<std::mutex> lock(mutex_);
  for (;;) {
    cv_.wait(lock, [this] { return stop_ || job_.has_value(); });
    if (stop_ && !job_.has_value()) return;
    MpcInput input = std::move(*job_);
    job_.reset();
    lock.unlock();
    MpcResult r = mpc_.solve(input);
    lock.lock();
    result_ = std::move(r);
    cv_.notify_all();
  }
}

}  // namespace quadsim::mpc
