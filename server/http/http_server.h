// A small HTTP/1.1 server for the gateway (kerf-server --http): one thread accepts, and each
// connection gets a thread of its own for one request (the answer says Connection: close), so
// that a page load never waits behind an event stream that lasts as long as its job. At most
// Options::max_connections are open at once; one more is answered 503 and closed. Slow or
// stalled clients time out (read and send timeouts), so none holds a thread for long, and
// stop() ends every connection, streams included, before it returns.
#pragma once

#include <atomic>
#include <functional>
#include <list>
#include <memory>
#include <mutex>
#include <string>
#include <string_view>
#include <thread>
#include <utility>
#include <vector>

#include "http/http_request.h"

namespace kerf::server::http {

// The client's side of one request, for the handler to answer on.
class Connection {
 public:
  explicit Connection(int fd, const std::atomic<bool>& stopping) : fd_(fd), stopping_(stopping) {}
  // Writes all of `bytes`. False once the client has gone or stalled past the send timeout;
  // every later write is false at once.
  bool write(std::string_view bytes);
  bool broken() const { return broken_; }
  // The server is stopping: a stream should end now.
  bool stopping() const { return stopping_.load(); }

 private:
  int fd_;
  const std::atomic<bool>& stopping_;
  bool broken_ = false;
};

using Headers = std::vector<std::pair<std::string, std::string>>;

// The status line and headers of an answer; content_length < 0 for a stream that ends when the
// connection closes (Server-Sent Events).
std::string response_head(int status, std::string_view content_type, long long content_length,
                          const Headers& extra = {});
// The body of an error answer: {"error": "<message>"} and a newline.
std::string error_json(std::string_view message);
// The reason phrase of a status the gateway sends ("Not Found").
std::string_view reason_phrase(int status);
// A whole answer: head and body (only the head for a HEAD request).
bool send_response(Connection& connection, const Request& request, int status, std::string_view content_type,
                   std::string_view body, const Headers& extra = {});

class Server {
 public:
  using Handler = std::function<void(const Request&, Connection&)>;
  struct Options {
    int max_connections = 64;
    int read_timeout_ms = 10'000;  // for the request head
    int send_timeout_ms = 10'000;  // for any one write
    std::size_t max_head_bytes = 16 * 1024;
  };

  // Binds and listens on "HOST:PORT" (port 0: a free one). Throws std::runtime_error naming
  // the address and the reason.
  Server(const std::string& address, Handler handler, Options options);
  Server(const std::string& address, Handler handler) : Server(address, std::move(handler), Options{}) {}
  ~Server();
  Server(const Server&) = delete;
  Server& operator=(const Server&) = delete;

  int port() const { return port_; }
  void start();
  // Stops accepting, ends every open connection, and joins their threads. Idempotent.
  void stop();

 private:
  struct ConnectionThread {
    int fd = -1;
    std::thread thread;
    std::atomic<bool> done{false};
  };

  void accept_loop();
  void serve(int fd);
  void reap_finished_locked();

  Handler handler_;
  Options options_;
  int listen_fd_ = -1;
  int port_ = 0;
  std::atomic<bool> stopping_{false};
  std::thread acceptor_;
  std::mutex mutex_;  // guards connections_
  std::list<std::unique_ptr<ConnectionThread>> connections_;
};

}  // namespace kerf::server::http
