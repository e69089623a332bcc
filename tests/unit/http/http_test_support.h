// What the HTTP server's tests share: a loopback client socket, and the parts of an answer.
#pragma once

#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <stdexcept>
#include <string>

#include "http/http_server.h"

namespace kerf::server::http::testing_support {

// A client socket connected to 127.0.0.1:port, from `from` (another loopback address: Linux
// routes all of 127/8 to lo) when it is given.
inline int connect_to(int port, const char* from = nullptr) {
  const int fd = socket(AF_INET, SOCK_STREAM, 0);
  if (from != nullptr) {
    sockaddr_in source{};
    source.sin_family = AF_INET;
    inet_pton(AF_INET, from, &source.sin_addr);
    if (bind(fd, reinterpret_cast<sockaddr*>(&source), sizeof source) != 0) {
      close(fd);
      throw std::runtime_error("cannot bind the client");
    }
  }
  sockaddr_in address{};
  address.sin_family = AF_INET;
  address.sin_port = htons(static_cast<uint16_t>(port));
  address.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  if (connect(fd, reinterpret_cast<sockaddr*>(&address), sizeof address) != 0) {
    close(fd);
    throw std::runtime_error("cannot connect");
  }
  timeval tv{10, 0};  // a test that hangs fails instead
  setsockopt(fd, SOL_SOCKET, SO_RCVTIMEO, &tv, sizeof tv);
  return fd;
}


inline std::string status_line(const std::string& answer) { return answer.substr(0, answer.find("\r\n")); }

inline std::string body_of(const std::string& answer) {
  const std::size_t at = answer.find("\r\n\r\n");
  return at == std::string::npos ? "" : answer.substr(at + 4);
}

// A handler that answers with the request's method, path and body.
inline void echo(const Request& request, Connection& connection) {
  std::string text = request.method;
  text.append(" ").append(request.path);
  if (!request.body.empty()) text.append(" ").append(request.body);
  send_response(connection, request, 200, "text/plain", text);
}

}  // namespace kerf::server::http::testing_support
