// The stream of one DownloadArtifact: a file sent in chunks, one read ahead of nothing (each
// chunk is read when the previous write is done), so a large run record costs one chunk of
// memory however slow the client.
#pragma once

#include <grpcpp/grpcpp.h>

#include <cstdint>
#include <fstream>
#include <string>

#include "kerf/v1/service.pb.h"

namespace kerf::server {

class DownloadReactor final : public grpc::ServerWriteReactor<kerf::v1::ArtifactChunk> {
 public:
  static constexpr std::size_t kChunkBytes = 1 << 20;

  explicit DownloadReactor(const std::string& path);
  void OnWriteDone(bool ok) override;
  void OnDone() override { delete this; }

 private:
  void send_next();

  std::string path_;
  std::ifstream file_;
  std::int64_t total_ = 0;
  std::int64_t offset_ = 0;
  kerf::v1::ArtifactChunk chunk_;
};

}  // namespace kerf::server
