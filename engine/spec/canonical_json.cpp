#include "kerf/spec/canonical_json.h"

#include <algorithm>
#include <vector>

#include "kerf/util/format.h"
#include "util/json_string.h"

namespace kerf {

namespace pb = google::protobuf;

namespace {

std::string number(double x) { return format_number(x == 0.0 ? 0.0 : x); }  // -0 -> 0

// What the cache key leaves out: what is written (the output cadence) and how the step is
// shared out (threads), neither of which changes a result.
bool is_not_physics(const pb::FieldDescriptor* f) {
  return f->message_type() == kerf::v1::Output::descriptor() ||
         (f->containing_type() == kerf::v1::Numerics::descriptor() && f->name() == "threads");
}

void write(const pb::Message& m, bool physics_only, std::string& out) {
  const pb::Descriptor* d = m.GetDescriptor();
  const pb::Reflection* r = m.GetReflection();
  std::vector<const pb::FieldDescriptor*> fields;
  for (int k = 0; k < d->field_count(); ++k) {
    const pb::FieldDescriptor* f = d->field(k);
    if (physics_only && is_not_physics(f)) continue;
    if (f->has_presence() && !r->HasField(m, f)) continue;
    fields.push_back(f);
  }
  std::sort(fields.begin(), fields.end(),
            [](const pb::FieldDescriptor* a, const pb::FieldDescriptor* b) { return a->name() < b->name(); });
  out.push_back('{');
  for (size_t k = 0; k < fields.size(); ++k) {
    const pb::FieldDescriptor* f = fields[k];
    if (k) out.push_back(',');
    out += json_string(f->name());
    out.push_back(':');
    switch (f->cpp_type()) {
      case pb::FieldDescriptor::CPPTYPE_DOUBLE: out += number(r->GetDouble(m, f)); break;
      case pb::FieldDescriptor::CPPTYPE_FLOAT: out += number(r->GetFloat(m, f)); break;
      case pb::FieldDescriptor::CPPTYPE_UINT32: out += std::to_string(r->GetUInt32(m, f)); break;
      case pb::FieldDescriptor::CPPTYPE_UINT64: out += std::to_string(r->GetUInt64(m, f)); break;
      case pb::FieldDescriptor::CPPTYPE_INT32: out += std::to_string(r->GetInt32(m, f)); break;
      case pb::FieldDescriptor::CPPTYPE_INT64: out += std::to_string(r->GetInt64(m, f)); break;
      case pb::FieldDescriptor::CPPTYPE_BOOL: out += r->GetBool(m, f) ? "true" : "false"; break;
      case pb::FieldDescriptor::CPPTYPE_STRING: out += json_string(r->GetString(m, f)); break;
      case pb::FieldDescriptor::CPPTYPE_ENUM: out += json_string(r->GetEnum(m, f)->name()); break;
      case pb::FieldDescriptor::CPPTYPE_MESSAGE: write(r->GetMessage(m, f), physics_only, out); break;
    }
  }
  out.push_back('}');
}

}  // namespace

std::string canonical_json(const kerf::v1::Scene& resolved, CanonicalPart part) {
  std::string out;
  write(resolved, part == CanonicalPart::kPhysicsOnly, out);
  return out;
}

}  // namespace kerf
