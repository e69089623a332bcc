// A path for a test's run record in the test's temporary directory, with no record and no
// checkpoint side file left there by an earlier run of the test.
#pragma once

#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "kerf/run/checkpoint_file.h"

namespace kerf {

inline std::string fresh_record_path(const std::string& folder, const std::string& name) {
  const std::filesystem::path dir = std::filesystem::path(testing::TempDir()) / folder;
  std::filesystem::create_directories(dir);
  const std::string path = (dir / name).string();
  std::filesystem::remove(path);
  std::filesystem::remove(checkpoint_file_path(path));
  return path;
}

}  // namespace kerf
