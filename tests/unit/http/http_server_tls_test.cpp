// The gateway's HTTP server with TLS, over loopback: a certificate authority and a server
// certificate for 127.0.0.1 and localhost are made here with OpenSSL, and an OpenSSL client
// that verifies the certificate and the host name talks to the server.
#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <openssl/err.h>
#include <openssl/evp.h>
#include <openssl/pem.h>
#include <openssl/ssl.h>
#include <openssl/x509.h>
#include <openssl/x509v3.h>
#include <sys/socket.h>
#include <unistd.h>

#include <chrono>
#include <condition_variable>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <memory>
#include <mutex>
#include <stdexcept>
#include <string>
#include <thread>

#include "http/http_server.h"
#include "http_test_support.h"

namespace kerf::server::http {
namespace {

using namespace testing_support;

namespace fs = std::filesystem;

struct KeyFree {
  void operator()(EVP_PKEY* key) const { EVP_PKEY_free(key); }
};
struct CertFree {
  void operator()(X509* cert) const { X509_free(cert); }
};
using Key = std::unique_ptr<EVP_PKEY, KeyFree>;
using Cert = std::unique_ptr<X509, CertFree>;

Key new_key() {
  Key key(EVP_EC_gen("P-256"));
  if (!key) throw std::runtime_error("cannot make a key");
  return key;
}

void add_extension(X509* cert, X509* issuer, int nid, const char* value) {
  X509V3_CTX ctx;
  X509V3_set_ctx_nodb(&ctx);
  X509V3_set_ctx(&ctx, issuer, cert, nullptr, nullptr, 0);
  X509_EXTENSION* extension = X509V3_EXT_conf_nid(nullptr, &ctx, nid, value);
  if (extension == nullptr) throw std::runtime_error("cannot make an extension");
  X509_add_ext(cert, extension, -1);
  X509_EXTENSION_free(extension);
}

// A certificate for `key` named `common_name`, signed by `issuer_key` (and self-signed when
// `issuer` is null): a CA's, or a server's for 127.0.0.1 and localhost.
Cert new_cert(EVP_PKEY* key, const char* common_name, X509* issuer, EVP_PKEY* issuer_key, bool ca) {
  Cert cert(X509_new());
  X509_set_version(cert.get(), 2);
  static long serial = 1;
  ASN1_INTEGER_set(X509_get_serialNumber(cert.get()), serial++);
  X509_gmtime_adj(X509_getm_notBefore(cert.get()), -60);
  X509_gmtime_adj(X509_getm_notAfter(cert.get()), 24L * 3600);
  X509_NAME* name = X509_get_subject_name(cert.get());
  X509_NAME_add_entry_by_txt(name, "CN", MBSTRING_ASC, reinterpret_cast<const unsigned char*>(common_name), -1, -1, 0);
  X509_set_issuer_name(cert.get(), issuer != nullptr ? X509_get_subject_name(issuer) : name);
  X509_set_pubkey(cert.get(), key);
  X509* signer = issuer != nullptr ? issuer : cert.get();
  if (ca) {
    add_extension(cert.get(), signer, NID_basic_constraints, "critical,CA:TRUE");
    add_extension(cert.get(), signer, NID_key_usage, "critical,keyCertSign,cRLSign");
  } else {
    add_extension(cert.get(), signer, NID_basic_constraints, "critical,CA:FALSE");
    add_extension(cert.get(), signer, NID_subject_alt_name, "IP:127.0.0.1,DNS:localhost");
    add_extension(cert.get(), signer, NID_ext_key_usage, "serverAuth");
  }
  if (X509_sign(cert.get(), issuer_key, EVP_sha256()) == 0) throw std::runtime_error("cannot sign");
  return cert;
}

void write_pem(const fs::path& path, EVP_PKEY* key, X509* cert) {
  FILE* file = std::fopen(path.c_str(), "w");
  if (file == nullptr) throw std::runtime_error("cannot write " + path.string());
  if (key != nullptr) PEM_write_PrivateKey(file, key, nullptr, nullptr, 0, nullptr, nullptr);
  if (cert != nullptr) PEM_write_X509(file, cert);
  std::fclose(file);
}

// A CA, a server certificate it signed (server.pem, server.key), and a second CA that signed
// nothing of the server's; in a directory of their own, removed at the end.
struct Pki {
  fs::path dir;
  Key ca_key = new_key(), other_ca_key = new_key(), server_key = new_key(), stranger_key = new_key();
  Cert ca = new_cert(ca_key.get(), "kerf test CA", nullptr, ca_key.get(), true);
  Cert other_ca = new_cert(other_ca_key.get(), "another CA", nullptr, other_ca_key.get(), true);
  Cert server = new_cert(server_key.get(), "kerf test server", ca.get(), ca_key.get(), false);

  Pki() {
    std::string pattern = (fs::temp_directory_path() / "kerf-http-tls-XXXXXX").string();
    if (mkdtemp(pattern.data()) == nullptr) throw std::runtime_error("cannot make a directory");
    dir = pattern;
    write_pem(cert_file(), nullptr, server.get());
    write_pem(key_file(), server_key.get(), nullptr);
    write_pem(dir / "stranger.key", stranger_key.get(), nullptr);
  }
  ~Pki() { fs::remove_all(dir); }

  std::string cert_file() const { return (dir / "server.pem").string(); }
  std::string key_file() const { return (dir / "server.key").string(); }

  Server::Options options() const {
    Server::Options o;
    o.tls_cert_file = cert_file();
    o.tls_key_file = key_file();
    return o;
  }
};


// What a TLS client saw: whether its handshake (with verification) succeeded, why not, the
// answer, and whether the server ended it with close_notify.
struct TlsExchange {
  bool connected = false;
  long verify_result = X509_V_OK;
  std::string answer;
  bool clean_end = false;
};

// Connects to 127.0.0.1:port trusting only `trusted`, and checking that the certificate is
// for `host` (a name, or an IP address), then sends `request` and reads the answer.
TlsExchange tls_exchange(int port, X509* trusted, const std::string& host, const std::string& request) {
  std::signal(SIGPIPE, SIG_IGN);  // a write to a server that has hung up is only an error
  TlsExchange out;
  SSL_CTX* ctx = SSL_CTX_new(TLS_client_method());
  X509_STORE_add_cert(SSL_CTX_get_cert_store(ctx), trusted);
  SSL_CTX_set_verify(ctx, SSL_VERIFY_PEER, nullptr);
  const int fd = connect_to(port);
  SSL* ssl = SSL_new(ctx);
  SSL_set_fd(ssl, fd);
  in_addr ip{};
  if (inet_pton(AF_INET, host.c_str(), &ip) == 1) {
    X509_VERIFY_PARAM_set1_ip_asc(SSL_get0_param(ssl), host.c_str());
  } else {
    SSL_set_tlsext_host_name(ssl, host.c_str());
    SSL_set1_host(ssl, host.c_str());
  }
  out.connected = SSL_connect(ssl) == 1;
  out.verify_result = SSL_get_verify_result(ssl);
  if (out.connected) {
    SSL_write(ssl, request.data(), static_cast<int>(request.size()));
    char buffer[4096];
    int got;
    while ((got = SSL_read(ssl, buffer, sizeof buffer)) > 0) out.answer.append(buffer, static_cast<std::size_t>(got));
    out.clean_end = SSL_get_error(ssl, got) == SSL_ERROR_ZERO_RETURN;
  }
  ERR_clear_error();
  SSL_free(ssl);
  close(fd);
  SSL_CTX_free(ctx);
  return out;
}




TEST(HttpServerTls, AnswersAClientThatVerifiesTheCertificateAndTheHostName) {
  Pki pki;
  Server server("127.0.0.1:0", echo, pki.options());
  EXPECT_TRUE(server.tls());
  server.start();
  for (const std::string host : {"localhost", "127.0.0.1"}) {
    const TlsExchange got =
        tls_exchange(server.port(), pki.ca.get(), host, "POST /hello HTTP/1.1\r\nContent-Length: 5\r\n\r\nthere");
    ASSERT_TRUE(got.connected) << host << ": " << X509_verify_cert_error_string(got.verify_result);
    EXPECT_EQ(got.verify_result, X509_V_OK);
    EXPECT_EQ(status_line(got.answer), "HTTP/1.1 200 OK") << got.answer;
    EXPECT_EQ(body_of(got.answer), "POST /hello there");
    EXPECT_TRUE(got.clean_end) << "the answer ends with close_notify";
  }
  EXPECT_FALSE(Server("127.0.0.1:0", echo).tls());
}

TEST(HttpServerTls, AClientThatDoesNotTrustTheCaOrAsksForAnotherNameFailsVerification) {
  Pki pki;
  Server server("127.0.0.1:0", echo, pki.options());
  server.start();
  const std::string request = "GET / HTTP/1.1\r\n\r\n";
  const TlsExchange untrusting = tls_exchange(server.port(), pki.other_ca.get(), "localhost", request);
  EXPECT_FALSE(untrusting.connected);
  EXPECT_EQ(untrusting.verify_result, X509_V_ERR_UNABLE_TO_GET_ISSUER_CERT_LOCALLY)
      << X509_verify_cert_error_string(untrusting.verify_result);
  const TlsExchange elsewhere = tls_exchange(server.port(), pki.ca.get(), "kerf.example.org", request);
  EXPECT_FALSE(elsewhere.connected);
  EXPECT_EQ(elsewhere.verify_result, X509_V_ERR_HOSTNAME_MISMATCH)
      << X509_verify_cert_error_string(elsewhere.verify_result);
  // Neither costs the server anything.
  EXPECT_EQ(body_of(tls_exchange(server.port(), pki.ca.get(), "localhost", request).answer), "GET /");
}

TEST(HttpServerTls, APlainHttpClientIsClosedWithoutAnAnswerAndTheServerGoesOn) {
  Pki pki;
  Server::Options options = pki.options();
  options.head_deadline_ms = 500;
  Server server("127.0.0.1:0", echo, options);
  server.start();
  const int fd = connect_to(server.port());
  const std::string plain = "GET / HTTP/1.1\r\n\r\n";
  send(fd, plain.data(), plain.size(), MSG_NOSIGNAL);
  char buffer[256];
  EXPECT_LE(recv(fd, buffer, sizeof buffer, 0), 0);  // closed, nothing said
  close(fd);
  // One that says nothing at all is closed at the deadline, its handshake never begun.
  const auto before = std::chrono::steady_clock::now();
  const int silent = connect_to(server.port());
  EXPECT_LE(recv(silent, buffer, sizeof buffer, 0), 0);
  EXPECT_LT(std::chrono::steady_clock::now() - before, std::chrono::seconds(5));
  close(silent);
  EXPECT_EQ(body_of(tls_exchange(server.port(), pki.ca.get(), "localhost", plain).answer), "GET /");
}

TEST(HttpServerTls, OneConnectionOverTheCapIsAnswered503OverTls) {
  Pki pki;
  std::mutex mutex;
  std::condition_variable changed;
  bool inside = false, open = false;
  Server::Options options = pki.options();
  options.max_connections = 1;
  Server server("127.0.0.1:0", [&](const Request& r, Connection& c) {
    std::unique_lock lock(mutex);
    inside = true;
    changed.notify_all();
    changed.wait(lock, [&] { return open; });
    lock.unlock();
    send_response(c, r, 200, "text/plain", "done");
  }, options);
  server.start();
  TlsExchange first;
  std::thread holder([&] { first = tls_exchange(server.port(), pki.ca.get(), "localhost", "GET / HTTP/1.1\r\n\r\n"); });
  {
    std::unique_lock lock(mutex);
    ASSERT_TRUE(changed.wait_for(lock, std::chrono::seconds(10), [&] { return inside; }));
  }
  const TlsExchange second = tls_exchange(server.port(), pki.ca.get(), "localhost", "GET / HTTP/1.1\r\n\r\n");
  {
    std::lock_guard lock(mutex);
    open = true;
    changed.notify_all();
  }
  holder.join();
  ASSERT_TRUE(second.connected);
  EXPECT_EQ(status_line(second.answer), "HTTP/1.1 503 Service Unavailable") << second.answer;
  EXPECT_NE(body_of(second.answer).find("too many connections"), std::string::npos) << second.answer;
  EXPECT_EQ(body_of(first.answer), "done");
}

TEST(HttpServerTls, ACertificateOrKeyItCannotUseIsAnErrorNamingTheFile) {
  Pki pki;
  const auto error_of = [](const Server::Options& options) -> std::string {
    try {
      Server server("127.0.0.1:0", echo, options);
    } catch (const std::runtime_error& e) {
      return e.what();
    }
    return "accepted";
  };
  Server::Options options = pki.options();

  const std::string garbage = (pki.dir / "garbage.key").string();
  std::ofstream(garbage) << "not a key\n";
  options.tls_key_file = garbage;
  std::string error = error_of(options);
  EXPECT_NE(error.find("TLS key " + garbage + ": "), std::string::npos) << error;
  EXPECT_GT(error.size(), ("TLS key " + garbage + ": ").size()) << "with OpenSSL's reason";

  options.tls_key_file = (pki.dir / "stranger.key").string();  // a good key, but not the certificate's
  error = error_of(options);
  EXPECT_NE(error.find("TLS key " + options.tls_key_file), std::string::npos) << error;

  options = pki.options();
  options.tls_cert_file = (pki.dir / "absent.pem").string();
  error = error_of(options);
  EXPECT_NE(error.find("TLS certificate " + options.tls_cert_file + ": No such file or directory"), std::string::npos) << error;

  options = pki.options();
  options.tls_key_file.clear();
  EXPECT_NE(error_of(options).find("both a certificate file and its key file"), std::string::npos);
}

}  // namespace
}  // namespace kerf::server::http
