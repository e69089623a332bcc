#include "artifact_file.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <vector>

#include "number_format.h"

namespace kerf::client {

namespace {

[[noreturn]] void fail(std::string_view what, const std::string& path) {
  std::string message(what);
  message.append(" '").append(path).append("': ").append(std::strerror(errno));
  throw FileError(message);
}

}  // namespace

std::optional<std::string> ChunkSequence::add(const kerf::v1::ArtifactChunk& chunk) {
  if (chunk.offset() != received_) {
    std::string message = "chunk at offset ";
    message.append(shortest(chunk.offset()))
        .append(" where ")
        .append(shortest(received_))
        .append(" was expected");
    return message;
  }
  if (total_ && chunk.total_bytes() != *total_) {
    std::string message = "total_bytes changed from ";
    message.append(shortest(*total_)).append(" to ").append(shortest(chunk.total_bytes()));
    return message;
  }
  total_ = chunk.total_bytes();
  received_ += static_cast<std::int64_t>(chunk.data().size());
  if (received_ > *total_) {
    std::string message = "received ";
    message.append(shortest(received_)).append(" bytes, more than total_bytes ").append(shortest(*total_));
    return message;
  }
  return std::nullopt;
}

std::optional<std::string> ChunkSequence::end() const {
  if (!total_) return std::string("the server sent no data");
  if (received_ != *total_) {
    std::string message = "the stream ended after ";
    message.append(shortest(received_)).append(" of ").append(shortest(*total_)).append(" bytes");
    return message;
  }
  return std::nullopt;
}

AtomicFile::AtomicFile(const std::string& target) : target_(target) {
  const size_t slash = target.rfind('/');
  const std::string dir = slash == std::string::npos ? std::string() : target.substr(0, slash + 1);
  const std::string name = slash == std::string::npos ? target : target.substr(slash + 1);
  std::string pattern = dir;
  pattern.append(".").append(name).append(".XXXXXX");
  std::vector<char> buffer(pattern.begin(), pattern.end());
  buffer.push_back('\0');
  fd_ = ::mkstemp(buffer.data());
  if (fd_ < 0) fail("cannot create a temporary file beside", target);
  temp_path_ = buffer.data();
  // mkstemp makes the file 0600; the record should get the usual permissions.
  const mode_t mask = ::umask(0);
  ::umask(mask);
  ::fchmod(fd_, 0666 & ~mask);
}

AtomicFile::~AtomicFile() {
  if (fd_ >= 0) ::close(fd_);
  if (!committed_) ::unlink(temp_path_.c_str());
}

void AtomicFile::write(std::string_view bytes) {
  while (!bytes.empty()) {
    const ssize_t n = ::write(fd_, bytes.data(), bytes.size());
    if (n < 0) {
      if (errno == EINTR) continue;
      fail("cannot write", temp_path_);
    }
    bytes.remove_prefix(static_cast<size_t>(n));
  }
}

void AtomicFile::commit() {
  if (::fsync(fd_) != 0) fail("cannot flush", temp_path_);
  const int fd = fd_;
  fd_ = -1;
  if (::close(fd) != 0) fail("cannot close", temp_path_);
  if (::rename(temp_path_.c_str(), target_.c_str()) != 0) fail("cannot rename to", target_);
  committed_ = true;
}

}  // namespace kerf::client
