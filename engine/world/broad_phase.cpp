#include "world/broad_phase.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace kerf {

namespace {

bool boxes_overlap(const BroadBox& a, const BroadBox& b, const PeriodicWindow& window) {
  const double dx = window.periodic() ? window.minimum_image(b.cx - a.cx) : b.cx - a.cx;
  return std::abs(dx) <= a.hx + b.hx && std::abs(b.cy - a.cy) <= a.hy + b.hy;
}

}  // namespace

std::vector<std::pair<int, int>> find_candidate_pairs(std::span<const BroadBox> boxes,
                                                      std::span<const char> movable,
                                                      const PeriodicWindow& window) {
  const int n = static_cast<int>(boxes.size());
  std::vector<std::pair<int, int>> pairs;
  if (n < 2) return pairs;

  // Cell size: the median box size times two keeps cells small enough to prune and every
  // box below it counts as small; the rest are "large" and tested against everyone.
  std::vector<double> extents(n);
  for (int i = 0; i < n; ++i) extents[i] = 2.0 * std::max(boxes[i].hx, boxes[i].hy);
  std::vector<double> sorted = extents;
  std::nth_element(sorted.begin(), sorted.begin() + n / 2, sorted.end());
  const double median = sorted[n / 2];
  double cell = 0.0;
  std::vector<int> small, large;
  for (int i = 0; i < n; ++i) {
    if (extents[i] <= 2.0 * median) {
      small.push_back(i);
      cell = std::max(cell, extents[i]);
    } else {
      large.push_back(i);
    }
  }
  cell = std::max(cell, 1e-300);

  auto consider = [&](int i, int j) {
    if (!movable[i] && !movable[j]) return;
    if (boxes_overlap(boxes[i], boxes[j], window)) pairs.emplace_back(std::min(i, j), std::max(i, j));
  };

  // Grid over the small bodies.
  double ylo = INFINITY, yhi = -INFINITY, xlo = INFINITY, xhi = -INFINITY;
  for (int i : small) {
    ylo = std::min(ylo, boxes[i].cy);
    yhi = std::max(yhi, boxes[i].cy);
    xlo = std::min(xlo, boxes[i].cx);
    xhi = std::max(xhi, boxes[i].cx);
  }
  if (!small.empty()) {
    if (window.periodic()) xlo = window.x_lo;
    // The grid's cells along x and y, in doubles: a span may be far beyond an int's cells.
    const auto cells_x = [&](double size) {
      return window.periodic() ? std::max(1.0, std::floor(window.length / size)) : std::floor((xhi - xlo) / size) + 1.0;
    };
    const auto cells_y = [&](double size) { return std::floor((yhi - ylo) / size) + 1.0; };
    // At most this many cells: bodies far apart (one flung far away, or placed there by a
    // checkpoint) make a coarser grid, not a giant one. Larger cells find the same pairs.
    const double max_cells = 4.0 * static_cast<double>(small.size()) + 4096.0;
    while (!(cells_x(cell) * cells_y(cell) <= max_cells) && cell < std::numeric_limits<double>::max() / 4.0) {
      cell *= 2.0;
    }
    const bool fits = cells_x(cell) * cells_y(cell) <= max_cells;  // else one cell holds them all
    const int ncx = fits ? static_cast<int>(cells_x(cell)) : 1;
    const int ncy = fits ? static_cast<int>(cells_y(cell)) : 1;
    const double cell_x = window.periodic() ? window.length / ncx : cell;
    // A cell index from a coordinate, clamped before the conversion (so never out of an int).
    const auto index = [](double at, int cells) {
      const double f = std::floor(at);
      return !(f > 0.0) ? 0 : f >= cells - 1 ? cells - 1 : static_cast<int>(f);
    };
    auto cell_of = [&](int i, int& cx, int& cy) {
      const double x = window.periodic() ? window.wrap(boxes[i].cx) : boxes[i].cx;
      cx = index((x - xlo) / cell_x, ncx);
      cy = index((boxes[i].cy - ylo) / cell, ncy);
    };
    // Counting sort of the small bodies by cell.
    std::vector<int> start(static_cast<size_t>(ncx) * ncy + 1, 0);
    std::vector<int> cell_index(small.size());
    for (size_t k = 0; k < small.size(); ++k) {
      int cx, cy;
      cell_of(small[k], cx, cy);
      cell_index[k] = cy * ncx + cx;
      ++start[cell_index[k] + 1];
    }
    for (size_t c = 1; c < start.size(); ++c) start[c] += start[c - 1];
    std::vector<int> members(small.size());
    {
      std::vector<int> fill(start.begin(), start.end() - 1);
      for (size_t k = 0; k < small.size(); ++k) members[fill[cell_index[k]]++] = small[k];
    }
    // Neighbour offsets in x: wrapping must not visit a cell twice when there are few.
    std::vector<int> dxs;
    if (window.periodic()) {
      dxs = ncx >= 3 ? std::vector<int>{-1, 0, 1} : ncx == 2 ? std::vector<int>{0, 1} : std::vector<int>{0};
    } else {
      dxs = {-1, 0, 1};
    }
    for (int cy = 0; cy < ncy; ++cy) {
      for (int cx = 0; cx < ncx; ++cx) {
        const int here = cy * ncx + cx;
        for (int dy = -1; dy <= 1; ++dy) {
          const int ny = cy + dy;
          if (ny < 0 || ny >= ncy) continue;
          for (int dx : dxs) {
            int nx = cx + dx;
            if (window.periodic()) {
              nx = (nx + ncx) % ncx;
            } else if (nx < 0 || nx >= ncx) {
              continue;
            }
            const int there = ny * ncx + nx;
            if (there < here) continue;  // each pair of cells once
            for (int a = start[here]; a < start[here + 1]; ++a) {
              const int b0 = there == here ? a + 1 : start[there];
              for (int b = b0; b < start[there + 1]; ++b) consider(members[a], members[b]);
            }
          }
        }
      }
    }
  }
  // Large bodies against everyone (and each other once).
  for (size_t k = 0; k < large.size(); ++k) {
    const int i = large[k];
    for (int j = 0; j < n; ++j) {
      if (j == i) continue;
      const bool j_large = extents[j] > 2.0 * median;
      if (j_large && j < i) continue;  // large-large pairs once
      consider(i, j);
    }
  }
  std::sort(pairs.begin(), pairs.end());
  pairs.erase(std::unique(pairs.begin(), pairs.end()), pairs.end());
  return pairs;
}

}  // namespace kerf
