// How the gateway's routes answer: JSON bodies, errors as {"error": ...} with the HTTP status
// of the gRPC code, and a route's body run so that what it throws becomes the answer.
#pragma once

#include <google/protobuf/message.h>

#include <string>
#include <string_view>

#include "http/http_server.h"
#include "kerf/json/message_json.h"
#include "service/service_error.h"

namespace kerf::server::http {

// kerf's one spelling of a message: the names of kerf-sim --json, every field (a dashboard reads
// state QUEUED, cached false), counts as numbers, a result as an object.
inline std::string to_json(const google::protobuf::Message& message) { return message_json_text(message); }

inline int http_status(ErrorKind kind) {
  switch (kind) {
    case ErrorKind::kInvalidArgument: return 400;
    case ErrorKind::kNotFound: return 404;
    case ErrorKind::kFailedPrecondition: return 409;
    case ErrorKind::kOverLimit:
    case ErrorKind::kQueueFull: return 429;
    case ErrorKind::kUnavailable: return 503;
    case ErrorKind::kUnauthenticated: return 401;
    case ErrorKind::kPermissionDenied: return 403;
    case ErrorKind::kInternal: return 500;
  }
  return 500;
}

inline void send_json(Connection& connection, const Request& request, int status, const std::string& body) {
  send_response(connection, request, status, "application/json", body + "\n");
}

inline void send_error(Connection& connection, const Request& request, int status, std::string_view message,
                const Headers& extra = {}) {
  send_response(connection, request, status, "application/json", error_json(message), extra);
}

// Runs `body`; a ServiceError (or anything else) it throws becomes the error answer.
template <class Body>
void guarded(Connection& connection, const Request& request, Body&& body) {
  try {
    body();
  } catch (const ServiceError& e) {
    send_error(connection, request, http_status(e.kind()), bounded_message(e.what()));
  } catch (const std::exception& e) {
    send_error(connection, request, 500, bounded_message(e.what()));
  }
}

}  // namespace kerf::server::http
