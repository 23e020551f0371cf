#pragma once
/// @file A strict reader of numeric CSV files with a header row.

#include <stdexcept>
#include <string>
#include <vector>

namespace ecodrive {

/// A malformed data file: the message names the file, line, column and what was expected.
class DataError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// The numeric columns of a CSV file that were asked for, row by row.
struct CsvTable {
  std::string file;
  std::vector<std::string> columns;          ///< the requested names, in request order
  std::vector<int> column_numbers;           ///< their 1-based positions in the file
  std::vector<std::vector<double>> rows;     ///< rows[r][c] for requested column c
  std::vector<int> lines;                    ///< 1-based line of each row

  /// "file:line:column (name): " for row r, requested column c — prefix of errors.
  std::string Where(std::size_t r, std::size_t c) const;
};

/// Reads `path`: the header must contain every name in `columns` once (other columns are
/// ignored); every data row must have as many fields as the header and a finite decimal
/// number in each requested column. Blank lines are skipped, CRLF and a UTF-8 byte-order
/// mark accepted. Throws DataError.
CsvTable ReadNumericCsv(const std::string& path, const std::vector<std::string>& columns);

}  // namespace ecodrive
