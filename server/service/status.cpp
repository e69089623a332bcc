#include "service/status.h"

namespace kerf::server {

grpc::StatusCode status_code(ErrorKind kind) {
  switch (kind) {
    case ErrorKind::kInvalidArgument: return grpc::StatusCode::INVALID_ARGUMENT;
    case ErrorKind::kNotFound: return grpc::StatusCode::NOT_FOUND;
    case ErrorKind::kOverLimit:
    case ErrorKind::kQueueFull: return grpc::StatusCode::RESOURCE_EXHAUSTED;
    case ErrorKind::kFailedPrecondition: return grpc::StatusCode::FAILED_PRECONDITION;
    case ErrorKind::kUnavailable: return grpc::StatusCode::UNAVAILABLE;
    case ErrorKind::kUnauthenticated: return grpc::StatusCode::UNAUTHENTICATED;
    case ErrorKind::kPermissionDenied: return grpc::StatusCode::PERMISSION_DENIED;
    case ErrorKind::kInternal: return grpc::StatusCode::INTERNAL;
  }
  return grpc::StatusCode::UNKNOWN;
}

const char* refusal_trailer_value(ErrorKind kind) {
  switch (kind) {
    case ErrorKind::kQueueFull: return kRefusalQueueFull;
    case ErrorKind::kOverLimit: return kRefusalOverLimit;
    default: return nullptr;
  }
}

void require_job_id(const std::string& job_id) {
  if (job_id.empty()) throw ServiceError(ErrorKind::kInvalidArgument, "job_id is empty: give the id Submit returned");
}

}  // namespace kerf::server
