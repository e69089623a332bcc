// For tests: a message as it was serialised while the scene's choices were string fields of the
// same numbers (engine/include/kerf/spec/text_choices.h).
#pragma once

#include <google/protobuf/descriptor.h>
#include <google/protobuf/message.h>
#include <google/protobuf/unknown_field_set.h>

namespace kerf::test_support {

// Every set enum field, in `m` and its singular sub-messages, becomes its name, length-delimited
// under its number: the bytes the message serialises to are those of then.
inline void write_choices_as_text(google::protobuf::Message& m) {
  namespace pb = google::protobuf;
  const pb::Descriptor* d = m.GetDescriptor();
  const pb::Reflection* r = m.GetReflection();
  for (int k = 0; k < d->field_count(); ++k) {
    const pb::FieldDescriptor* f = d->field(k);
    if (f->is_repeated() || !r->HasField(m, f)) continue;
    if (f->cpp_type() == pb::FieldDescriptor::CPPTYPE_MESSAGE) {
      write_choices_as_text(*r->MutableMessage(&m, f));
    } else if (f->enum_type() != nullptr && f->containing_type()->file()->name() == "kerf/v1/scene.proto") {
      const std::string name = r->GetEnum(m, f)->name();
      r->ClearField(&m, f);
      r->MutableUnknownFields(&m)->AddLengthDelimited(f->number(), name);
    }
  }
}

}  // namespace kerf::test_support
