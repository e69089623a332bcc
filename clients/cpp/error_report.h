// Errors as the CLI prints them: ONE line on stderr,
//   kerf: <verb>: <gRPC status code name>: <server message>
// (or "kerf: <verb>: <message>" for errors found on the client's side), so that a script's
// log shows what failed and a test can match it.
#pragma once

#include <grpcpp/client_context.h>
#include <grpcpp/support/status.h>

#include <string>
#include <string_view>

#include "exit_codes.h"

namespace kerf::client {

// The line, without its newline. Line breaks and other control characters in the message
// become spaces: the error stays on one line.
std::string error_line(std::string_view verb, const grpc::Status& status);
std::string error_line(std::string_view verb, std::string_view message);

// Prints the line on stderr and returns map(code).
int report_error(std::string_view verb, const grpc::Status& status,
                 ExitCode (*map)(grpc::StatusCode) = exit_code_for);
// Prints the line on stderr and returns exit_code_for_refusal(code, the call's kerf-refusal
// trailer): for a Submit, whose refusals tell a full queue from a limit.
int report_refused(std::string_view verb, const grpc::Status& status, const grpc::ClientContext& context);
// Prints the line on stderr and returns `code`.
int report_error(std::string_view verb, std::string_view message, ExitCode code);

}  // namespace kerf::client
