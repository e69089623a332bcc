#include "cli/plot.h"

#include <cstdlib>
#include <filesystem>
#include <sys/wait.h>

namespace kerf::cli {

namespace {

// Single-quoted for the shell (a quote inside becomes '\'').
std::string quoted(const std::string& s) {
  std::string q;
  q.reserve(s.size() + 2);
  q.push_back('\'');
  for (char c : s) {
    if (c == '\'') {
      q.append("'\\''");
    } else {
      q.push_back(c);
    }
  }
  q.push_back('\'');
  return q;
}

}  // namespace

std::string plot_with_python(const std::string& module, const std::vector<std::string>& args) {
  const char* env = std::getenv("KERF_PYTHON");
  const std::string python = env != nullptr && *env != '\0' ? env : "/usr/bin/python3";
  if (!std::filesystem::exists(python)) return python + " not found (set KERF_PYTHON)";
  // Built with append: g++ 12 warns falsely (-Wrestrict) on "literal" + std::string.
  std::string command("PYTHONPATH=");
  command.append(quoted(KERF_PYTHON_DIR)).append(" ").append(quoted(python)).append(" -m ").append(module);
  for (const std::string& a : args) command.append(" ").append(quoted(a));
  const int status = std::system(command.c_str());
  if (status != 0) {
    return "'" + command + "' failed (exit " + std::to_string(WIFEXITED(status) ? WEXITSTATUS(status) : -1) + ")";
  }
  return "";
}

}  // namespace kerf::cli
