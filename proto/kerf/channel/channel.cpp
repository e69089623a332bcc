#include "kerf/channel/channel.h"

#include <grpcpp/support/client_interceptor.h>

#include <cstdlib>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <vector>

namespace kerf::channel {

namespace {

std::string read_whole(const std::string& from, const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(from + " " + path + ": cannot read it");
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

// A token file holds the token on its first line; the line's end and spaces around are not
// part of it.
std::string token_in_file(const std::string& from, const std::string& path) {
  std::string text = read_whole(from, path);
  text = text.substr(0, text.find('\n'));
  const std::size_t begin = text.find_first_not_of(" \t\r");
  const std::size_t end = text.find_last_not_of(" \t\r");
  if (begin == std::string::npos) throw std::runtime_error(from + " " + path + ": its first line is empty");
  return text.substr(begin, end - begin + 1);
}

std::string environment(const char* name) {
  const char* value = std::getenv(name);
  return value == nullptr ? std::string() : std::string(value);
}

class BearerToken final : public grpc::experimental::Interceptor {
 public:
  explicit BearerToken(const std::string& header) : header_(header) {}
  void Intercept(grpc::experimental::InterceptorBatchMethods* methods) override {
    if (methods->QueryInterceptionHookPoint(grpc::experimental::InterceptionHookPoints::PRE_SEND_INITIAL_METADATA)) {
      methods->GetSendInitialMetadata()->insert({"authorization", header_});
    }
    methods->Proceed();
  }

 private:
  const std::string& header_;  // owned by the factory, which outlives every call of its channel
};

class BearerTokenFactory final : public grpc::experimental::ClientInterceptorFactoryInterface {
 public:
  explicit BearerTokenFactory(const std::string& token) : header_("Bearer " + token) {}
  grpc::experimental::Interceptor* CreateClientInterceptor(grpc::experimental::ClientRpcInfo*) override {
    return new BearerToken(header_);
  }

 private:
  std::string header_;
};

}  // namespace

ChannelSecurity channel_security(const std::string& token_file_option, const std::string& ca_file_option) {
  ChannelSecurity security;
  if (!token_file_option.empty()) {
    security.token = token_in_file("--token-file", token_file_option);
  } else if (std::string token = environment("KERF_TOKEN"); !token.empty()) {
    security.token = std::move(token);
  } else if (std::string file = environment("KERF_TOKEN_FILE"); !file.empty()) {
    security.token = token_in_file("KERF_TOKEN_FILE", file);
  }
  if (!ca_file_option.empty()) {
    security.ca_pem = read_whole("--ca", ca_file_option);
  } else if (std::string file = environment("KERF_CA"); !file.empty()) {
    security.ca_pem = read_whole("KERF_CA", file);
  }
  return security;
}

std::shared_ptr<grpc::Channel> open_channel(const std::string& target, const ChannelSecurity& security,
                                            const grpc::ChannelArguments& arguments) {
  std::shared_ptr<grpc::ChannelCredentials> credentials = grpc::InsecureChannelCredentials();
  if (!security.ca_pem.empty()) {
    grpc::SslCredentialsOptions ssl;
    ssl.pem_root_certs = security.ca_pem;
    credentials = grpc::SslCredentials(ssl);
  }
  std::vector<std::unique_ptr<grpc::experimental::ClientInterceptorFactoryInterface>> interceptors;
  if (!security.token.empty()) interceptors.push_back(std::make_unique<BearerTokenFactory>(security.token));
  return grpc::experimental::CreateCustomChannelWithInterceptors(target, credentials, arguments,
                                                                 std::move(interceptors));
}

}  // namespace kerf::channel
