#include "error_report.h"

#include <cstdio>

namespace kerf::client {

namespace {

std::string one_line(std::string_view text) {
  std::string out(text);
  for (char& c : out) {
    if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) c = ' ';
  }
  const size_t end = out.find_last_not_of(' ');
  out.erase(end == std::string::npos ? 0 : end + 1);
  return out;
}

}  // namespace

std::string error_line(std::string_view verb, std::string_view message) {
  std::string line = "kerf: ";
  line.append(verb).append(": ").append(one_line(message));
  return line;
}

std::string error_line(std::string_view verb, const grpc::Status& status) {
  std::string message(status_code_name(status.error_code()));
  message.append(": ").append(status.error_message());
  return error_line(verb, message);
}

int report_error(std::string_view verb, const grpc::Status& status,
                 ExitCode (*map)(grpc::StatusCode)) {
  std::fprintf(stderr, "%s\n", error_line(verb, status).c_str());
  return map(status.error_code());
}

int report_refused(std::string_view verb, const grpc::Status& status, const grpc::ClientContext& context) {
  std::fprintf(stderr, "%s\n", error_line(verb, status).c_str());
  std::string refusal;
  const auto& trailers = context.GetServerTrailingMetadata();
  if (const auto it = trailers.find("kerf-refusal"); it != trailers.end()) refusal.assign(it->second.data(), it->second.size());
  return exit_code_for_refusal(status.error_code(), refusal);
}

int report_error(std::string_view verb, std::string_view message, ExitCode code) {
  std::fprintf(stderr, "%s\n", error_line(verb, message).c_str());
  return code;
}

}  // namespace kerf::client
