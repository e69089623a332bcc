#include "http/tls_context.h"

#include <openssl/err.h>
#include <openssl/ssl.h>

#include <cstring>
#include <stdexcept>

namespace kerf::server::http {

namespace {

// OpenSSL's reason for the last failure, and an empty error queue after it: the earliest error
// is the cause ("No such file or directory", "key values mismatch", "unsupported (No supported
// data to decode. Input type: PEM)"); those after it only say where it surfaced.
std::string openssl_reason() {
  const char* data = nullptr;
  int flags = 0;
  const unsigned long code = ERR_peek_error_all(nullptr, nullptr, nullptr, &data, &flags);
  std::string reason;
  if (code != 0 && ERR_SYSTEM_ERROR(code)) {
    reason = std::strerror(ERR_GET_REASON(code));
  } else if (code != 0) {
    const char* text = ERR_reason_error_string(code);
    reason = text != nullptr ? text : "OpenSSL error " + std::to_string(code);
    if ((flags & ERR_TXT_STRING) != 0 && data != nullptr && *data != '\0') reason.append(" (").append(data).append(")");
  } else {
    reason = "unknown OpenSSL error";
  }
  ERR_clear_error();
  return reason;
}

[[noreturn]] void cannot_load(std::string what, const std::string& file, const std::string& reason) {
  what.append(" ").append(file).append(": ").append(reason);
  throw std::runtime_error(what);
}

}  // namespace

TlsContext::TlsContext(const std::string& cert_file, const std::string& key_file) {
  ERR_clear_error();
  ctx_ = SSL_CTX_new(TLS_server_method());
  if (ctx_ == nullptr) throw std::runtime_error("TLS: " + openssl_reason());
  try {
    if (SSL_CTX_set_min_proto_version(ctx_, TLS1_2_VERSION) != 1) {
      throw std::runtime_error("TLS: " + openssl_reason());
    }
    // Renegotiation is a way for a client to make the server work; nothing here needs it.
    SSL_CTX_set_options(ctx_, SSL_OP_NO_RENEGOTIATION);
    // Partial writes, and a retried write may come from a new place: Transport retries with
    // what is left of its bytes.
    SSL_CTX_set_mode(ctx_, SSL_MODE_ENABLE_PARTIAL_WRITE | SSL_MODE_ACCEPT_MOVING_WRITE_BUFFER);
    if (SSL_CTX_use_certificate_chain_file(ctx_, cert_file.c_str()) != 1) {
      cannot_load("TLS certificate", cert_file, openssl_reason());
    }
    if (SSL_CTX_use_PrivateKey_file(ctx_, key_file.c_str(), SSL_FILETYPE_PEM) != 1) {
      cannot_load("TLS key", key_file, openssl_reason());
    }
    if (SSL_CTX_check_private_key(ctx_) != 1) {
      std::string reason = "not the key of the certificate ";
      reason.append(cert_file).append(" (").append(openssl_reason()).append(")");
      cannot_load("TLS key", key_file, reason);
    }
  } catch (...) {
    SSL_CTX_free(ctx_);
    throw;
  }
}

TlsContext::~TlsContext() { SSL_CTX_free(ctx_); }

}  // namespace kerf::server::http
