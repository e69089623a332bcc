#include "io/bounded_read.h"

#include <filesystem>
#include <stdexcept>
#include <system_error>

namespace kerf::record_io {

namespace {

std::string bytes_text(std::uint64_t bytes) { return std::to_string(bytes) + " bytes"; }

std::string dims_text(const std::vector<hsize_t>& dims) {
  std::string s;
  for (const hsize_t d : dims) s += (s.empty() ? "[" : ", ") + std::to_string(d);
  return s + "]";
}

// A property list closed when it goes out of scope.
struct PropertyList {
  hid_t id;
  ~PropertyList() {
    if (id >= 0) H5Pclose(id);
  }
};

}  // namespace

Source::Source(std::string p) : path(std::move(p)) {
  std::error_code error;
  const std::uintmax_t s = std::filesystem::file_size(path, error);
  size = error ? 0 : static_cast<std::uint64_t>(s);
}

void malformed(const Source& file, const std::string& what) {
  throw std::runtime_error("run record '" + file.path + "': " + what);
}

std::vector<hsize_t> checked_dims(const Source& file, const H5::DataSet& dataset, const std::string& name, int rank,
                                  std::size_t element_size, hsize_t columns) {
  const H5::DataSpace space = dataset.getSpace();
  const int found = space.getSimpleExtentNdims();
  if (found != rank) {
    malformed(file, name + " has " + std::to_string(found) + " dimensions; a record's has " + std::to_string(rank));
  }
  std::vector<hsize_t> dims(static_cast<std::size_t>(rank));
  if (rank > 0) space.getSimpleExtentDims(dims.data());
  if (columns > 0 && rank == 2 && dims[1] != columns) {
    malformed(file, name + " is " + dims_text(dims) + "; a record's is [n, " + std::to_string(columns) + "]");
  }
  // The bytes it would take in memory, without overflow: each factor is checked first.
  std::uint64_t bytes = element_size;
  for (const hsize_t d : dims) {
    if (d != 0 && bytes > kMaxReadBytes / d) {
      malformed(file, name + " declares " + dims_text(dims) + " elements, more than the " + bytes_text(kMaxReadBytes) +
                          " a read may take");
    }
    bytes *= d;
  }
  if (bytes > kMaxReadBytes) {
    malformed(file, name + " declares " + dims_text(dims) + " elements (" + bytes_text(bytes) + "), more than the " +
                        bytes_text(kMaxReadBytes) + " a read may take");
  }
  const hsize_t elements = bytes / element_size;
  if (elements == 0) return dims;

  // Whether the file holds every element it declares.
  const std::uint64_t stored = dataset.getStorageSize();
  if (stored > file.size) {
    malformed(file, name + " claims " + bytes_text(stored) + " of storage; the file has " + bytes_text(file.size));
  }
  const PropertyList properties{H5Dget_create_plist(dataset.getId())};
  if (properties.id < 0) malformed(file, name + ": its creation properties cannot be read");
  const H5D_layout_t layout = H5Pget_layout(properties.id);
  if (layout == H5D_CHUNKED) {
    std::vector<hsize_t> chunk(static_cast<std::size_t>(rank));
    if (H5Pget_chunk(properties.id, rank, chunk.data()) != rank) malformed(file, name + ": its chunks cannot be read");
    std::uint64_t chunk_bytes = dataset.getDataType().getSize();
    std::uint64_t chunks_needed = 1;
    for (int k = 0; k < rank; ++k) {
      if (chunk[k] == 0 || chunk_bytes > kMaxChunkBytes / chunk[k]) {
        malformed(file, name + " has chunks of " + dims_text(chunk) + " elements, beyond the " +
                            bytes_text(kMaxChunkBytes) + " a chunk may have");
      }
      chunk_bytes *= chunk[k];
      chunks_needed *= (dims[k] + chunk[k] - 1) / chunk[k];  // <= elements: no overflow
    }
    hsize_t written = 0;
    if (H5Dget_num_chunks(dataset.getId(), space.getId(), &written) < 0) malformed(file, name + ": its chunks cannot be counted");
    if (written < chunks_needed) {
      malformed(file, name + " declares " + dims_text(dims) + " elements in " + std::to_string(chunks_needed) +
                          " chunks; the file holds " + std::to_string(written) + " of them (" + bytes_text(stored) + ")");
    }
  } else {
    // Contiguous or compact: the elements as stored, byte for byte.
    const std::uint64_t needed = elements * dataset.getDataType().getSize();
    if (stored < needed) {
      malformed(file, name + " declares " + dims_text(dims) + " elements (" + bytes_text(needed) + "); the file holds " +
                          bytes_text(stored) + " of them");
    }
  }
  return dims;
}

void read_scalar_attribute(const Source& file, const H5::H5Object& owner, const std::string& owner_name,
                           const std::string& name, const H5::DataType& type, void* out) {
  const H5::Attribute attribute = owner.openAttribute(name);
  const hssize_t points = attribute.getSpace().getSimpleExtentNpoints();
  if (points != 1) {
    malformed(file, owner_name + " attribute " + name + " holds " + std::to_string(points) + " values; a record's holds one");
  }
  const H5T_class_t found = attribute.getTypeClass();
  if (found != H5T_INTEGER && found != H5T_FLOAT) malformed(file, owner_name + " attribute " + name + " is not a number");
  attribute.read(type, out);
}

}  // namespace kerf::record_io
