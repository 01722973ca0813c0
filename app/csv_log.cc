#include "app/csv_log.h"

#include <cassert>
#include <stdexcept>

namespace quadsim::app {

CsvLog::CsvLog(const std::filesystem::path& file, std::vector<std::string> channels) : channels_(std::move(channels)) {
  file_ = std::fopen(file.c_str(), "w");
  if (!file_) throw std::runtime_error(file.string() + ": cannot create the log file");
  std::string header;
  for (const auto& c : channels_) header += (header.empty() ? "" : ",") + c;
  std::fprintf(file_, "%s\n", header.c_str());
}

CsvLog::~CsvLog() {
  if (file_) std::fclose(file_);
}

void CsvLog::write(const std::vector<double>& row) {
  assert(row.size() == channels_.size());
  line_.clear();
  char buf[32];
  for (std::size_t i = 0; i < row.size(); ++i) {
    // 12 significant digits: far below any physical resolution, and deterministic.
    std::snprintf(buf, sizeof buf, i == 0 ? "%.12g" : ",%.12g", row[i]);
    line_ += buf;
  }
  line_ += '\n';
  std::fputs(line_.c_str(), file_);
  std::fflush(file_);
}

}  // namespace quadsim::app
