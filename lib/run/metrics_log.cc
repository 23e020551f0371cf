#include "lib/run/metrics_log.h"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <stdexcept>

#include "lib/core/csv_line.h"
#include "lib/core/number_format.h"
#include "lib/run/atomic_file.h"

namespace ecodrive {

MetricsLog::MetricsLog(std::filesystem::path path, std::vector<std::string> columns)
    : path_(std::move(path)), columns_(std::move(columns)) {}

std::string MetricsLog::Header() const { return JoinCsvLine(columns_); }

void MetricsLog::Start() {
  text_ = Header();
  rows_ = 0;
  WriteFileAtomically(path_, text_);
}

void MetricsLog::Restore(const std::string& text) {
  const std::string header = Header();
  if (text.compare(0, header.size(), header) != 0) {
    throw std::runtime_error("metrics in the checkpoint have different columns than this build writes");
  }
  text_ = text;
  rows_ = 0;
  for (std::size_t i = header.size(); i < text_.size(); ++i) rows_ += text_[i] == '\n';
  WriteFileAtomically(path_, text_);
}

void MetricsLog::Append(const std::vector<double>& values) {
  if (values.size() != columns_.size()) {
    throw std::invalid_argument("MetricsLog::Append: " + std::to_string(values.size()) + " values for " +
                                std::to_string(columns_.size()) + " columns");
  }
  std::vector<std::string> cells;
  cells.reserve(values.size());
  for (double v : values) cells.push_back(FormatNumber(v, kLogNumber));
  const std::string row = JoinCsvLine(cells);
  text_ += row;
  ++rows_;
  std::ofstream out(path_, std::ios::app | std::ios::binary);
  out << row;
  if (!out) throw std::runtime_error("cannot append to '" + path_.string() + "'");
}

}  // namespace ecodrive
