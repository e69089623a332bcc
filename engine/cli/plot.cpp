#include "cli/plot.h"

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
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

// Where the kerf package is: $KERF_PYTHONPATH; else under the prefix kerf-sim is installed
// in (<prefix>/bin/kerf-sim, <prefix>/KERF_INSTALL_PYTHONDIR/kerf); else the checkout that
// a build tree's bin/kerf-python-path names; else "" (the interpreter's own path, where a
// system-wide install puts it).
std::string kerf_package_dir() {
  const char* given = std::getenv("KERF_PYTHONPATH");
  if (given != nullptr && *given != '\0') return given;
  std::error_code error;
  const std::filesystem::path bin = std::filesystem::read_symlink("/proc/self/exe", error).parent_path();
  if (error) return "";
  const std::filesystem::path installed = bin.parent_path() / KERF_INSTALL_PYTHONDIR;
  if (std::filesystem::exists(installed / "kerf" / "__init__.py", error)) return installed.string();
  std::ifstream hint(bin / "kerf-python-path");
  std::string checkout;
  if (std::getline(hint, checkout) && std::filesystem::exists(std::filesystem::path(checkout) / "kerf", error)) {
    return checkout;
  }
  return "";
}

}  // namespace

std::string plot_with_python(const std::string& module, const std::vector<std::string>& args) {
  const char* env = std::getenv("KERF_PYTHON");
  const std::string python = env != nullptr && *env != '\0' ? env : "/usr/bin/python3";
  if (!std::filesystem::exists(python)) return python + " not found (set KERF_PYTHON)";
  // Built with append: g++ 12 warns falsely (-Wrestrict) on "literal" + std::string.
  std::string command;
  const std::string package = kerf_package_dir();
  if (!package.empty()) command.append("PYTHONPATH=").append(quoted(package)).append(" ");
  command.append(quoted(python)).append(" -m ").append(module);
  for (const std::string& a : args) command.append(" ").append(quoted(a));
  const int status = std::system(command.c_str());
  if (status != 0) {
    return "'" + command + "' failed (exit " + std::to_string(WIFEXITED(status) ? WEXITSTATUS(status) : -1) +
           "; set KERF_PYTHONPATH to the folder that holds the kerf package)";
  }
  return "";
}

}  // namespace kerf::cli
