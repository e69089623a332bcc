#include "service/service_error.h"

namespace kerf::server {

namespace {

std::string cut(std::string_view text, std::size_t most, std::string_view why) {
  std::string out(text.substr(0, most));
  out.append("... (").append(std::to_string(text.size())).append(why);
  return out;
}

}  // namespace

std::string bounded_message(std::string_view message) {
  return message.size() <= kMostErrorBytes ? std::string(message) : cut(message, kMostErrorBytes, " bytes in all)");
}

std::string echoed(std::string_view text, std::size_t most) {
  return text.size() <= most ? std::string(text) : cut(text, most, " bytes)");
}

}  // namespace kerf::server
