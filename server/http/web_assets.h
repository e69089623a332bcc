// The web dashboard's files (clients/web), built into kerf-server so that it serves them
// wherever it is installed. The build generates web_assets.cpp from the files
// (embed_web_assets.cmake); it is never committed.
#pragma once

#include <span>
#include <string_view>

namespace kerf::server::http {

struct Asset {
  std::string_view path;  // where it is served: "/dashboard.js"
  std::string_view content_type;
  std::string_view body;
};

std::span<const Asset> web_assets();

}  // namespace kerf::server::http
