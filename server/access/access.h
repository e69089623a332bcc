// Who may do what on kerf-server: the token file and the check every request goes through.
//
// A token file holds one token a line, `NAME ROLE TOKEN`, with `#` comments and blank lines:
//   alice   submit  6f1c...   submit jobs, cancel her own, read everything
//   viewer  read    93ab...   read only
//   rack-1  worker  c7d0...   lease and run jobs (kerf-worker); nothing else
// A client sends its token as gRPC call metadata `authorization: Bearer TOKEN` (or over HTTP,
// the same header or the dashboard's sign-in cookie). Without a token file every caller is
// let in as the role `open`, and the server binds loopback addresses only (loopback.h).
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace kerf::server {

enum class Role { kRead, kSubmit, kWorker, kOpen };

// What a request asks to do.
enum class Permission {
  kRead,    // Get, List, Watch, GetResult, QueryResults, DownloadArtifact, the dashboard
  kSubmit,  // Submit, Cancel (a submit token cancels its own jobs only: JobManager checks)
  kLease,   // WorkerService: Lease, Report, UploadRecord, Complete, DownloadResumeRecord
};

std::string_view role_name(Role role);
bool role_allows(Role role, Permission permission);

// A caller the check let in: the token's name (empty when there is no token file) and role.
struct Caller {
  std::string name;
  Role role = Role::kOpen;
  // Whether this caller may cancel a job submitted by `owner`: its own; any when the server
  // has no token file, and one without an owner (submitted while the server had none).
  bool may_cancel_job_of(std::string_view owner) const;
};

// Why a request was refused.
enum class Refusal {
  kNone,
  kNoToken,       // no authorization header, or not "Bearer TOKEN"
  kUnknownToken,  // a token that is not in the file
  kForbidden,     // a known token whose role does not allow the request
};

struct AccessDecision {
  Refusal refusal = Refusal::kNone;
  Caller caller;         // when refusal is kNone; the token's name for kForbidden too
  std::string message;   // for the client: what was wrong, never the token itself
};

class Access {
 public:
  // Every caller is let in (no token file).
  Access() = default;
  // Reads a token file. Throws std::runtime_error naming the file and the line (never the
  // token) for a malformed line, an unknown role, a short token or a token given twice, and
  // when the file can be read by every user (it holds secrets: chmod 600 or 640).
  static Access from_file(const std::string& path);
  // The same from text, for tests; `origin` names it in errors.
  static Access from_text(std::string_view text, std::string_view origin);

  bool open() const { return !has_tokens_; }
  std::size_t token_count() const { return entries_.size(); }

  // The check: `authorization` is the header's value as sent ("Bearer TOKEN"), empty when
  // there was none. Every known token is compared, in time independent of where they differ.
  AccessDecision decide(std::string_view authorization, Permission permission) const;
  // The caller a bare token is (the dashboard's sign-in form), or nothing.
  std::optional<Caller> caller_of_token(std::string_view token) const;

  // Tokens must be at least this long: 16 characters of a random base64 or hex string is
  // already beyond guessing over a network.
  static constexpr std::size_t kShortestToken = 16;

 private:
  struct Entry {
    std::string name;
    Role role;
    std::array<std::uint8_t, 32> token_digest;  // SHA-256: the token itself is not kept
  };
  bool has_tokens_ = false;
  std::vector<Entry> entries_;
};

}  // namespace kerf::server
