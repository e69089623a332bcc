#include "http/http_server.h"

#include <arpa/inet.h>
#include <netdb.h>
#include <netinet/in.h>
#include <poll.h>
#include <pthread.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstring>
#include <stdexcept>

#include "http/tls_context.h"
#include "kerf/json/json_text.h"

namespace kerf::server::http {

namespace {

// A refusal over TLS needs a handshake before it can say 503: on a thread of its own, at most
// this many at once and for at most this long each; past them a connection is closed unanswered.
constexpr int kMaxTlsRefusals = 8;
constexpr auto kTlsRefusalDeadline = std::chrono::seconds(2);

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
void refuse(Transport& transport, int status, std::string_view why) {
  const std::string body = error_json(why);
  transport.write(response_head(status, "application/json", static_cast<long long>(body.size())) + body);
}

// The client's address as text, for the per-client cap and the handler's logs: "127.0.0.1",
// "[::1]"; an IPv4 client of a dual-stack socket as its IPv4 address, so that it counts once.
std::string address_text(const sockaddr_storage& address) {
  char text[INET6_ADDRSTRLEN] = "";
  if (address.ss_family == AF_INET) {
    inet_ntop(AF_INET, &reinterpret_cast<const sockaddr_in*>(&address)->sin_addr, text, sizeof text);
    return text;
  }
  if (address.ss_family != AF_INET6) return "unknown";
  const in6_addr& v6 = reinterpret_cast<const sockaddr_in6*>(&address)->sin6_addr;
  if (IN6_IS_ADDR_V4MAPPED(&v6)) {
    inet_ntop(AF_INET, &v6.s6_addr[12], text, sizeof text);
    return text;
  }
  inet_ntop(AF_INET6, &v6, text, sizeof text);
  std::string bracketed = "[";
  bracketed.append(text).append("]");
  return bracketed;
}

// "10 s", or "1500 ms" when it is not whole seconds.
std::string duration_text(int ms) {
  std::string text = std::to_string(ms % 1000 == 0 ? ms / 1000 : ms);
  text.append(ms % 1000 == 0 ? " s" : " ms");
  return text;
}

bool wants_continue(const Request& request) {
  const auto expect = request.headers.find("expect");
  if (expect == request.headers.end()) return false;
  std::string value = expect->second;
  for (char& c : value) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return value == "100-continue";
}

// A client that closes early makes a write fail with EPIPE; OpenSSL writes with write(2),
// which would also raise SIGPIPE and end the process. Blocked in the connection's thread, the
// signal stays pending there, harmless, and goes with the thread.
void block_sigpipe() {
  sigset_t pipe;
  sigemptyset(&pipe);
  sigaddset(&pipe, SIGPIPE);
  pthread_sigmask(SIG_BLOCK, &pipe, nullptr);
}

}  // namespace

Connection::~Connection() {
  if (streaming_) streams_.open.fetch_sub(1);
}

bool Connection::begin_stream() {
  if (streaming_) return true;
  int open = streams_.open.load();
  do {
    if (open >= streams_.max) return false;
  } while (!streams_.open.compare_exchange_weak(open, open + 1));
  streaming_ = true;
  return true;
}

std::string error_json(std::string_view message) {
  return json_text({{"error", std::string(message)}}) + "\n";
}

std::string_view reason_phrase(int status) {
  switch (status) {
    case 200: return "OK";
    case 400: return "Bad Request";
    case 401: return "Unauthorized";
    case 403: return "Forbidden";
    case 404: return "Not Found";
    case 405: return "Method Not Allowed";
    case 408: return "Request Timeout";
    case 409: return "Conflict";
    case 411: return "Length Required";
    case 413: return "Payload Too Large";
    case 429: return "Too Many Requests";
    case 431: return "Request Header Fields Too Large";
    case 500: return "Internal Server Error";
    case 501: return "Not Implemented";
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
    : handler_(std::move(handler)), options_(std::move(options)) {
  // One connection is always left for a page load, however many streams are open.
  streams_.max = std::max(0, std::min(options_.max_streams, options_.max_connections - 1));
  if (options_.tls_cert_file.empty() != options_.tls_key_file.empty()) {
    throw std::runtime_error("TLS needs both a certificate file and its key file");
  }
  // Before listening, so that a bad file leaves no socket open.
  if (!options_.tls_cert_file.empty()) {
    tls_ = std::make_unique<TlsContext>(options_.tls_cert_file, options_.tls_key_file);
  }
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
  // A thread waiting to read or write wakes at once and fails; a stream sees stopping() and ends.
  for (const auto& connection : connections_) shutdown(connection->fd, SHUT_RDWR);
  for (const auto& connection : connections_) {
    connection->thread.join();
    close(connection->fd);
  }
  connections_.clear();
  serving_ = refusing_ = 0;
  per_client_.clear();
}

void Server::reap_finished_locked() {
  for (auto it = connections_.begin(); it != connections_.end();) {
    ConnectionThread& connection = **it;
    if (!connection.done.load()) {
      ++it;
      continue;
    }
    connection.thread.join();
    close(connection.fd);  // closed only here, after the join: stop() never shuts down a reused fd
    if (connection.peer.empty()) {
      --refusing_;
    } else {
      --serving_;
      if (const auto count = per_client_.find(connection.peer); count != per_client_.end() && --count->second <= 0) {
        per_client_.erase(count);
      }
    }
    it = connections_.erase(it);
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
    sockaddr_storage peer_address{};
    socklen_t length = sizeof peer_address;
    // Non-blocking: every wait is a poll against the connection's deadline (transport.h).
    const int fd = accept4(listen_fd_, reinterpret_cast<sockaddr*>(&peer_address), &length,
                           SOCK_CLOEXEC | SOCK_NONBLOCK);
    if (fd < 0) {
      // Out of descriptors (EMFILE) leaves the connection waiting and poll ready at once: pause
      // rather than spin until one is freed.
      if (errno == EMFILE || errno == ENFILE || errno == ENOBUFS || errno == ENOMEM) {
        std::this_thread::sleep_for(std::chrono::milliseconds(50));
      }
      continue;
    }
    const Clock::time_point accepted = Clock::now();
    std::string peer = address_text(peer_address);
    std::lock_guard lock(mutex_);
    reap_finished_locked();
    if (serving_ >= options_.max_connections) {
      refuse_connection_locked(fd, "too many connections: try again shortly");
      continue;
    }
    if (const auto count = per_client_.find(peer);
        count != per_client_.end() && count->second >= options_.max_connections_per_client) {
      std::string why = "too many connections from ";
      why.append(peer).append(": at most ").append(std::to_string(options_.max_connections_per_client));
      why.append(" at once");
      refuse_connection_locked(fd, why);
      continue;
    }
    start_connection_locked(fd, std::move(peer), accepted);
  }
}

void Server::start_connection_locked(int fd, std::string peer, Clock::time_point accepted) {
  ++serving_;
  ++per_client_[peer];
  auto connection = std::make_unique<ConnectionThread>();
  connection->fd = fd;
  connection->peer = std::move(peer);
  ConnectionThread* raw = connection.get();
  const Clock::time_point deadline = accepted + std::chrono::milliseconds(options_.head_deadline_ms);
  connection->thread = std::thread([this, raw, deadline] {
    serve(raw->fd, raw->peer, deadline);
    shutdown(raw->fd, SHUT_WR);
    raw->done = true;
  });
  connections_.push_back(std::move(connection));
}

void Server::refuse_connection_locked(int fd, std::string_view why) {
  if (!tls_) {
    // Plain: said at once by this thread. A fresh socket has room for these few bytes; if not,
    // the write gives up at once rather than hold up the accepting.
    Transport transport(fd, nullptr, 0);
    refuse(transport, 503, why);
    close(fd);
    return;
  }
  if (refusing_ >= kMaxTlsRefusals) {
    close(fd);
    return;
  }
  ++refusing_;
  auto connection = std::make_unique<ConnectionThread>();
  connection->fd = fd;
  ConnectionThread* raw = connection.get();
  connection->thread = std::thread([this, raw, why = std::string(why)] {
    block_sigpipe();
    Transport transport(raw->fd, tls_->get(), options_.send_timeout_ms);
    if (transport.handshake(Clock::now() + kTlsRefusalDeadline)) {
      refuse(transport, 503, why);
      transport.finish();
    }
    shutdown(raw->fd, SHUT_WR);
    raw->done = true;
  });
  connections_.push_back(std::move(connection));
}

void Server::serve(int fd, const std::string& peer, Clock::time_point deadline) {
  block_sigpipe();
  Transport transport(fd, tls_ ? tls_->get() : nullptr, options_.send_timeout_ms);
  // A client that does not speak TLS, or does not trust the certificate, just goes: there is
  // nothing to say to it that it could read.
  if (!transport.handshake(deadline)) return;
  answer(transport, peer, deadline);
  transport.finish();
}

void Server::answer(Transport& transport, const std::string& peer, Clock::time_point deadline) {
  std::string buffer;
  char chunk[4096];
  ParseResult parsed;
  for (bool complete = false; !complete;) {
    parsed = parse_request(buffer, options_.max_head_bytes);
    switch (parsed.status) {
      case ParseStatus::kComplete: complete = true; continue;
      case ParseStatus::kBad: refuse(transport, 400, "malformed request: " + parsed.error); return;
      case ParseStatus::kTooLarge:
        refuse(transport, 431, "the request head is over " + std::to_string(options_.max_head_bytes) + " bytes");
        return;
      case ParseStatus::kIncomplete: break;
    }
    std::size_t got = 0;
    switch (transport.read(chunk, sizeof chunk, got, deadline)) {
      case Transport::Read::kData: buffer.append(chunk, got); break;
      case Transport::Read::kTimedOut:
        // A client that connected and said nothing is not worth an answer.
        if (!buffer.empty()) {
          refuse(transport, 408, "the request head did not all come within " + duration_text(options_.head_deadline_ms));
        }
        return;
      case Transport::Read::kEnd: return;  // closed before a whole request, or stopping
    }
  }

  Request& request = parsed.request;
  const BodySize size = body_size(request, options_.max_body_bytes);
  if (size.status != 0) {
    refuse(transport, size.status, size.error);
    return;
  }
  // What came after the head is the body's start; past the body, nothing is read.
  request.body = buffer.substr(parsed.head_bytes, std::min(size.bytes, buffer.size() - parsed.head_bytes));
  if (request.body.size() < size.bytes && wants_continue(request)) {
    transport.write("HTTP/1.1 100 Continue\r\n\r\n");
  }
  while (request.body.size() < size.bytes) {
    std::size_t got = 0;
    switch (transport.read(chunk, std::min(sizeof chunk, size.bytes - request.body.size()), got, deadline)) {
      case Transport::Read::kData: request.body.append(chunk, got); break;
      case Transport::Read::kTimedOut:
        refuse(transport, 408, "the request body did not all come within " + duration_text(options_.head_deadline_ms));
        return;
      case Transport::Read::kEnd: return;
    }
  }
  request.peer = peer;
  Connection connection(transport, stopping_, streams_);
  handler_(request, connection);
}

}  // namespace kerf::server::http
