// The verbs of kerf-sim, one file each. Each returns the process exit code.
#pragma once

namespace kerf::cli {

int run_contact_demo(int argc, char** argv);
int run_accuracy(int argc, char** argv);
int run_stress(int argc, char** argv);
int run_scene(int argc, char** argv);

}  // namespace kerf::cli
