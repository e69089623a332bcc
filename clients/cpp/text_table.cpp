#include "text_table.h"

#include <algorithm>

namespace kerf::client {

namespace {

void append_line(std::string& out, const std::vector<TableColumn>& columns,
                 const std::vector<size_t>& widths, const std::vector<std::string>& cells) {
  std::string line;
  for (size_t k = 0; k < columns.size(); ++k) {
    const std::string empty;
    const std::string& cell = k < cells.size() ? cells[k] : empty;
    if (k > 0) line.append("  ");
    const size_t pad = widths[k] - std::min(widths[k], cell.size());
    if (columns[k].right_aligned) line.append(pad, ' ');
    line.append(cell);
    if (!columns[k].right_aligned) line.append(pad, ' ');
  }
  line.erase(line.find_last_not_of(' ') + 1);
  out.append(line).push_back('\n');
}

}  // namespace

std::string format_table(const std::vector<TableColumn>& columns,
                         const std::vector<std::vector<std::string>>& rows) {
  std::vector<size_t> widths(columns.size());
  for (size_t k = 0; k < columns.size(); ++k) {
    widths[k] = columns[k].title.size();
    for (const auto& row : rows) {
      if (k < row.size()) widths[k] = std::max(widths[k], row[k].size());
    }
  }
  std::vector<std::string> titles;
  for (const TableColumn& column : columns) titles.push_back(column.title);
  std::string out;
  append_line(out, columns, widths, titles);
  for (const auto& row : rows) append_line(out, columns, widths, row);
  return out;
}

}  // namespace kerf::client
