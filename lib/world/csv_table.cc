#include "lib/world/csv_table.h"

#include <cmath>
#include <optional>
#include <fstream>
#include <sstream>

#include "lib/core/csv_line.h"
#include "lib/core/number_text.h"

namespace ecodrive {
std::string CsvTable::Where(std::size_t r, std::size_t c) const {
  std::ostringstream s;
  s << file << ":" << lines[r] << ":" << column_numbers[c] << " (" << columns[c] << "): ";
  return s.str();
}

CsvTable ReadNumericCsv(const std::string& path, const std::vector<std::string>& columns) {
  std::ifstream in(path);
  if (!in) throw DataError(path + ": cannot open file");
  CsvTable table;
  table.file = path;
  table.columns = columns;
  std::string line;
  int line_no = 0;
  std::vector<std::string> header;
  while (std::getline(in, line)) {
    ++line_no;
    StripCarriageReturn(line);
    if (line_no == 1) StripByteOrderMark(line);
    if (IsBlankLine(line)) continue;
    header = SplitCsvLine(line);
    break;
  }
  if (header.empty()) throw DataError(path + ": empty file, expected a header row");
  for (const auto& name : columns) {
    int found = 0;
    for (std::size_t i = 0; i < header.size(); ++i) {
      if (header[i] != name) continue;
      if (found != 0) {
        std::ostringstream m;
        m << path << ":" << line_no << ": column '" << name << "' appears twice (columns " << found << " and "
          << i + 1 << ")";
        throw DataError(m.str());
      }
      found = static_cast<int>(i) + 1;
    }
    if (found == 0) {
      std::ostringstream m;
      m << path << ":" << line_no << ": expected a column named '" << name << "' in the header '"
        << line << "'";
      throw DataError(m.str());
    }
    table.column_numbers.push_back(found);
  }
  while (std::getline(in, line)) {
    ++line_no;
    StripCarriageReturn(line);
    if (IsBlankLine(line)) continue;
    const auto fields = SplitCsvLine(line);
    if (fields.size() != header.size()) {
      std::ostringstream m;
      m << path << ":" << line_no << ":" << (fields.size() < header.size() ? fields.size() + 1 : header.size() + 1)
        << ": expected " << header.size() << " comma-separated fields, got " << fields.size();
      throw DataError(m.str());
    }
    std::vector<double> row(columns.size());
    for (std::size_t c = 0; c < columns.size(); ++c) {
      const std::string& f = fields[static_cast<std::size_t>(table.column_numbers[c] - 1)];
      // Decimal only (no hex); a denormal is a number, an overflow is not finite.
      const std::optional<double> value = number_text::ParseReal(f);
      if (!value || !std::isfinite(*value)) {
        std::ostringstream m;
        m << path << ":" << line_no << ":" << table.column_numbers[c] << " (" << columns[c]
          << "): expected a finite number, got '" << f << "'";
        throw DataError(m.str());
      }
      row[c] = *value;
    }
    table.rows.push_back(std::move(row));
    table.lines.push_back(line_no);
  }
  if (table.rows.empty()) throw DataError(path + ": no data rows after the header");
  return table;
}

}  // namespace ecodrive
