#include "kerf/run/checkpoint_file.h"

#include <unistd.h>

#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <stdexcept>
#include <vector>

#include "kerf/io/durable_file.h"
#include "util/fnv1a.h"

namespace kerf {

namespace {

constexpr char kMagic[8] = {'K', 'E', 'R', 'F', 'C', 'K', 'P', '1'};

// FNV-1a over the file's body: a torn or foreign file is refused, not half-read.
std::uint64_t fnv1a(const std::uint8_t* data, std::size_t size) { return Fnv1a().bytes(data, size).digest(); }

void put_u64(std::vector<std::uint8_t>& out, std::uint64_t x) {
  const std::size_t at = out.size();
  out.resize(at + sizeof x);
  std::memcpy(out.data() + at, &x, sizeof x);
}

void put_bytes(std::vector<std::uint8_t>& out, const void* data, std::size_t size) {
  put_u64(out, size);
  const std::size_t at = out.size();
  out.resize(at + size);
  if (size) std::memcpy(out.data() + at, data, size);
}

// Reads the next length-prefixed field; false when the buffer is too short.
bool take(std::span<const std::uint8_t>& in, std::uint64_t& x) {
  if (in.size() < sizeof x) return false;
  std::memcpy(&x, in.data(), sizeof x);
  in = in.subspan(sizeof x);
  return true;
}

bool take_bytes(std::span<const std::uint8_t>& in, std::span<const std::uint8_t>& out) {
  std::uint64_t size = 0;
  if (!take(in, size) || in.size() < size) return false;
  out = in.subspan(0, size);
  in = in.subspan(size);
  return true;
}

}  // namespace

std::string checkpoint_file_path(const std::string& record_path) { return record_path + ".checkpoint"; }

void write_checkpoint_file(const std::string& record_path, std::string_view scene_json,
                           std::span<const std::uint8_t> bytes, double t) {
  std::vector<std::uint8_t> body(kMagic, kMagic + sizeof kMagic);
  std::uint64_t t_bits = 0;
  std::memcpy(&t_bits, &t, sizeof t);
  put_u64(body, t_bits);
  put_bytes(body, scene_json.data(), scene_json.size());
  put_bytes(body, bytes.data(), bytes.size());
  put_u64(body, fnv1a(body.data(), body.size()));

  const std::string path = checkpoint_file_path(record_path);
  const std::string temporary = path + ".tmp";
  std::FILE* f = std::fopen(temporary.c_str(), "wb");
  bool ok = f != nullptr && std::fwrite(body.data(), 1, body.size(), f) == body.size();
  ok = f != nullptr && std::fflush(f) == 0 && ok && ::fsync(::fileno(f)) == 0;
  if (f != nullptr) ok = std::fclose(f) == 0 && ok;
  if (!ok || std::rename(temporary.c_str(), path.c_str()) != 0) {
    std::remove(temporary.c_str());
    throw std::runtime_error(path + ": the checkpoint cannot be written: " + std::strerror(errno));
  }
  // The rename is an entry of the directory: synced too, or a power loss could bring back the
  // previous checkpoint's name (or none) with the new one's bytes lost.
  sync_directory_of(path);
}

RecordedCheckpoint read_latest_checkpoint(const std::string& record_path) {
  const std::string path = checkpoint_file_path(record_path);
  std::ifstream file(path, std::ios::binary);
  if (file) {
    const std::vector<std::uint8_t> data((std::istreambuf_iterator<char>(file)), std::istreambuf_iterator<char>());
    std::span<const std::uint8_t> in(data);
    std::uint64_t t_bits = 0, checksum = 0;
    std::span<const std::uint8_t> scene, bytes;
    const bool whole = in.size() > sizeof kMagic + sizeof checksum &&
                       std::memcmp(in.data(), kMagic, sizeof kMagic) == 0;
    if (whole) {
      std::memcpy(&checksum, data.data() + data.size() - sizeof checksum, sizeof checksum);
      in = in.subspan(sizeof kMagic, in.size() - sizeof kMagic - sizeof checksum);
      if (fnv1a(data.data(), data.size() - sizeof checksum) == checksum && take(in, t_bits) &&
          take_bytes(in, scene) && take_bytes(in, bytes) && in.empty()) {
        RecordedCheckpoint out;
        out.scene.assign(scene.begin(), scene.end());
        out.bytes.assign(bytes.begin(), bytes.end());
        std::memcpy(&out.t, &t_bits, sizeof out.t);
        return out;
      }
    }
    // A foreign or damaged side file: the record may still have its own.
  }
  return read_recorded_checkpoint(record_path);
}

}  // namespace kerf
