// The access check of a gRPC call: its `authorization` metadata against the server's tokens.
#pragma once

#include <grpcpp/server_context.h>

#include <string_view>

#include "access/access.h"

namespace kerf::server {

// The caller, when `access` lets it do `permission`; else throws ServiceError
// (kUnauthenticated for no token or an unknown one, kPermissionDenied for a role that does not
// allow it) after logging the refusal with the call's peer. `method` names the call in the log.
Caller authorize(const grpc::ServerContextBase& context, const Access& access, Permission permission,
                 std::string_view method);

}  // namespace kerf::server
