#include "service/download_reactor.h"

#include <filesystem>

namespace kerf::server {

DownloadReactor::DownloadReactor(const std::string& path) : path_(path), file_(path, std::ios::binary) {
  std::error_code error;
  total_ = static_cast<std::int64_t>(std::filesystem::file_size(path, error));
  if (!file_ || error) {
    Finish(grpc::Status(grpc::StatusCode::NOT_FOUND, "the run record '" + path + "' cannot be read"));
    return;
  }
  send_next();
}

void DownloadReactor::send_next() {
  std::string* data = chunk_.mutable_data();
  data->resize(kChunkBytes);
  file_.read(data->data(), static_cast<std::streamsize>(kChunkBytes));
  const std::streamsize got = file_.gcount();
  data->resize(static_cast<std::size_t>(got));
  if (got == 0) {
    if (offset_ != total_) {
      Finish(grpc::Status(grpc::StatusCode::DATA_LOSS, "the run record '" + path_ + "' changed while it was sent"));
    } else {
      Finish(grpc::Status::OK);
    }
    return;
  }
  chunk_.set_offset(offset_);
  chunk_.set_total_bytes(total_);
  offset_ += got;
  StartWrite(&chunk_);
}

void DownloadReactor::OnWriteDone(bool ok) {
  if (!ok) {
    Finish(grpc::Status(grpc::StatusCode::CANCELLED, "the client went away"));
    return;
  }
  send_next();
}

}  // namespace kerf::server
