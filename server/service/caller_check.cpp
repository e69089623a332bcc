#include "service/caller_check.h"

#include "access/refusal_log.h"
#include "service/service_error.h"

namespace kerf::server {

Caller authorize(const grpc::ServerContextBase& context, const Access& access, Permission permission,
                 std::string_view method) {
  if (access.open()) return Caller{};
  std::string_view authorization;
  const auto& metadata = context.client_metadata();
  if (const auto found = metadata.find("authorization"); found != metadata.end()) {
    authorization = std::string_view(found->second.data(), found->second.size());
  }
  AccessDecision decision = access.decide(authorization, permission);
  if (decision.refusal == Refusal::kNone) return std::move(decision.caller);
  log_refusal(method, context.peer(), decision.message);
  throw ServiceError(decision.refusal == Refusal::kForbidden ? ErrorKind::kPermissionDenied
                                                            : ErrorKind::kUnauthenticated,
                     decision.message);
}

}  // namespace kerf::server
