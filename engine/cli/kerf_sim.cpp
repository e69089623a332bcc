// kerf-sim: the engine without a server. One verb per capability.
#include <cstdio>
#include <cstring>
#include <exception>
#include <string>

#include "cli/commands.h"
#include "geometry/face_lanes.h"
#include "kerf/run/model_version.h"

namespace {

void print_usage(std::FILE* to) {
  std::fputs(
      "usage: kerf-sim <command> [options]\n"
      "\n"
      "commands:\n"
      "  run        one scene: SCENE.json [--set key=value]... [--out run.h5] [--json]\n"
      "             or --resume RECORD.h5 [--set run.*=...] to go on from a record\n"
      "  contact    overlap and contact force of a few built-in polygon pairs\n"
      "  accuracy   error against run time of each integrator over a ladder of time steps\n"
      "             [--json] [--out DIR] [--quick]\n"
      "  stress     stiff and extreme cases: each runs stably or is stopped by the guard\n"
      "             [--json]\n"
      "  version    the model version, and the code paths this CPU runs\n"
      "  help       this text\n",
      to);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    print_usage(stderr);
    return 2;
  }
  const std::string command = argv[1];
  try {
    if (command == "run") return kerf::cli::run_scene(argc - 2, argv + 2);
    if (command == "contact") return kerf::cli::run_contact_demo(argc - 2, argv + 2);
    if (command == "accuracy") return kerf::cli::run_accuracy(argc - 2, argv + 2);
    if (command == "stress") return kerf::cli::run_stress(argc - 2, argv + 2);
    if (command == "version" || command == "--version") {
      // The paths chosen at start-up per CPU: a result does not depend on them (tested), a
      // speed does.
      std::printf("%s\nwide face test: %s\n", kerf::kModelVersion, kerf::wide_face_test_path());
      return 0;
    }
    if (command == "help" || command == "--help" || command == "-h") {
      print_usage(stdout);
      return 0;
    }
    std::fprintf(stderr, "kerf-sim: unknown command '%s'\n", command.c_str());
    print_usage(stderr);
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "kerf-sim: %s\n", e.what());
    return 1;
  }
}
