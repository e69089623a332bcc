// ServiceError (and anything else a handler throws) as a grpc::Status.
#pragma once

#include <grpcpp/support/status.h>

#include <exception>
#include <string>

#include "service/service_error.h"

namespace kerf::server {

grpc::StatusCode status_code(ErrorKind kind);

// Runs `body`; what it throws becomes the status (a bug shows as INTERNAL, never a crash).
template <class Body>
grpc::Status guarded(Body&& body) {
  try {
    body();
    return grpc::Status::OK;
  } catch (const ServiceError& e) {
    return grpc::Status(status_code(e.kind()), e.what());
  } catch (const std::exception& e) {
    return grpc::Status(grpc::StatusCode::INTERNAL, e.what());
  }
}

// A request's job id must not be empty.
void require_job_id(const std::string& job_id);

}  // namespace kerf::server
