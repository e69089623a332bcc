// kerf: the command-line client of kerf-server. Parses the command line, then hands it to
// the verb's function (commands_*.cpp); every exit code is one of exit_codes.h.
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>
#include <vector>

#include "commands.h"
#include "error_report.h"
#include "options.h"
#include "usage.h"

namespace {

using namespace kerf::client;

int dispatch(const Command& command) {
  switch (*command.verb) {
    case Verb::kSubmit: return run_submit(command);
    case Verb::kWatch: return run_watch(command);
    case Verb::kResult: return run_result(command);
    case Verb::kList: return run_list(command);
    case Verb::kCancel: return run_cancel(command);
    case Verb::kQuery: return run_query(command);
    case Verb::kDownload: return run_download(command);
  }
  return kExitOther;
}

}  // namespace

int main(int argc, char** argv) {
  const std::vector<std::string> args(argv + 1, argv + argc);
  const char* env_server = std::getenv("KERF_SERVER");
  Command command;
  try {
    command = parse_command_line(args, env_server ? std::optional<std::string>(env_server)
                                                  : std::nullopt);
  } catch (const CommandLineError& error) {
    const std::string where = error.verb() ? std::string(verb_name(*error.verb())) : "usage";
    std::fprintf(stderr, "%s\n\n", error_line(where, error.what()).c_str());
    std::fputs(std::string(usage_text(error.verb())).c_str(), stderr);
    return kExitUsage;
  }
  if (command.help) {
    std::fputs(std::string(usage_text(command.verb)).c_str(), stdout);
    return kExitOk;
  }
  try {
    return dispatch(command);
  } catch (const std::exception& error) {
    return report_error(verb_name(*command.verb), error.what(), kExitOther);
  }
}
