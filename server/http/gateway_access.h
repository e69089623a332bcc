// The access check of an HTTP request: who it is (a Bearer token in its Authorization header,
// as over gRPC, else the dashboard's session cookie) and whether a browser's POST comes from
// the dashboard's own page.
#pragma once

#include <string>
#include <string_view>

#include "access/access.h"
#include "http/http_request.h"
#include "http/sessions.h"

namespace kerf::server::http {

inline constexpr char kSessionCookie[] = "kerf_session";

// The value of cookie `name` in the request's Cookie header, or empty.
std::string cookie_value(const Request& request, std::string_view name);

// The decision for `request` to do `permission` (Access::decide, with the session cookie as a
// second way in). A refusal is logged with the request's peer.
AccessDecision decide_http(const Request& request, const Access& access, Sessions& sessions, Permission permission);

// False for a request a browser sent from another site's page: its Origin header names
// another host than the Host it was sent to. A request without Origin (a script) passes; with
// the session cookie SameSite=Strict this keeps other sites from submitting in a user's name.
bool same_origin(const Request& request);

// The Set-Cookie value that opens a session (max_age_s < 0: the browser keeps it until it
// closes, and the server ends it after Sessions::kIdleS unused) or ends one (0).
std::string session_cookie(const std::string& id, bool secure, double max_age_s);

}  // namespace kerf::server::http
