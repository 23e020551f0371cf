#pragma once
/// @file `metrics.csv`: one row per finished episode, appended as training goes.
///
/// Resume safety: the log keeps its whole text in memory and the trainer stores that text
/// in every checkpoint. Resuming rewrites the file (atomically) with the checkpoint's text,
/// which drops any rows written after the checkpoint, so no row is ever duplicated or lost
/// however the previous process died.

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace ecodrive {

class MetricsLog {
 public:
  /// @param path    the CSV file
  /// @param columns header names, in row order
  MetricsLog(std::filesystem::path path, std::vector<std::string> columns);

  /// A fresh log: the file holds only the header.
  void Start();
  /// Continues from `text` (header + rows, as returned by text()); throws
  /// std::runtime_error if its header differs from this log's columns.
  void Restore(const std::string& text);
  /// Appends one row (values.size() == columns().size(); throws otherwise). Numbers are
  /// written with 12 significant digits; integers (e.g. counts) print without a decimal point.
  void Append(const std::vector<double>& values);

  const std::string& text() const { return text_; }
  std::int64_t rows() const { return rows_; }
  const std::vector<std::string>& columns() const { return columns_; }

 private:
  std::string Header() const;

  std::filesystem::path path_;
  std::vector<std::string> columns_;
  std::string text_;
  std::int64_t rows_ = 0;
};

}  // namespace ecodrive
