#include "http/transport.h"

#include <openssl/err.h>
#include <openssl/ssl.h>
#include <poll.h>
#include <sys/socket.h>

#include <algorithm>
#include <cerrno>
#include <climits>

namespace kerf::server::http {

namespace {

// What a non-blocking call that moved no bytes wants before it can go on: POLLIN or POLLOUT,
// or 0 when the connection is over.
short plain_wants(short events) {
  if (errno == EINTR || errno == EAGAIN || errno == EWOULDBLOCK) return events;
  return 0;
}

short tls_wants(ssl_st* ssl, int result) {
  switch (SSL_get_error(ssl, result)) {
    case SSL_ERROR_WANT_READ: return POLLIN;
    case SSL_ERROR_WANT_WRITE: return POLLOUT;
    default:
      // A failed handshake or a reset: nothing to tell the client; OpenSSL's queue is this
      // thread's, and is emptied so that it says nothing about the next connection.
      ERR_clear_error();
      return 0;
  }
}

int clamp_int(std::size_t size) { return static_cast<int>(std::min<std::size_t>(size, INT_MAX)); }

}  // namespace

Transport::Transport(int fd, ssl_ctx_st* tls, int send_timeout_ms) : fd_(fd), send_timeout_ms_(send_timeout_ms) {
  if (tls == nullptr) {
    handshaken_ = true;
    return;
  }
  ssl_ = SSL_new(tls);
  if (ssl_ == nullptr || SSL_set_fd(ssl_, fd) != 1) {
    ERR_clear_error();
    broken_ = true;
  }
}

Transport::~Transport() {
  if (ssl_ != nullptr) SSL_free(ssl_);
}

bool Transport::wait(short events, Clock::time_point deadline) const {
  for (;;) {
    const auto left = std::chrono::ceil<std::chrono::milliseconds>(deadline - Clock::now()).count();
    if (left <= 0) return false;
    pollfd ready{fd_, events, 0};
    const int n = poll(&ready, 1, static_cast<int>(std::min<long long>(left, INT_MAX)));
    if (n > 0) return true;  // ready, or hung up: the next call says which
    if (n < 0 && errno != EINTR) return true;
  }
}

bool Transport::handshake(Clock::time_point deadline) {
  while (!broken_ && !handshaken_) {
    ERR_clear_error();
    const int result = SSL_accept(ssl_);
    if (result == 1) {
      handshaken_ = true;
      break;
    }
    const short wants = tls_wants(ssl_, result);
    if (wants == 0 || !wait(wants, deadline)) broken_ = true;
  }
  return handshaken_ && !broken_;
}

Transport::Read Transport::read(char* out, std::size_t size, std::size_t& got, Clock::time_point deadline) {
  got = 0;
  while (!broken_) {
    short wants = 0;
    if (ssl_ != nullptr) {
      ERR_clear_error();
      const int n = SSL_read(ssl_, out, clamp_int(size));
      if (n > 0) {
        got = static_cast<std::size_t>(n);
        return Read::kData;
      }
      wants = tls_wants(ssl_, n);
    } else {
      const ssize_t n = recv(fd_, out, size, 0);
      if (n > 0) {
        got = static_cast<std::size_t>(n);
        return Read::kData;
      }
      wants = n == 0 ? 0 : plain_wants(POLLIN);
    }
    if (wants == 0) return Read::kEnd;
    if (!wait(wants, deadline)) return Read::kTimedOut;
  }
  return Read::kEnd;
}

bool Transport::write(std::string_view bytes) {
  while (!broken_ && !bytes.empty()) {
    short wants = 0;
    if (ssl_ != nullptr) {
      ERR_clear_error();
      const int n = SSL_write(ssl_, bytes.data(), clamp_int(bytes.size()));
      if (n > 0) {
        bytes.remove_prefix(static_cast<std::size_t>(n));
        continue;
      }
      wants = tls_wants(ssl_, n);
    } else {
      const ssize_t n = send(fd_, bytes.data(), bytes.size(), MSG_NOSIGNAL);
      if (n > 0) {
        bytes.remove_prefix(static_cast<std::size_t>(n));
        continue;
      }
      wants = plain_wants(POLLOUT);
    }
    // Gone (EPIPE, ECONNRESET), or no room for the client's lack of reading within the timeout.
    if (wants == 0 || !wait(wants, Clock::now() + std::chrono::milliseconds(send_timeout_ms_))) broken_ = true;
  }
  return !broken_;
}

void Transport::finish() {
  if (ssl_ == nullptr || !handshaken_ || broken_) return;
  ERR_clear_error();
  SSL_shutdown(ssl_);  // sends close_notify; the client's own is not waited for
  ERR_clear_error();
}

}  // namespace kerf::server::http
