#pragma once
/// @file The one way the project cuts a CSV line into cells and joins cells into a line, so
/// that every reader (the data files of lib/world, the states of `ecodrive certify`, the
/// sweep's tables) accepts the same files: CRLF line ends, a UTF-8 byte-order mark before
/// the header (spreadsheet exports), blanks around a cell. Cells are not quoted (every CSV
/// the project reads or writes is numeric or plain names).

#include <stdexcept>
#include <string>
#include <vector>

namespace ecodrive {

/// Removes the '\r' of a CRLF line end, if there is one.
inline void StripCarriageReturn(std::string& line) {
  if (!line.empty() && line.back() == '\r') line.pop_back();
}

/// Removes a leading UTF-8 byte-order mark (EF BB BF): it is no part of the first column's
/// name. Call it on the first line of a file only.
inline void StripByteOrderMark(std::string& line) {
  if (line.rfind("\xEF\xBB\xBF", 0) == 0) line.erase(0, 3);
}

/// True when the line holds nothing but blanks and tabs (a blank line is no row).
inline bool IsBlankLine(const std::string& line) { return line.find_first_not_of(" \t") == std::string::npos; }

/// The comma-separated cells of `line`, each without the blanks and tabs around it; n commas
/// give n + 1 cells (an empty line gives one empty cell).
inline std::vector<std::string> SplitCsvLine(const std::string& line) {
  std::vector<std::string> cells;
  std::string::size_type start = 0;
  for (;;) {
    const auto comma = line.find(',', start);
    std::string cell = line.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
    const auto b = cell.find_first_not_of(" \t");
    const auto e = cell.find_last_not_of(" \t");
    cells.push_back(b == std::string::npos ? std::string() : cell.substr(b, e - b + 1));
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return cells;
}

/// The line of `cells`: joined by commas, ended by '\n' (SplitCsvLine's inverse for cells
/// without surrounding blanks). Cells are not quoted, so a cell holding a comma or a line
/// break would shift every column after it when read back.
/// @throws std::invalid_argument naming the cell (by its 0-based index) that holds one.
inline std::string JoinCsvLine(const std::vector<std::string>& cells) {
  std::string line;
  for (std::size_t i = 0; i < cells.size(); ++i) {
    if (cells[i].find_first_of(",\r\n") != std::string::npos)
      throw std::invalid_argument("CSV cell " + std::to_string(i) + " '" + cells[i] +
                                  "' holds a comma or a line break (cells are not quoted)");
    if (i) line += ',';
    line += cells[i];
  }
  line += '\n';
  return line;
}

}  // namespace ecodrive
