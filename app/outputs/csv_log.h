// A time-series log: CSV whose header names every channel with its unit
// suffix (_s, _m, _rad, _N ...). Each row goes to the kernel as it is
// written, whole or not at all, so a run that stops early (a signal, a full
// disk) leaves a readable file whose last row is complete; sync() at the end
// puts it on disk.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "app/outputs/output_file.h"

namespace quadsim::app {

// Number of physics steps between two log rows at rate_hz, at least 1.
long log_decimation(double rate_hz, double dt_s);

class CsvLog {
 public:
  // Throws OutputError when the file cannot be created (or is a symbolic link).
  CsvLog(const std::filesystem::path& file, std::vector<std::string> channels);

  // Values in channel order; the count must match. Throws OutputError when
  // the row cannot be written (the file then ends with the row before).
  void write(const std::vector<double>& row);
  // Puts the whole log on disk (fsync), so that the summary written after it
  // never outlives it in a machine crash. Throws OutputError when it cannot.
  void sync() { file_.sync(); }
  const std::vector<std::string>& channels() const { return channels_; }

 private:
  AppendFile file_;
  std::vector<std::string> channels_;
  std::string line_;
};

}  // namespace quadsim::app
