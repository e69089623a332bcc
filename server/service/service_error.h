// An error a request gets back, with the gRPC status it maps to. The job manager throws these
// and knows nothing of gRPC; the service turns them into grpc::Status.
#pragma once

#include <cstddef>
#include <stdexcept>
#include <string>
#include <string_view>

namespace kerf::server {

enum class ErrorKind {
  kInvalidArgument,     // a malformed scene or request: the message names field, value, range
  kNotFound,            // no such job, or no artifact
  kOverLimit,           // the request asks more than this server allows (grains, simulated
                        // time, snapshot rate): no retry will pass
  kQueueFull,           // the queue is at its limit: the same request passes once jobs finish
  kFailedPrecondition,  // the job is not in a state that allows it (no result yet)
  kUnavailable,         // the server is shutting down
  kUnauthenticated,     // no token, or one the server does not know
  kPermissionDenied,    // a known token whose role, or owner, does not allow the request
  kInternal,            // the store failed
};

// An error's text as it goes back to a client: whole up to kMostErrorBytes, beyond that cut,
// saying how long it was. Messages echo what was sent (a value, a key, an id), and what was
// sent may be megabytes.
inline constexpr std::size_t kMostErrorBytes = 1024;
std::string bounded_message(std::string_view message);

// The start of a text a client sent, for a message that names it: whole up to `most` bytes.
std::string echoed(std::string_view text, std::size_t most = 64);

class ServiceError : public std::runtime_error {
 public:
  ServiceError(ErrorKind kind, const std::string& message) : std::runtime_error(message), kind_(kind) {}
  ErrorKind kind() const { return kind_; }

 private:
  ErrorKind kind_;
};

}  // namespace kerf::server
