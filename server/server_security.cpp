#include "server_security.h"

#include <grpcpp/security/server_credentials.h>

#include <fstream>
#include <sstream>
#include <stdexcept>

#include "access/loopback.h"

namespace kerf::server {

namespace {

std::string read_pem(const std::string& option, const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(option + " " + path + ": cannot read it");
  std::ostringstream text;
  text << in.rdbuf();
  if (text.str().find("-----BEGIN ") == std::string::npos) {
    throw std::runtime_error(option + " " + path + ": not a PEM file (no -----BEGIN line)");
  }
  return text.str();
}

struct ListenAddress {
  const char* option;
  const std::string& address;
};

}  // namespace

Access load_access(const ServerOptions& options) {
  if (options.token_file.empty()) return Access{};
  try {
    return Access::from_file(options.token_file);
  } catch (const std::exception& e) {
    throw std::runtime_error(std::string("--token-file ") + e.what());
  }
}

std::vector<std::string> check_exposure(const ServerOptions& options, const Access& access) {
  const ListenAddress addresses[] = {
      {"--listen", options.listen}, {"--worker-listen", options.worker_listen}, {"--http", options.http_listen}};
  std::vector<std::string> warnings;
  for (const ListenAddress& a : addresses) {
    if (a.address.empty() || is_loopback_listen_address(a.address)) continue;
    if (access.open()) {
      throw std::runtime_error(std::string(a.option) + " " + a.address +
                               ": not a loopback address, and without --token-file anyone who reaches it could "
                               "submit, cancel and lease jobs; give --token-file FILE (docs/security.md), or "
                               "listen on 127.0.0.1");
    }
    if (options.tls_cert_file.empty()) {
      warnings.push_back(std::string(a.option) + " " + a.address +
                         ": tokens cross the network unencrypted there; give --tls-cert and --tls-key");
    }
  }
  return warnings;
}

std::shared_ptr<grpc::ServerCredentials> grpc_credentials(const ServerOptions& options) {
  if (options.tls_cert_file.empty()) return grpc::InsecureServerCredentials();
  grpc::SslServerCredentialsOptions ssl;
  ssl.pem_key_cert_pairs.push_back(
      {read_pem("--tls-key", options.tls_key_file), read_pem("--tls-cert", options.tls_cert_file)});
  // Clients are not asked for certificates: they prove who they are with tokens.
  ssl.client_certificate_request = GRPC_SSL_DONT_REQUEST_CLIENT_CERTIFICATE;
  return grpc::SslServerCredentials(ssl);
}

}  // namespace kerf::server
