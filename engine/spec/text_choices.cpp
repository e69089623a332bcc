#include "kerf/spec/text_choices.h"

#include <google/protobuf/descriptor.h>
#include <google/protobuf/unknown_field_set.h>

namespace kerf {

namespace pb = google::protobuf;

void recover_text_choices(pb::Message& message) {
  const pb::Descriptor* d = message.GetDescriptor();
  const pb::Reflection* r = message.GetReflection();
  pb::UnknownFieldSet* unknown = r->MutableUnknownFields(&message);
  // From the end: the last occurrence of a field is its value, and removing keeps the indices
  // still to visit.
  for (int k = unknown->field_count() - 1; k >= 0; --k) {
    const pb::UnknownField& u = unknown->field(k);
    if (u.type() != pb::UnknownField::TYPE_LENGTH_DELIMITED) continue;
    const pb::FieldDescriptor* f = d->FindFieldByNumber(u.number());
    if (f == nullptr || f->enum_type() == nullptr || f->is_repeated()) continue;
    const pb::EnumValueDescriptor* value = f->enum_type()->FindValueByName(u.length_delimited());
    if (value == nullptr || r->HasField(message, f)) continue;
    r->SetEnum(&message, f, value);
    unknown->DeleteSubrange(k, 1);
  }
  for (int k = 0; k < d->field_count(); ++k) {
    const pb::FieldDescriptor* f = d->field(k);
    if (f->cpp_type() == pb::FieldDescriptor::CPPTYPE_MESSAGE && !f->is_repeated() && r->HasField(message, f)) {
      recover_text_choices(*r->MutableMessage(&message, f));
    }
  }
}

}  // namespace kerf
