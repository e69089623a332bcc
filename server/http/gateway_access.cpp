#include "http/gateway_access.h"

#include "access/refusal_log.h"

namespace kerf::server::http {

std::string cookie_value(const Request& request, std::string_view name) {
  const auto found = request.headers.find("cookie");
  if (found == request.headers.end()) return {};
  std::string_view rest = found->second;
  while (!rest.empty()) {
    const std::size_t end = rest.find(';');
    std::string_view pair = rest.substr(0, end);
    rest = end == std::string_view::npos ? std::string_view() : rest.substr(end + 1);
    while (!pair.empty() && pair.front() == ' ') pair.remove_prefix(1);
    const std::size_t eq = pair.find('=');
    if (eq != std::string_view::npos && pair.substr(0, eq) == name) return std::string(pair.substr(eq + 1));
  }
  return {};
}

AccessDecision decide_http(const Request& request, const Access& access, Sessions& sessions, Permission permission) {
  if (access.open()) return {};
  const auto authorization = request.headers.find("authorization");
  AccessDecision decision;
  if (authorization == request.headers.end()) {
    if (const std::string id = cookie_value(request, kSessionCookie); !id.empty()) {
      if (const std::optional<Caller> caller = sessions.find(id)) {
        // Known: the role decides, as for a token (the session's caller came from one).
        if (role_allows(caller->role, permission)) {
          decision.caller = *caller;
          return decision;
        }
        decision.refusal = Refusal::kForbidden;
        decision.caller = *caller;
        decision.message = "'" + caller->name + "' has the role " + std::string(role_name(caller->role)) +
                           ", which may not do this";
      } else {
        decision.refusal = Refusal::kUnknownToken;
        decision.message = "the session has ended: sign in again";
      }
    } else {
      decision = access.decide("", permission);
    }
  } else {
    decision = access.decide(authorization->second, permission);
  }
  if (decision.refusal != Refusal::kNone) {
    std::string what = request.method;
    what.append(" ").append(request.path);
    log_refusal(what, request.peer, decision.message);
  }
  return decision;
}

bool same_origin(const Request& request) {
  const auto origin = request.headers.find("origin");
  if (origin == request.headers.end()) return true;
  const auto host = request.headers.find("host");
  if (host == request.headers.end()) return false;
  const std::string& o = origin->second;
  const std::size_t scheme_end = o.find("://");
  return scheme_end != std::string::npos && o.substr(scheme_end + 3) == host->second;
}

std::string session_cookie(const std::string& id, bool secure, double max_age_s) {
  std::string cookie = kSessionCookie;
  cookie.append("=").append(id).append("; Path=/; HttpOnly; SameSite=Strict");
  if (max_age_s >= 0) cookie.append("; Max-Age=").append(std::to_string(static_cast<long long>(max_age_s)));
  if (secure) cookie.append("; Secure");
  return cookie;
}

}  // namespace kerf::server::http
