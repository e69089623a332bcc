#include "options.h"

#include <functional>
#include <limits>

namespace kerf::client {

namespace {

constexpr std::int64_t kInt32Max = std::numeric_limits<std::int32_t>::max();
constexpr std::int64_t kInt32Min = std::numeric_limits<std::int32_t>::min();

// One option of a verb. A flag's `apply` gets an empty value.
struct OptionSpec {
  std::string_view name;
  bool takes_value;
  std::function<void(std::string_view)> apply;
};

std::string quoted(std::string_view s) {
  std::string out = "'";
  out.append(s).append("'");
  return out;
}

void add_label(std::map<std::string, std::string>& labels, std::string_view text) {
  auto [key, value] = parse_key_value("--label", text);
  if (labels.count(key) != 0) throw UsageError("--label " + quoted(key) + " is given twice");
  labels.emplace(std::move(key), std::move(value));
}

void set_format(Command& command, OutputFormat format) {
  if (command.format != OutputFormat::kText && command.format != format) {
    throw UsageError("--json and --csv exclude each other");
  }
  command.format = format;
}

// Reads the verb's options and returns its positional arguments. `--` ends the options;
// "-" alone is a positional (standard input). -h/--help set command.help.
std::vector<std::string> parse_verb_arguments(const std::vector<std::string>& args, size_t first,
                                              const std::vector<OptionSpec>& specs,
                                              Command& command) {
  std::vector<std::string> positionals;
  bool options_ended = false;
  for (size_t i = first; i < args.size(); ++i) {
    const std::string& arg = args[i];
    if (options_ended || arg.size() < 2 || arg[0] != '-') {
      positionals.push_back(arg);
      continue;
    }
    if (arg == "--") {
      options_ended = true;
      continue;
    }
    if (arg == "-h" || arg == "--help") {
      command.help = true;
      continue;
    }
    std::string_view name = arg;
    std::optional<std::string_view> inline_value;
    if (const size_t eq = name.find('='); name.starts_with("--") && eq != std::string_view::npos) {
      inline_value = name.substr(eq + 1);
      name = name.substr(0, eq);
    }
    const OptionSpec* spec = nullptr;
    for (const OptionSpec& candidate : specs) {
      if (candidate.name == name) spec = &candidate;
    }
    if (spec == nullptr) throw UsageError("unknown option " + quoted(name));
    if (!spec->takes_value) {
      if (inline_value) throw UsageError(std::string(name) + " takes no value");
      spec->apply({});
      continue;
    }
    if (inline_value) {
      spec->apply(*inline_value);
    } else if (i + 1 < args.size()) {
      spec->apply(args[++i]);
    } else {
      throw UsageError(std::string(name) + " needs a value");
    }
  }
  return positionals;
}

std::string one_positional(const std::vector<std::string>& positionals, std::string_view what) {
  if (positionals.empty()) throw UsageError("missing " + std::string(what));
  if (positionals.size() > 1) throw UsageError("unexpected argument " + quoted(positionals[1]));
  if (positionals[0].empty()) throw UsageError(std::string(what) + " is empty");
  return positionals[0];
}

void no_positionals(const std::vector<std::string>& positionals) {
  if (!positionals.empty()) throw UsageError("unexpected argument " + quoted(positionals[0]));
}

std::int32_t parse_limit(std::string_view text) {
  return static_cast<std::int32_t>(parse_integer("--limit", text, 0, kInt32Max));
}

void parse_verb(Verb verb, const std::vector<std::string>& args, size_t first, Command& c) {
  const OptionSpec json{"--json", false, [&c](std::string_view) { set_format(c, OutputFormat::kJson); }};
  std::vector<OptionSpec> specs;
  std::string_view positional;  // what the one positional is; empty: none
  switch (verb) {
    case Verb::kSubmit:
      positional = "SCENE.json";
      specs = {
          json,
          {"--set", true,
           [&c](std::string_view v) {
             parse_key_value("--set", v);  // the form only; the server checks key and value
             c.submit.overrides.emplace_back(v);
           }},
          {"--watch", false, [&c](std::string_view) { c.submit.watch = true; }},
          {"--no-cache", false, [&c](std::string_view) { c.submit.skip_cache = true; }},
          {"--priority", true,
           [&c](std::string_view v) {
             c.submit.priority =
                 static_cast<std::int32_t>(parse_integer("--priority", v, kInt32Min, kInt32Max));
           }},
          {"--label", true, [&c](std::string_view v) { add_label(c.submit.labels, v); }},
          {"--snapshots", true,
           [&c](std::string_view v) {
             const double seconds = parse_finite_double("--snapshots", v);
             if (seconds < 0.0) {
               throw UsageError("--snapshots " + quoted(v) + ": must be >= 0 (0: none)");
             }
             c.submit.snapshot_interval_s = seconds;
           }},
      };
      break;
    case Verb::kWatch:
    case Verb::kResult:
      positional = "JOB";
      specs = {json};
      break;
    case Verb::kCancel:
      positional = "JOB";
      break;
    case Verb::kList:
      specs = {
          json,
          {"--state", true, [&c](std::string_view v) { c.list.states.push_back(parse_job_state(v)); }},
          {"--label", true, [&c](std::string_view v) { add_label(c.list.labels, v); }},
          {"--limit", true, [&c](std::string_view v) { c.list.limit = parse_limit(v); }},
      };
      break;
    case Verb::kQuery:
      specs = {
          json,
          {"--csv", false, [&c](std::string_view) { set_format(c, OutputFormat::kCsv); }},
          {"--range", true, [&c](std::string_view v) { c.query.ranges.push_back(parse_range(v)); }},
          {"--grit", true,
           [&c](std::string_view v) {
             if (v.empty()) throw UsageError("--grit needs a grit name (F500)");
             c.query.grits.emplace_back(v);
           }},
          {"--model-version", true,
           [&c](std::string_view v) {
             if (v.empty()) throw UsageError("--model-version needs a version or '*'");
             c.query.model_version = std::string(v);
           }},
          {"--limit", true, [&c](std::string_view v) { c.query.limit = parse_limit(v); }},
      };
      break;
    case Verb::kDownload:
      positional = "JOB";
      specs = {
          {"--out", true,
           [&c](std::string_view v) {
             if (v.empty()) throw UsageError("--out needs a file name");
             c.out_path = std::string(v);
           }},
      };
      break;
  }
  // --server belongs before the verb, but is taken after it too (people append it).
  specs.push_back({"--server", true, [&c](std::string_view v) {
                     if (v.empty()) throw UsageError("--server needs HOST:PORT");
                     c.server = std::string(v);
                   }});
  const std::vector<std::string> positionals = parse_verb_arguments(args, first, specs, c);
  if (c.help) return;  // `kerf submit --help` needs no scene
  if (positional.empty()) {
    no_positionals(positionals);
  } else if (verb == Verb::kSubmit) {
    c.submit.scene_path = one_positional(positionals, positional);
  } else {
    c.job_id = one_positional(positionals, positional);
  }
  if (verb == Verb::kDownload && c.out_path.empty()) c.out_path = c.job_id + ".h5";
}

}  // namespace

std::string_view verb_name(Verb verb) {
  switch (verb) {
    case Verb::kSubmit: return "submit";
    case Verb::kWatch: return "watch";
    case Verb::kResult: return "result";
    case Verb::kList: return "list";
    case Verb::kCancel: return "cancel";
    case Verb::kQuery: return "query";
    case Verb::kDownload: return "download";
  }
  return "?";
}

std::optional<Verb> verb_from_name(std::string_view name) {
  for (const Verb verb : {Verb::kSubmit, Verb::kWatch, Verb::kResult, Verb::kList, Verb::kCancel,
                          Verb::kQuery, Verb::kDownload}) {
    if (verb_name(verb) == name) return verb;
  }
  return std::nullopt;
}

namespace {

Command parse(const std::vector<std::string>& args, std::optional<std::string> env_server,
              std::optional<Verb>& verb_seen) {
  Command command;
  command.server = env_server && !env_server->empty() ? *env_server : std::string(kDefaultServer);
  size_t i = 0;
  // Global options, before the verb.
  for (; i < args.size(); ++i) {
    const std::string& arg = args[i];
    if (arg == "-h" || arg == "--help") {
      command.help = true;
    } else if (arg == "--server") {
      if (i + 1 >= args.size()) throw UsageError("--server needs HOST:PORT");
      command.server = args[++i];
      if (command.server.empty()) throw UsageError("--server needs HOST:PORT");
    } else if (arg.starts_with("--server=")) {
      command.server = arg.substr(9);
      if (command.server.empty()) throw UsageError("--server needs HOST:PORT");
    } else if (arg.size() > 1 && arg[0] == '-') {
      throw UsageError("unknown option '" + arg + "'");
    } else {
      break;
    }
  }
  if (i == args.size()) {
    if (command.help) return command;
    throw UsageError("missing verb");
  }
  // `kerf help [VERB]` reads as `kerf [VERB] --help`.
  if (args[i] == "help") {
    command.help = true;
    if (i + 1 < args.size()) {
      command.verb = verb_from_name(args[i + 1]);
      if (!command.verb) throw UsageError("unknown verb '" + args[i + 1] + "'");
    }
    return command;
  }
  command.verb = verb_from_name(args[i]);
  if (!command.verb) throw UsageError("unknown verb '" + args[i] + "'");
  verb_seen = command.verb;
  if (command.help) return command;  // `kerf --help submit`
  parse_verb(*command.verb, args, i + 1, command);
  return command;
}

}  // namespace

Command parse_command_line(const std::vector<std::string>& args,
                           std::optional<std::string> env_server) {
  std::optional<Verb> verb;
  try {
    return parse(args, std::move(env_server), verb);
  } catch (const UsageError& error) {
    throw CommandLineError(error, verb);
  }
}

}  // namespace kerf::client
