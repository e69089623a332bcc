// Scenes serialised before the choices were enums hold each choice as text (its name) under
// the same field number. Parsed now, that text is of the wrong wire type for the enum field and
// lands among the message's unknown fields, so the choice would read as unset and a stored job
// would run with the default. This moves each such name back into its enum field.
#pragma once

#include <google/protobuf/message.h>

namespace kerf {

// In `message` and its singular sub-messages (a Job's scene, the scene's groups): every unknown
// length-delimited field whose number is an unset enum field and whose text is one of that
// enum's names becomes that value. Any other unknown field is left as it was.
void recover_text_choices(google::protobuf::Message& message);

}  // namespace kerf
