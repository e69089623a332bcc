// Downloading a run record whole or not at all. The chunks are checked as they come (each
// starts where the last ended, every chunk names the same total) and written to a temporary
// file beside the target, which is renamed over the target only when every byte is there:
// an interrupted download never leaves a truncated .h5 that looks like a record.
#pragma once

#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>

#include "kerf/v1/service.pb.h"

namespace kerf::client {

class FileError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// The order and sizes of a chunk stream. add() returns an error message for a chunk out of
// place; end() one for a stream that stopped short of total_bytes (or sent nothing).
class ChunkSequence {
 public:
  std::optional<std::string> add(const kerf::v1::ArtifactChunk& chunk);
  std::optional<std::string> end() const;
  std::int64_t received() const { return received_; }

 private:
  std::int64_t received_ = 0;
  std::optional<std::int64_t> total_;
};

// A file written through a temporary sibling (".NAME.XXXXXX"). Destroyed before commit(), it
// removes the temporary and leaves the target as it was. Throws FileError naming the path.
class AtomicFile {
 public:
  explicit AtomicFile(const std::string& target);
  ~AtomicFile();
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;

  void write(std::string_view bytes);
  // Flushes to disk and renames the temporary to the target.
  void commit();
  const std::string& temp_path() const { return temp_path_; }

 private:
  std::string target_;
  std::string temp_path_;
  int fd_ = -1;
  bool committed_ = false;
};

}  // namespace kerf::client
