// A command line read by CLI11 (one dialect: `--flag v` and `--flag=v`, --help) whose values
// are then checked by kerf's own rules, so that a refused value is named the house's way:
//   kerf-server: --workers -1: not a valid value; it takes a whole number in [0, 256]
// Header-only, for the programs that link CLI11 (kerf-sim, kerf-server, kerf-worker).
#pragma once

#include <CLI/CLI.hpp>

#include <charconv>
#include <cstdio>
#include <functional>
#include <string>
#include <vector>

namespace kerf {

struct CheckedOption {
  const char* name;     // "--workers"
  const char* value;    // what --help shows it takes: "N", "HOST:PORT"
  const char* help;
  const char* allowed;  // for the error: "a whole number in [0, 256]"
  // Sets the option's value from its text; false when the text is not allowed.
  std::function<bool(const std::string&)> take;
};

// `text`, all of it, as a number of type Number; false if it is not one.
template <class Number>
bool parse_number_text(const std::string& text, Number& out) {
  const char* end = text.data() + text.size();
  const auto result = std::from_chars(text.data(), end, out);
  return result.ec == std::errc() && result.ptr == end;
}

// Parses argv into `options` (added to `app`, which may hold others of its own). Returns -1 to
// go on, 0 after --help (printed on stdout), 2 after a usage error (printed on stderr, with
// `program`'s name).
inline int parse_checked(CLI::App& app, const std::vector<CheckedOption>& options, int argc, char** argv,
                         const char* program) {
  std::vector<std::string> texts(options.size());
  std::vector<CLI::Option*> added;
  for (std::size_t k = 0; k < options.size(); ++k) {
    added.push_back(app.add_option(options[k].name, texts[k], options[k].help)->type_name(options[k].value));
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp&) {
    std::fputs(app.help().c_str(), stdout);
    return 0;
  } catch (const CLI::ParseError& e) {
    std::fprintf(stderr, "%s: %s\n(%s --help lists the options)\n", program, e.what(), program);
    return 2;
  }
  for (std::size_t k = 0; k < options.size(); ++k) {
    if (added[k]->count() == 0 || options[k].take(texts[k])) continue;
    std::fprintf(stderr, "%s: %s %s: not a valid value; it takes %s\n", program, options[k].name, texts[k].c_str(),
                 options[k].allowed);
    return 2;
  }
  return -1;
}

}  // namespace kerf
