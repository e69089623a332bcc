// An error a request gets back, with the gRPC status it maps to. The job manager throws these
// and knows nothing of gRPC; the service turns them into grpc::Status.
#pragma once

#include <stdexcept>
#include <string>

namespace kerf::server {

enum class ErrorKind {
  kInvalidArgument,     // a malformed scene or request: the message names field, value, range
  kNotFound,            // no such job, or no artifact
  kOverLimit,           // the request asks more than this server allows (grains, simulated
                        // time, snapshot rate): no retry will pass
  kQueueFull,           // the queue is at its limit: the same request passes once jobs finish
  kFailedPrecondition,  // the job is not in a state that allows it (no result yet)
  kUnavailable,         // the server is shutting down
  kInternal,            // the store failed
};

class ServiceError : public std::runtime_error {
 public:
  ServiceError(ErrorKind kind, const std::string& message) : std::runtime_error(message), kind_(kind) {}
  ErrorKind kind() const { return kind_; }

 private:
  ErrorKind kind_;
};

}  // namespace kerf::server
