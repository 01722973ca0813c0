#include "app/csv_log.h"

#include <cassert>
#include <cstdio>

namespace quadsim::app {

CsvLog::CsvLog(const std::filesystem::path& file, std::vector<std::string> channels)
    : file_(file), channels_(std::move(channels)) {
  std::string header;
  for (const auto& c : channels_) header += (header.empty() ? "" : ",") + c;
  file_.append(header + "\n");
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
  file_.append(line_);
}

}  // namespace quadsim::app
