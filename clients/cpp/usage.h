// The usage text of kerf and of each verb (`kerf --help`, `kerf VERB --help`, and after a
// usage error).
#pragma once

#include <optional>
#include <string_view>

#include "options.h"

namespace kerf::client {

// The whole overview when `verb` is empty.
std::string_view usage_text(std::optional<Verb> verb);

}  // namespace kerf::client
