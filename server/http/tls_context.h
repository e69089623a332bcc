// The server's TLS settings: its certificate chain and private key (PEM files), loaded once
// into an OpenSSL context that every connection's Transport handshakes with. TLS 1.2 at least.
#pragma once

#include <string>

struct ssl_ctx_st;

namespace kerf::server::http {

class TlsContext {
 public:
  // Throws std::runtime_error naming the file and OpenSSL's reason when the certificate or
  // the key cannot be read, or the key is not the certificate's.
  TlsContext(const std::string& cert_file, const std::string& key_file);
  ~TlsContext();
  TlsContext(const TlsContext&) = delete;
  TlsContext& operator=(const TlsContext&) = delete;

  ssl_ctx_st* get() const { return ctx_; }

 private:
  ssl_ctx_st* ctx_ = nullptr;
};

}  // namespace kerf::server::http
