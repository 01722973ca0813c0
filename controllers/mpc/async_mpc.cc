#include "controllers/mpc/async_mpc.h"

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

AsyncMpc::AsyncMpc(const MpcParams& params, Placement placement) : mpc_(params), where_(place(placement)) {
  if (where_ == Where::kWorker) worker_ = std::thread([this] { run(); });
}

AsyncMpc::~AsyncMpc() {
  if (where_ == Where::kCaller) return;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
  }
  cv_.notify_all();
  worker_.join();
}

void AsyncMpc::submit(const MpcInput& input, double apply_time_s) {
  if (pending_) throw std::logic_error("AsyncMpc::submit: the previous result was not collected");
  if (where_ == Where::kCaller) {
    result_ = mpc_.solve(input);
    pending_ = true;
    apply_time_s_ = apply_time_s;
    return;
  }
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
  if (where_ == Where::kCaller) return mpc_.stats();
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
