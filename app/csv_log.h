// A time-series log: CSV whose header names every channel with its unit
// suffix (_s, _m, _rad, _N ...). Rows are flushed as they are written, so a
// run that stops early leaves a readable file.
#pragma once

#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

namespace quadsim::app {

class CsvLog {
 public:
  // Throws std::runtime_error when the file cannot be created.
  CsvLog(const std::filesystem::path& file, std::vector<std::string> channels);
  ~CsvLog();
  CsvLog(const CsvLog&) = delete;
  CsvLog& operator=(const CsvLog&) = delete;

  // Values in channel order; the count must match.
  void write(const std::vector<double>& row);
  const std::vector<std::string>& channels() const { return channels_; }

 private:
  std::FILE* file_ = nullptr;
  std::vector<std::string> channels_;
  std::string line_;
};

}  // namespace quadsim::app
