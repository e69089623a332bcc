// Reading a run record that may come from anywhere (a remote worker's upload): every dataset's
// declared extent is checked against what the file can hold before anything is allocated, and
// only the rows asked for are read (HDF5 hyperslab selections). Errors are std::runtime_error
// naming the file and the dataset.
#pragma once

#include <H5Cpp.h>

#include <cstdint>
#include <string>
#include <vector>

namespace kerf::record_io {

// The most one read may allocate: far above what kerf writes (a record's columns, snapshots and
// checkpoint are kilobytes to megabytes), far below what would hurt a server holding many.
inline constexpr std::uint64_t kMaxReadBytes = std::uint64_t{256} << 20;
// The largest chunk a dataset may declare: HDF5 decompresses a whole chunk to read a row of it
// (kerf writes chunks of 1024 rows, 8 KiB).
inline constexpr std::uint64_t kMaxChunkBytes = std::uint64_t{16} << 20;

// The file being read: its path (for messages) and its size on disk.
struct Source {
  std::string path;
  std::uint64_t size = 0;
  explicit Source(std::string p);
};

[[noreturn]] void malformed(const Source& file, const std::string& what);

// The dataset's dimensions, once checked: of rank `rank` (and `columns` wide, when given, for
// rank 2); at most kMaxReadBytes as `element_size`-byte elements; and every element stored in
// the file: a contiguous dataset's bytes within the file's size, a chunked one's rows within the
// chunks written (of at most kMaxChunkBytes each). `name` names it in messages.
std::vector<hsize_t> checked_dims(const Source& file, const H5::DataSet& dataset, const std::string& name, int rank,
                                  std::size_t element_size, hsize_t columns = 0);

// A whole dataset, checked by checked_dims first.
template <class T>
std::vector<T> read_whole(const Source& file, const H5::DataSet& dataset, const std::string& name,
                          const H5::DataType& type, int rank, hsize_t columns = 0) {
  hsize_t elements = 1;
  for (const hsize_t d : checked_dims(file, dataset, name, rank, sizeof(T), columns)) elements *= d;
  std::vector<T> out(static_cast<std::size_t>(elements));
  if (!out.empty()) dataset.read(out.data(), type);
  return out;
}

// Rows of a 1D dataset: `count` rows from `start`, `stride` apart, and, when `last` is given,
// that row too (after them). The caller has checked the rows against checked_dims.
struct RowPick {
  hsize_t start = 0, stride = 1, count = 0;
  bool with_last = false;
  hsize_t last = 0;
  std::size_t size() const { return static_cast<std::size_t>(count) + (with_last ? 1 : 0); }
};

template <class T>
std::vector<T> read_rows(const H5::DataSet& dataset, const H5::DataType& type, const RowPick& pick) {
  std::vector<T> out(pick.size());
  if (out.empty()) return out;
  H5::DataSpace file_space = dataset.getSpace();
  file_space.selectNone();
  if (pick.count > 0) {
    const hsize_t block = 1;
    file_space.selectHyperslab(H5S_SELECT_OR, &pick.count, &pick.start, &pick.stride, &block);
  }
  if (pick.with_last) {
    const hsize_t one = 1;
    file_space.selectHyperslab(H5S_SELECT_OR, &one, &pick.last);
  }
  const hsize_t rows = out.size();
  const H5::DataSpace memory_space(1, &rows);
  dataset.read(out.data(), type, memory_space, file_space);
  return out;
}

// A scalar attribute (one element of a numeric type), checked before it is read into `out`.
void read_scalar_attribute(const Source& file, const H5::H5Object& owner, const std::string& owner_name,
                           const std::string& name, const H5::DataType& type, void* out);

}  // namespace kerf::record_io
