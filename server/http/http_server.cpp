#include "http/http_server.h"

#include <netdb.h>
#include <poll.h>
#include <sys/socket.h>
#include <sys/time.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstring>
#include <stdexcept>

#include "kerf/json/json_text.h"

namespace kerf::server::http {

namespace {

void set_timeout(int fd, int option, int ms) {
  timeval tv{};
  tv.tv_sec = ms / 1000;
  tv.tv_usec = (ms % 1000) * 1000;
  setsockopt(fd, SOL_SOCKET, option, &tv, sizeof tv);
}

[[noreturn]] void cannot_listen(const std::string& address, const std::string& why) {
  throw std::runtime_error("--http " + address + ": " + why);
}

int listen_on(const std::string& address, int& port) {
  const std::size_t colon = address.rfind(':');
  if (colon == std::string::npos || colon + 1 == address.size()) cannot_listen(address, "not HOST:PORT");
  std::string host = address.substr(0, colon);
  const std::string service = address.substr(colon + 1);
  if (host.size() >= 2 && host.front() == '[' && host.back() == ']') host = host.substr(1, host.size() - 2);
  addrinfo hints{};
  hints.ai_family = AF_UNSPEC;
  hints.ai_socktype = SOCK_STREAM;
  hints.ai_flags = AI_PASSIVE | AI_NUMERICSERV;
  addrinfo* found = nullptr;
  if (const int status = getaddrinfo(host.empty() ? nullptr : host.c_str(), service.c_str(), &hints, &found);
      status != 0) {
    cannot_listen(address, gai_strerror(status));
  }
  std::string last_error = "no address";
  int fd = -1;
  for (addrinfo* a = found; a != nullptr && fd < 0; a = a->ai_next) {
    fd = socket(a->ai_family, a->ai_socktype | SOCK_CLOEXEC, a->ai_protocol);
    if (fd < 0) continue;
    const int yes = 1;
    setsockopt(fd, SOL_SOCKET, SO_REUSEADDR, &yes, sizeof yes);
    if (bind(fd, a->ai_addr, a->ai_addrlen) != 0 || listen(fd, 128) != 0) {
      last_error = std::strerror(errno);
      close(fd);
      fd = -1;
    }
  }
  freeaddrinfo(found);
  if (fd < 0) cannot_listen(address, last_error);
  sockaddr_storage bound{};
  socklen_t length = sizeof bound;
  getsockname(fd, reinterpret_cast<sockaddr*>(&bound), &length);
  port = bound.ss_family == AF_INET6 ? ntohs(reinterpret_cast<sockaddr_in6*>(&bound)->sin6_port)
                                     : ntohs(reinterpret_cast<sockaddr_in*>(&bound)->sin_port);
  return fd;
}

// A short answer for a request that never reaches the handler.
void refuse(Connection& connection, int status, std::string_view why) {
  const std::string body = error_json(why);
  connection.write(response_head(status, "application/json", static_cast<long long>(body.size())) + body);
}

}  // namespace

bool Connection::write(std::string_view bytes) {
  while (!broken_ && !bytes.empty()) {
    const ssize_t sent = send(fd_, bytes.data(), bytes.size(), MSG_NOSIGNAL);
    if (sent < 0 && errno == EINTR) continue;
    if (sent <= 0) {
      broken_ = true;  // gone (EPIPE, ECONNRESET) or stalled past the send timeout (EAGAIN)
      break;
    }
    bytes.remove_prefix(static_cast<std::size_t>(sent));
  }
  return !broken_;
}

std::string error_json(std::string_view message) {
  return json_text({{"error", std::string(message)}}) + "\n";
}

std::string_view reason_phrase(int status) {
  switch (status) {
    case 200: return "OK";
    case 400: return "Bad Request";
    case 404: return "Not Found";
    case 405: return "Method Not Allowed";
    case 408: return "Request Timeout";
    case 409: return "Conflict";
    case 429: return "Too Many Requests";
    case 431: return "Request Header Fields Too Large";
    case 500: return "Internal Server Error";
    case 503: return "Service Unavailable";
    default: return "Unknown";
  }
}

std::string response_head(int status, std::string_view content_type, long long content_length,
                          const Headers& extra) {
  std::string head = "HTTP/1.1 " + std::to_string(status) + " ";
  head.append(reason_phrase(status)).append("\r\nContent-Type: ").append(content_type).append("\r\n");
  if (content_length >= 0) head.append("Content-Length: ").append(std::to_string(content_length)).append("\r\n");
  // One request a connection, and nothing cached: every answer is the server's state now.
  head.append("Connection: close\r\nCache-Control: no-store\r\nX-Content-Type-Options: nosniff\r\n");
  for (const auto& [name, value] : extra) head.append(name).append(": ").append(value).append("\r\n");
  head.append("\r\n");
  return head;
}

bool send_response(Connection& connection, const Request& request, int status, std::string_view content_type,
                   std::string_view body, const Headers& extra) {
  std::string bytes = response_head(status, content_type, static_cast<long long>(body.size()), extra);
  if (request.method != "HEAD") bytes.append(body);
  return connection.write(bytes);
}

Server::Server(const std::string& address, Handler handler, Options options)
    : handler_(std::move(handler)), options_(options) {
  listen_fd_ = listen_on(address, port_);
}

Server::~Server() { stop(); }

void Server::start() { acceptor_ = std::thread([this] { accept_loop(); }); }

void Server::stop() {
  if (stopping_.exchange(true)) return;
  if (acceptor_.joinable()) acceptor_.join();
  close(listen_fd_);  // a stopped server refuses connections rather than leave them waiting
  listen_fd_ = -1;
  std::lock_guard lock(mutex_);
  // A thread blocked reading or writing returns at once; a stream sees stopping() and ends.
  for (const auto& connection : connections_) shutdown(connection->fd, SHUT_RDWR);
  for (const auto& connection : connections_) {
    connection->thread.join();
    close(connection->fd);
  }
  connections_.clear();
}

void Server::reap_finished_locked() {
  for (auto it = connections_.begin(); it != connections_.end();) {
    if ((*it)->done.load()) {
      (*it)->thread.join();
      close((*it)->fd);  // closed only here, after the join: stop() never shuts down a reused fd
      it = connections_.erase(it);
    } else {
      ++it;
    }
  }
}

void Server::accept_loop() {
  while (!stopping_.load()) {
    pollfd ready{listen_fd_, POLLIN, 0};
    if (poll(&ready, 1, 200) <= 0) {  // wakes to look at stopping_, and to close finished connections
      std::lock_guard lock(mutex_);
      reap_finished_locked();
      continue;
    }
    const int fd = accept4(listen_fd_, nullptr, nullptr, SOCK_CLOEXEC);
    if (fd < 0) {
      // Out of descriptors (EMFILE) leaves the connection waiting and poll ready at once: pause
      // rather than spin until one is freed.
      if (errno == EMFILE || errno == ENFILE || errno == ENOBUFS || errno == ENOMEM) {
        std::this_thread::sleep_for(std::chrono::milliseconds(50));
      }
      continue;
    }
    set_timeout(fd, SO_RCVTIMEO, options_.read_timeout_ms);
    set_timeout(fd, SO_SNDTIMEO, options_.send_timeout_ms);
    std::lock_guard lock(mutex_);
    reap_finished_locked();
    if (static_cast<int>(connections_.size()) >= options_.max_connections) {
      Connection busy(fd, stopping_);
      refuse(busy, 503, "too many connections: try again shortly");
      close(fd);
      continue;
    }
    auto connection = std::make_unique<ConnectionThread>();
    connection->fd = fd;
    ConnectionThread* raw = connection.get();
    connection->thread = std::thread([this, raw] {
      serve(raw->fd);
      shutdown(raw->fd, SHUT_WR);
      raw->done = true;
    });
    connections_.push_back(std::move(connection));
  }
}

void Server::serve(int fd) {
  Connection connection(fd, stopping_);
  std::string buffer;
  char chunk[4096];
  for (;;) {
    const ParseResult parsed = parse_request(buffer, options_.max_head_bytes);
    switch (parsed.status) {
      case ParseStatus::kComplete: handler_(parsed.request, connection); return;
      case ParseStatus::kBad: refuse(connection, 400, "malformed request: " + parsed.error); return;
      case ParseStatus::kTooLarge:
        refuse(connection, 431, "the request head is over " + std::to_string(options_.max_head_bytes) + " bytes");
        return;
      case ParseStatus::kIncomplete: break;
    }
    const ssize_t got = recv(fd, chunk, sizeof chunk, 0);
    if (got < 0 && errno == EINTR) continue;
    if (got < 0 && (errno == EAGAIN || errno == EWOULDBLOCK)) {
      if (!buffer.empty()) refuse(connection, 408, "the request head did not come in time");
      return;
    }
    if (got <= 0) return;  // closed before a whole request, or stopping
    buffer.append(chunk, static_cast<std::size_t>(got));
  }
}

}  // namespace kerf::server::http
