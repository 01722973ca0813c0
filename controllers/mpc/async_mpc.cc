#include "controllers/mpc/async_mpc.h"

#include <stdexcept>

namespace quadsim::mpc {

AsyncMpc::AsyncMpc(const MpcParams& params) : mpc_(params), worker_([this] { run(); }) {}

AsyncMpc::~AsyncMpc() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
  }
  cv_.notify_all();
  worker_.join();
}

void AsyncMpc::submit(const MpcInput& input, double apply_time_s) {
  if (pending_) throw std::logic_error("AsyncMpc::submit: the previous result was not collected");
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
  std::unique_lock<std::mutex> lock(mutex_);
  cv_.wait(lock, [this] { return result_.has_value(); });
  MpcResult r = std::move(*result_);
  result_.reset();
  pending_ = false;
  return r;
}

MpcStats AsyncMpc::stats() {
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
