#include "access/access.h"

#include <openssl/crypto.h>
#include <sys/stat.h>

#include <fstream>
#include <sstream>
#include <stdexcept>

#include "store/sha256.h"

namespace kerf::server {

namespace {

std::optional<Role> role_named(std::string_view name) {
  if (name == "read") return Role::kRead;
  if (name == "submit") return Role::kSubmit;
  if (name == "worker") return Role::kWorker;
  return std::nullopt;
}

// A token travels in an HTTP header and a cookie: visible ASCII, no separators that would
// need quoting there.
bool token_characters_ok(std::string_view token) {
  for (const char c : token) {
    if (c <= ' ' || c > '~' || c == ';' || c == ',' || c == '"' || c == '\\') return false;
  }
  return true;
}

bool name_characters_ok(std::string_view name) {
  if (name.empty() || name.size() > 64) return false;
  for (const char c : name) {
    const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '-' ||
                    c == '_' || c == '.' || c == '@';
    if (!ok) return false;
  }
  return true;
}

[[noreturn]] void bad_line(std::string_view origin, int line, const std::string& why) {
  std::string message(origin);
  message.append(":").append(std::to_string(line)).append(": ").append(why);
  throw std::runtime_error(message);
}

}  // namespace

std::string_view role_name(Role role) {
  switch (role) {
    case Role::kRead: return "read";
    case Role::kSubmit: return "submit";
    case Role::kWorker: return "worker";
    case Role::kOpen: return "open";
  }
  return "unknown";
}

bool role_allows(Role role, Permission permission) {
  switch (role) {
    case Role::kOpen: return true;
    case Role::kSubmit: return permission == Permission::kRead || permission == Permission::kSubmit;
    case Role::kRead: return permission == Permission::kRead;
    case Role::kWorker: return permission == Permission::kLease;  // a worker's token reads nothing
  }
  return false;
}

bool Caller::may_cancel_job_of(std::string_view owner) const {
  // A job from before the server had tokens has no owner: any submit token may cancel it.
  return role == Role::kOpen || owner.empty() || owner == name;
}

Access Access::from_file(const std::string& path) {
  struct stat status{};
  if (::stat(path.c_str(), &status) != 0) throw std::runtime_error(path + ": cannot read it");
  if ((status.st_mode & S_IROTH) != 0) {
    throw std::runtime_error(path + ": every user of this machine can read it, and it holds tokens: chmod 600 (or 640)");
  }
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot read it");
  std::ostringstream text;
  text << in.rdbuf();
  return from_text(text.str(), path);
}

Access Access::from_text(std::string_view text, std::string_view origin) {
  Access access;
  access.has_tokens_ = true;
  std::istringstream lines{std::string(text)};
  std::string line;
  for (int number = 1; std::getline(lines, line); ++number) {
    if (const std::size_t hash = line.find('#'); hash != std::string::npos) line.erase(hash);
    std::istringstream fields(line);
    std::string name, role, token, extra;
    if (!(fields >> name)) continue;  // blank or a comment
    if (!(fields >> role >> token) || (fields >> extra)) {
      bad_line(origin, number, "expected three fields, NAME ROLE TOKEN (role: submit, read or worker)");
    }
    if (!name_characters_ok(name)) {
      bad_line(origin, number, "the name must be 1 to 64 letters, digits or . _ - @");
    }
    const std::optional<Role> parsed = role_named(role);
    if (!parsed) bad_line(origin, number, "role '" + role.substr(0, 16) + "' is not one of submit, read, worker");
    if (token.size() < kShortestToken) {
      bad_line(origin, number,
               "the token is " + std::to_string(token.size()) + " characters; it must have at least " +
                   std::to_string(kShortestToken) + " (e.g. openssl rand -hex 24)");
    }
    if (!token_characters_ok(token)) {
      bad_line(origin, number, "the token must be visible ASCII without ; , \" or \\");
    }
    Entry entry{name, *parsed, store::sha256(token)};
    for (const Entry& other : access.entries_) {
      if (other.token_digest == entry.token_digest) {
        bad_line(origin, number, "this token is also " + other.name + "'s: every token must be its own");
      }
    }
    access.entries_.push_back(std::move(entry));
  }
  if (access.entries_.empty()) {
    throw std::runtime_error(std::string(origin) + ": no tokens in it (lines of NAME ROLE TOKEN)");
  }
  return access;
}

std::optional<Caller> Access::caller_of_token(std::string_view token) const {
  if (!has_tokens_) return Caller{};
  const std::array<std::uint8_t, 32> digest = store::sha256(token);
  const Entry* found = nullptr;
  // Every entry is compared, and each comparison takes the same time: the answer's timing says
  // nothing of how close a guess came.
  for (const Entry& entry : entries_) {
    if (CRYPTO_memcmp(entry.token_digest.data(), digest.data(), digest.size()) == 0) found = &entry;
  }
  if (found == nullptr) return std::nullopt;
  return Caller{found->name, found->role};
}

AccessDecision Access::decide(std::string_view authorization, Permission permission) const {
  AccessDecision decision;
  if (!has_tokens_) return decision;  // open: every caller is Caller{} with Role::kOpen
  constexpr std::string_view kScheme = "Bearer ";
  if (authorization.size() <= kScheme.size() || authorization.substr(0, kScheme.size()) != kScheme) {
    decision.refusal = Refusal::kNoToken;
    decision.message = "this server asks for a token: set KERF_TOKEN (or --token-file), or sign in on the dashboard";
    return decision;
  }
  const std::optional<Caller> caller = caller_of_token(authorization.substr(kScheme.size()));
  if (!caller) {
    decision.refusal = Refusal::kUnknownToken;
    decision.message = "the token is not one this server knows";
    return decision;
  }
  decision.caller = *caller;
  if (!role_allows(caller->role, permission)) {
    decision.refusal = Refusal::kForbidden;
    decision.message = "token '" + caller->name + "' has the role " + std::string(role_name(caller->role)) +
                       ", which may not " +
                       (permission == Permission::kLease    ? std::string("lease jobs (that takes a worker token)")
                        : permission == Permission::kSubmit ? std::string("submit or cancel (that takes a submit token)")
                                                            : std::string("read jobs (a worker token only runs them)"));
  }
  return decision;
}

}  // namespace kerf::server
