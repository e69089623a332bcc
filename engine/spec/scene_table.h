// docs/scenes.md: the table of every scene parameter, printed from scene.proto's (param)
// options, so that the manual says what the code does. A ctest compares the committed file
// with this text.
#pragma once

#include <string>
#include <string_view>

namespace kerf {

// The whole Markdown file. `model_md` is docs/model.md's text: each link to a section is made
// from that section's heading there, and a section it does not have is an error
// (std::invalid_argument), so a link cannot point at a heading that is gone.
std::string scene_table_markdown(std::string_view model_md);

}  // namespace kerf
