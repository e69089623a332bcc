#include "options.h"

#include <CLI/CLI.hpp>

#include <functional>
#include <iterator>
#include <limits>

namespace kerf::client {

namespace {

constexpr std::int64_t kInt32Max = std::numeric_limits<std::int32_t>::max();
constexpr std::int64_t kInt32Min = std::numeric_limits<std::int32_t>::min();

std::string single_quoted(std::string_view s) {
  std::string out = "'";
  out.append(s).append("'");
  return out;
}

// One option of a verb. A flag's `apply` gets an empty value.
struct OptionSpec {
  std::string_view name;
  bool takes_value;
  std::function<void(std::string_view)> apply;
};

// What a value option given without its value needs, for the error.
std::string what_it_needs(std::string_view option) {
  if (option == "--server") return "HOST:PORT";
  if (option == "--token-file" || option == "--ca") return "a file";
  if (option == "--out") return "a file name";
  if (option == "--grit") return "a grit name (F500)";
  return "a value";
}

// The option a CLI11 ArgumentMismatch is about: its message begins with the option's name
// ("--out: 1 required TEXT missing"; a flag's without its dashes: "watch was given a
// disallowed flag override").
std::string option_of(const CLI::ArgumentMismatch& e) {
  const std::string what = e.what();
  const std::string name = what.substr(0, what.find_first_of(": "));
  return name.starts_with("-") ? name : "--" + name;
}

// The first of CLI11's leftovers (arguments no option or positional took), as kerf's error:
// an unknown option, or `what_else` for a word.
void refuse_leftovers(const std::vector<std::string>& leftovers, const std::string& what_else) {
  for (const std::string& first : leftovers) {
    if (first == "--") continue;  // the end of the options, which CLI11 leaves over as well
    if (first.size() > 1 && first[0] == '-') {
      throw UsageError("unknown option " + single_quoted(first.substr(0, first.find('='))));
    }
    throw UsageError(what_else + " " + single_quoted(first));
  }
}

// CLI11 reads the words (one dialect: `--x v` and `--x=v`, `--` ends the options, "-" alone
// is a positional); kerf's own parsers (option_values.h) read the values, so that a refused
// value is named the house's way. Help is kerf's own text (usage.h), so CLI11's is off.
struct VerbLine {
  CLI::App* app = nullptr;
  bool help = false;
  std::vector<std::string> positionals;
  std::vector<OptionSpec> specs;
  // One per spec: its values in the order given, or how often a flag was given.
  std::vector<std::vector<std::string>> values;
  std::vector<int> counts;
};

void declare(VerbLine& line) {
  line.app->set_help_flag();
  line.app->allow_extras();
  line.app->fallthrough();  // --server after the verb is the top level's
  line.app->add_flag("-h,--help", line.help);
  line.app->add_option("arguments", line.positionals);
  line.values.resize(line.specs.size());
  line.counts.resize(line.specs.size());
  for (std::size_t k = 0; k < line.specs.size(); ++k) {
    const std::string name(line.specs[k].name);
    if (line.specs[k].takes_value) {
      line.app->add_option(name, line.values[k])->take_all()->allow_extra_args(false);
    } else {
      line.app->add_flag(name, line.counts[k])->disable_flag_override();
    }
  }
}

void apply(const VerbLine& line) {
  for (std::size_t k = 0; k < line.specs.size(); ++k) {
    for (const std::string& value : line.values[k]) line.specs[k].apply(value);
    if (line.counts[k] > 0) line.specs[k].apply({});
  }
}

void add_label(std::map<std::string, std::string>& labels, std::string_view text) {
  auto [key, value] = parse_key_value("--label", text);
  if (labels.count(key) != 0) throw UsageError("--label " + single_quoted(key) + " is given twice");
  labels.emplace(std::move(key), std::move(value));
}

void set_format(Command& command, OutputFormat format) {
  if (command.format != OutputFormat::kText && command.format != format) {
    throw UsageError("--json and --csv exclude each other");
  }
  command.format = format;
}

std::string one_positional(const std::vector<std::string>& positionals, std::string_view what) {
  if (positionals.empty()) throw UsageError("missing " + std::string(what));
  if (positionals.size() > 1) throw UsageError("unexpected argument " + single_quoted(positionals[1]));
  if (positionals[0].empty()) throw UsageError(std::string(what) + " is empty");
  return positionals[0];
}

void no_positionals(const std::vector<std::string>& positionals) {
  if (!positionals.empty()) throw UsageError("unexpected argument " + single_quoted(positionals[0]));
}

std::int32_t parse_limit(std::string_view text) {
  return static_cast<std::int32_t>(parse_integer("--limit", text, 0, kInt32Max));
}

// The options of a verb, applied to `c`, and what its one positional is (empty: none).
std::vector<OptionSpec> verb_specs(Verb verb, Command& c, std::string_view& positional) {
  const OptionSpec json{"--json", false, [&c](std::string_view) { set_format(c, OutputFormat::kJson); }};
  std::vector<OptionSpec> specs;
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
               throw UsageError("--snapshots " + single_quoted(v) + ": must be >= 0 (0: none)");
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
  return specs;
}

// After the verb's options: its positional, and the defaults that depend on it.
void finish_verb(Verb verb, const std::vector<std::string>& positionals, std::string_view positional, Command& c) {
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

constexpr Verb kVerbs[] = {Verb::kSubmit, Verb::kWatch, Verb::kResult, Verb::kList, Verb::kCancel, Verb::kQuery,
                           Verb::kDownload};

Command parse(const std::vector<std::string>& args, std::optional<std::string> env_server,
              std::optional<Verb>& verb_seen) {
  Command command;
  command.server = env_server && !env_server->empty() ? *env_server : std::string(kDefaultServer);
  CLI::App app("kerf", "kerf");
  app.set_help_flag();
  app.allow_extras();
  bool help = false;
  std::vector<std::string> servers;
  app.add_flag("-h,--help", help);
  // --server belongs before the verb, but is taken after it too (people append it).
  app.add_option("--server", servers)->take_all()->allow_extra_args(false);
  std::vector<std::string> token_files, ca_files;
  app.add_option("--token-file", token_files)->take_all()->allow_extra_args(false);
  app.add_option("--ca", ca_files)->take_all()->allow_extra_args(false);
  // `kerf help [VERB]` reads as `kerf [VERB] --help`.
  CLI::App* help_verb = app.add_subcommand("help");
  std::vector<std::string> help_about;
  help_verb->set_help_flag();
  help_verb->add_option("verb", help_about);
  std::vector<VerbLine> lines(std::size(kVerbs));
  std::vector<std::string_view> positionals(std::size(kVerbs));
  for (std::size_t v = 0; v < std::size(kVerbs); ++v) {
    lines[v].app = app.add_subcommand(std::string(verb_name(kVerbs[v])));
    lines[v].specs = verb_specs(kVerbs[v], command, positionals[v]);
    declare(lines[v]);
  }
  app.require_subcommand(0, 1);
  const auto verb_parsed = [&]() -> std::optional<std::size_t> {
    for (std::size_t v = 0; v < lines.size(); ++v) {
      if (lines[v].app->parsed()) return v;
    }
    return std::nullopt;
  };
  try {
    std::vector<std::string> reversed(args.rbegin(), args.rend());  // CLI11 reads from the back
    app.parse(reversed);
  } catch (const CLI::ArgumentMismatch& e) {
    if (const auto v = verb_parsed()) verb_seen = kVerbs[*v];
    const std::string option = option_of(e);
    if (std::string(e.what()).find("flag override") != std::string::npos) {
      throw UsageError(option + " takes no value");
    }
    throw UsageError(option + " needs " + what_it_needs(option));
  } catch (const CLI::ParseError& e) {
    if (const auto v = verb_parsed()) verb_seen = kVerbs[*v];
    throw UsageError(e.what());
  }
  for (const std::string& server : servers) {
    if (server.empty()) throw UsageError("--server needs HOST:PORT");
    command.server = server;
  }
  for (const std::string& file : token_files) {
    if (file.empty()) throw UsageError("--token-file needs a file");
    command.token_file = file;
  }
  for (const std::string& file : ca_files) {
    if (file.empty()) throw UsageError("--ca needs a file");
    command.ca_file = file;
  }
  command.help = help;
  const std::optional<std::size_t> v = verb_parsed();
  if (v) {
    command.verb = verb_seen = kVerbs[*v];
  }
  // Before the verb: an unknown option, or an unknown verb.
  refuse_leftovers(app.remaining(), "unknown verb");
  if (help_verb->parsed()) {
    command.help = true;
    if (!help_about.empty()) {
      command.verb = verb_from_name(help_about.front());
      if (!command.verb) throw UsageError("unknown verb " + single_quoted(help_about.front()));
    }
    return command;
  }
  if (!v) {
    if (command.help) return command;
    throw UsageError("missing verb");
  }
  const VerbLine& line = lines[*v];
  if (command.help || line.help) {  // `kerf submit --help` needs no scene
    command.help = true;
    return command;
  }
  refuse_leftovers(line.app->remaining(), "unexpected argument");
  apply(line);
  finish_verb(*command.verb, line.positionals, positionals[*v], command);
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
