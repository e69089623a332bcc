// kerf-scene-table MODEL_MD: prints docs/scenes.md (spec/scene_table.h).
#include <cstdio>
#include <exception>
#include <fstream>
#include <sstream>

#include "spec/scene_table.h"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fputs("usage: kerf-scene-table docs/model.md > docs/scenes.md\n", stderr);
    return 2;
  }
  std::ifstream model(argv[1]);
  if (!model) {
    std::fprintf(stderr, "kerf-scene-table: cannot read '%s'\n", argv[1]);
    return 2;
  }
  std::stringstream text;
  text << model.rdbuf();
  try {
    std::fputs(kerf::scene_table_markdown(text.str()).c_str(), stdout);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "kerf-scene-table: %s\n", e.what());
    return 1;
  }
  return 0;
}
