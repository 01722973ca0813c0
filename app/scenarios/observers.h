// Observers every scenario uses: the CSV log at the log rate, the progress
// line and the video (app/plant/simulate.h calls them once per step).
#pragma once

#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "app/outputs/csv_log.h"
#include "app/render/recorder.h"
#include "app/run/run_common.h"
#include "app/plant/simulate.h"

namespace quadsim::app {

// One CSV row every `every` steps; `append` adds a step's values in channel
// order.
template <class StepT>
class LogObserver final : public Observer<StepT> {
 public:
  using Append = std::function<void(const StepT&, std::vector<double>&)>;
  using Latch = std::function<void(const StepT&)>;
  // latch (optional) sees every step, logged or not, before append: events of
  // one step (a contact, an MPC solve) that fall between logged rows reach the
  // next row through it.
  LogObserver(const std::filesystem::path& file, std::vector<std::string> channels, long every, Append append,
              Latch latch = {})
      : log_(file, std::move(channels)), every_(every), append_(std::move(append)), latch_(std::move(latch)) {
    row_.reserve(log_.channels().size());
  }
  // Throws OutputError when a row cannot be written: the run stops at once.
  std::optional<Stop> on_step(const StepT& step) override {
    if (latch_) latch_(step);
    if (step.index % every_ == 0) {
      row_.clear();
      append_(step, row_);
      log_.write(row_);
    }
    return std::nullopt;
  }
  // After the last row, before the summary: the log on disk (CsvLog::sync).
  void sync() { log_.sync(); }

 private:
  CsvLog log_;
  long every_;
  Append append_;
  Latch latch_;
  std::vector<double> row_;
};

template <class StepT>
class ProgressObserver final : public Observer<StepT> {
 public:
  explicit ProgressObserver(Progress& progress) : progress_(progress) {}
  std::optional<Stop> on_step(const StepT& step) override {
    progress_.update(step.truth.time_s);
    return std::nullopt;
  }

 private:
  Progress& progress_;
};

// Renders the quadruped at the video rate; `overlay` adds what the controller knows.
template <class StepT>
class VideoObserver final : public Observer<StepT> {
 public:
  using Overlay = std::function<render::OverlayInfo(const StepT&)>;
  VideoObserver(render::Recorder& recorder, const sim::Quadruped& quadruped, Overlay overlay)
      : recorder_(recorder), quadruped_(quadruped), overlay_(std::move(overlay)) {}
  std::optional<Stop> on_step(const StepT& step) override {
    const double t = step.truth.time_s;
    if (recorder_.due(t)) recorder_.on_step(t, quadruped_, overlay_(step));
    return std::nullopt;
  }

 private:
  render::Recorder& recorder_;
  const sim::Quadruped& quadruped_;
  Overlay overlay_;
};

}  // namespace quadsim::app
