// An error in a scene: which field (its dotted path), and why.
#pragma once

#include <stdexcept>
#include <string>

namespace kerf {

class SceneError : public std::invalid_argument {
 public:
  SceneError(std::string path, const std::string& message)
      : std::invalid_argument(message), path_(std::move(path)) {}
  const std::string& path() const { return path_; }  // "" when not about one field

 private:
  std::string path_;
};

}  // namespace kerf
