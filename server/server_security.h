// kerf-server's security set-up from its command line: the token file, the rule that an open
// server (no token file) binds loopback addresses only, and the TLS credentials of its ports.
#pragma once

#include <grpcpp/security/server_credentials.h>

#include <memory>
#include <string>
#include <vector>

#include "access/access.h"
#include "server_options.h"

namespace kerf::server {

// The server's Access: from --token-file, or open. Throws std::runtime_error naming the option
// and the file's defect.
Access load_access(const ServerOptions& options);

// Throws std::runtime_error when an open server is asked to bind an address other computers
// can reach (naming the option and the address, and what to do). Returns the warnings to print
// otherwise: tokens that would cross the network unencrypted.
std::vector<std::string> check_exposure(const ServerOptions& options, const Access& access);

// TLS credentials from --tls-cert and --tls-key, or insecure ones without them. Throws
// std::runtime_error naming a file that cannot be read.
std::shared_ptr<grpc::ServerCredentials> grpc_credentials(const ServerOptions& options);

}  // namespace kerf::server
