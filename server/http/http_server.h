// A small HTTP/1.1 server for the gateway (kerf-server --http), plain or TLS: one thread
// accepts, and each connection gets a thread of its own for one request (the answer says
// Connection: close), so that a page load never waits behind an event stream that lasts as long
// as its job. Its limits keep any one client on the network from locking the others out:
//  - at most Options::max_connections connections open at once, and max_connections_per_client
//    from one address; one more is answered 503 at once and closed;
//  - at most max_streams of them streaming (Connection::begin_stream), always fewer than the
//    connections, so that a page load gets through however many streams are open;
//  - the TLS handshake, the request head and its body must all have come within
//    head_deadline_ms of the accept, however slowly they trickle in (else 408); a write waits
//    at most send_timeout_ms for a client that reads nothing;
//  - a body is at most max_body_bytes (413), and comes only with a Content-Length.
// stop() ends every connection, streams included, before it returns.
#pragma once

#include <atomic>
#include <cstddef>
#include <functional>
#include <list>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <string_view>
#include <thread>
#include <utility>
#include <vector>

#include "http/http_request.h"
#include "http/transport.h"

namespace kerf::server::http {

class TlsContext;

// How many connections are streaming, against the server's cap.
struct StreamSlots {
  std::atomic<int> open{0};
  int max = 0;
};

// The client's side of one request, for the handler to answer on.
class Connection {
 public:
  Connection(Transport& transport, const std::atomic<bool>& stopping, StreamSlots& streams)
      : transport_(transport), stopping_(stopping), streams_(streams) {}
  ~Connection();
  Connection(const Connection&) = delete;
  Connection& operator=(const Connection&) = delete;

  // Writes all of `bytes` (through TLS when the server has it). False once the client has gone
  // or stalled past the send timeout; every later write is false at once.
  bool write(std::string_view bytes) { return transport_.write(bytes); }
  bool broken() const { return transport_.broken(); }
  // The server is stopping: a stream should end now.
  bool stopping() const { return stopping_.load(); }
  // Takes one of the server's stream slots, before answering with a stream that lasts
  // (Server-Sent Events). False when Options::max_streams are open already: the handler then
  // answers 503 itself. The slot is given back when the connection ends; true at once for a
  // connection that holds one.
  bool begin_stream();

 private:
  Transport& transport_;
  const std::atomic<bool>& stopping_;
  StreamSlots& streams_;
  bool streaming_ = false;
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
    int max_connections_per_client = 16;  // from one peer address
    // Streams in effect at most max_connections - 1, so that one connection is always left.
    int max_streams = 32;
    int head_deadline_ms = 10'000;  // from the accept to the end of the body, TLS handshake included
    int send_timeout_ms = 10'000;   // for a write to make progress
    std::size_t max_head_bytes = 16 * 1024;
    std::size_t max_body_bytes = 1024 * 1024;
    // TLS when both are set (PEM files: the certificate chain, the server first, and its key).
    std::string tls_cert_file;
    std::string tls_key_file;
  };

  // Loads the TLS certificate and key if any, then binds and listens on "HOST:PORT" (port 0: a
  // free one). Throws std::runtime_error naming the address or the file, and the reason.
  Server(const std::string& address, Handler handler, Options options);
  Server(const std::string& address, Handler handler) : Server(address, std::move(handler), Options{}) {}
  ~Server();
  Server(const Server&) = delete;
  Server& operator=(const Server&) = delete;

  int port() const { return port_; }
  // Whether connections speak TLS (then a cookie can be Secure).
  bool tls() const { return tls_ != nullptr; }
  void start();
  // Stops accepting, ends every open connection, and joins their threads. Idempotent.
  void stop();

 private:
  struct ConnectionThread {
    int fd = -1;
    std::string peer;      // counted against its address; empty for a refusal
    std::thread thread;
    std::atomic<bool> done{false};
  };

  void accept_loop();
  void start_connection_locked(int fd, std::string peer, Clock::time_point accepted);
  void refuse_connection_locked(int fd, std::string_view why);
  void serve(int fd, const std::string& peer, Clock::time_point deadline);
  void answer(Transport& transport, const std::string& peer, Clock::time_point deadline);
  void reap_finished_locked();

  Handler handler_;
  Options options_;
  std::unique_ptr<TlsContext> tls_;
  int listen_fd_ = -1;
  int port_ = 0;
  std::atomic<bool> stopping_{false};
  StreamSlots streams_;
  std::thread acceptor_;
  std::mutex mutex_;  // guards what follows
  std::list<std::unique_ptr<ConnectionThread>> connections_;
  int serving_ = 0;                       // connections_ that are not refusals
  int refusing_ = 0;                      // refusals still handshaking to say 503 over TLS
  std::map<std::string, int> per_client_;  // serving connections by peer address
};

}  // namespace kerf::server::http
