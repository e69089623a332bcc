// The client's side of a connection to kerf-server, for the kerf CLI and kerf-worker alike:
// TLS when a CA is given, and the token sent as `authorization: Bearer TOKEN` with every
// call (by a client interceptor, so no call can forget it).
//
// Where they come from, first found wins:
//   token: the --token-file option; $KERF_TOKEN; the file named by $KERF_TOKEN_FILE.
//   CA:    the --ca option; the file named by $KERF_CA. With one, the channel is TLS and the
//          server's certificate must be signed by it and name the host dialled.
#pragma once

#include <grpcpp/grpcpp.h>

#include <memory>
#include <string>

namespace kerf::channel {

struct ChannelSecurity {
  std::string token;   // empty: none sent
  std::string ca_pem;  // empty: plain TCP
};

// From the options (empty when not given) and the environment. Throws std::runtime_error naming
// the option or variable and the file when a named file cannot be read or is empty.
ChannelSecurity channel_security(const std::string& token_file_option, const std::string& ca_file_option);

// A channel to `target` (HOST:PORT) with `security`.
std::shared_ptr<grpc::Channel> open_channel(const std::string& target, const ChannelSecurity& security,
                                            const grpc::ChannelArguments& arguments);

}  // namespace kerf::channel
