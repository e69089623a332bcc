// The command line of kerf, parsed into one value (no network, no files), so that every verb's
// options are tested without a server. parse_command_line throws CommandLineError for anything
// it does not understand; main prints the message and the verb's usage and exits 2.
#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "kerf/v1/service.pb.h"
#include "option_values.h"

namespace kerf::client {

inline constexpr std::string_view kDefaultServer = "127.0.0.1:50051";

enum class Verb { kSubmit, kWatch, kResult, kList, kCancel, kQuery, kDownload };

enum class OutputFormat { kText, kJson, kCsv };

struct SubmitOptions {
  std::string scene_path;               // "-": standard input
  std::vector<std::string> overrides;   // --set, sent as written; the server validates them
  bool watch = false;
  bool skip_cache = false;              // --no-cache
  std::int32_t priority = 0;
  std::map<std::string, std::string> labels;
  double snapshot_interval_s = 0.0;     // --snapshots; 0: none
};

struct ListOptions {
  std::vector<kerf::v1::JobState::Value> states;
  std::map<std::string, std::string> labels;
  std::int32_t limit = 100;             // the newest N jobs; 0: every job (page by page)
};

struct QueryOptions {
  std::vector<RangeSpec> ranges;
  std::vector<std::string> grits;
  std::string model_version;            // "": the server's own; "*": every version
  std::int32_t limit = 0;               // the newest N rows; 0: every row (page by page)
};

struct Command {
  std::string server;                   // --server, else $KERF_SERVER, else kDefaultServer
  std::string token_file;               // --token-file; else $KERF_TOKEN, $KERF_TOKEN_FILE
  std::string ca_file;                  // --ca (TLS); else $KERF_CA; none: plain TCP
  std::optional<Verb> verb;             // none: `kerf --help`
  bool help = false;
  OutputFormat format = OutputFormat::kText;
  std::string job_id;                   // watch, result, cancel, download
  std::string out_path;                 // download --out; default <JOB>.h5
  SubmitOptions submit;
  ListOptions list;
  QueryOptions query;
};

// What parse_command_line throws: the mistake and the verb it concerns (none: the part
// before the verb), whose usage main prints.
class CommandLineError : public UsageError {
 public:
  CommandLineError(const UsageError& error, std::optional<Verb> verb)
      : UsageError(error), verb_(verb) {}
  std::optional<Verb> verb() const { return verb_; }

 private:
  std::optional<Verb> verb_;
};

// `args` are argv[1..]; `env_server` is $KERF_SERVER (nullopt or empty when unset).
Command parse_command_line(const std::vector<std::string>& args,
                           std::optional<std::string> env_server);

// "submit", ...; and back (nullopt for an unknown name).
std::string_view verb_name(Verb verb);
std::optional<Verb> verb_from_name(std::string_view name);

}  // namespace kerf::client
