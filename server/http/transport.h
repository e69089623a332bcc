// The bytes of one connection, plain or TLS, over a non-blocking socket: every read waits with
// poll for at most the time left before a deadline, so a client that trickles its bytes cannot
// stretch its time (a socket's receive timeout would restart with every byte); every write
// waits at most a send timeout for the client to take more. One code path for both kinds: only
// the calls that move the bytes differ (recv/send or SSL_read/SSL_write).
#pragma once

#include <chrono>
#include <cstddef>
#include <string_view>

struct ssl_ctx_st;  // OpenSSL's SSL_CTX and SSL, kept out of the gateway's headers
struct ssl_st;

namespace kerf::server::http {

using Clock = std::chrono::steady_clock;

class Transport {
 public:
  // Over `fd`, which the caller owns and must have made non-blocking; TLS when `tls` is not
  // null (then handshake() comes first). A write that waits more than `send_timeout_ms` for
  // the client breaks the transport.
  Transport(int fd, ssl_ctx_st* tls, int send_timeout_ms);
  ~Transport();
  Transport(const Transport&) = delete;
  Transport& operator=(const Transport&) = delete;

  // The server's side of the TLS handshake, by `deadline`; true at once for plain. False when
  // the client is not speaking TLS, does not trust us, or is too slow.
  bool handshake(Clock::time_point deadline);

  enum class Read { kData, kEnd, kTimedOut };
  // Up to `size` bytes into `out` (`got` of them) by `deadline`. kEnd: the client closed, the
  // connection failed, or the server is stopping (it shuts the socket down).
  Read read(char* out, std::size_t size, std::size_t& got, Clock::time_point deadline);

  // All of `bytes`; false once the client has gone or stalled past the send timeout, and every
  // later write is false at once.
  bool write(std::string_view bytes);
  bool broken() const { return broken_; }

  // Tells a TLS client that the answer is complete (close_notify), so that a stream that ends
  // with the connection is not taken for a truncation. Nothing for plain.
  void finish();

 private:
  // Waits for `events` on the socket until `deadline`; false if it passed first.
  bool wait(short events, Clock::time_point deadline) const;

  int fd_;
  ssl_st* ssl_ = nullptr;
  int send_timeout_ms_;
  bool broken_ = false;
  bool handshaken_ = false;
};

}  // namespace kerf::server::http
