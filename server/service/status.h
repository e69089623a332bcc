// ServiceError (and anything else a handler throws) as a grpc::Status.
#pragma once

#include <grpcpp/server_context.h>
#include <grpcpp/support/server_callback.h>
#include <grpcpp/support/status.h>

#include <exception>
#include <string>
#include <utility>

#include "service/service_error.h"

namespace kerf::server {

grpc::StatusCode status_code(ErrorKind kind);

// RESOURCE_EXHAUSTED is two answers, and a client must know which to decide whether to retry:
// the trailer kRefusalTrailer says kRefusalQueueFull (the same request passes once jobs finish)
// or kRefusalOverLimit (it asks more than this server allows). Other errors carry no trailer.
inline constexpr char kRefusalTrailer[] = "kerf-refusal";
inline constexpr char kRefusalQueueFull[] = "queue-full";
inline constexpr char kRefusalOverLimit[] = "over-limit";

// The trailer's value for `kind`, or nullptr for a kind that has none.
const char* refusal_trailer_value(ErrorKind kind);

// Runs `body`; what it throws becomes the status (a bug shows as INTERNAL, never a crash). With
// a context, a refusal also sets the kRefusalTrailer trailer on it.
template <class Body>
grpc::Status guarded(Body&& body, grpc::ServerContextBase* context = nullptr) {
  try {
    body();
    return grpc::Status::OK;
  } catch (const ServiceError& e) {
    const char* refusal = refusal_trailer_value(e.kind());
    if (context != nullptr && refusal != nullptr) context->AddTrailingMetadata(kRefusalTrailer, refusal);
    return grpc::Status(status_code(e.kind()), bounded_message(e.what()));
  } catch (const std::exception& e) {
    return grpc::Status(grpc::StatusCode::INTERNAL, bounded_message(e.what()));
  }
}

// A unary call answered at once: `body`'s outcome as the status of the context's reactor.
template <class Body>
grpc::ServerUnaryReactor* answer(grpc::CallbackServerContext* context, Body&& body) {
  grpc::ServerUnaryReactor* reactor = context->DefaultReactor();
  reactor->Finish(guarded(std::forward<Body>(body), context));
  return reactor;
}

// A request's job id must not be empty.
void require_job_id(const std::string& job_id);

}  // namespace kerf::server
