// A plain text table for people: columns padded to their widest cell, two spaces apart,
// numbers right-aligned so that their magnitudes line up.
#pragma once

#include <string>
#include <vector>

namespace kerf::client {

struct TableColumn {
  std::string title;
  bool right_aligned = false;
};

// One line per row after the header line, each ending in '\n'; no trailing spaces. Rows
// shorter than the header are padded with empty cells.
std::string format_table(const std::vector<TableColumn>& columns,
                         const std::vector<std::vector<std::string>>& rows);

}  // namespace kerf::client
