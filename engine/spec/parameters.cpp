#include "spec/parameters.h"

#include <stdexcept>

namespace kerf {

namespace pb = google::protobuf;

namespace {

void collect(const pb::Descriptor* d, const std::string& prefix, std::vector<const pb::FieldDescriptor*>& groups,
             std::vector<SceneParameter>& out) {
  for (int k = 0; k < d->field_count(); ++k) {
    const pb::FieldDescriptor* f = d->field(k);
    const std::string path = prefix + f->name();
    if (f->cpp_type() == pb::FieldDescriptor::CPPTYPE_MESSAGE) {
      groups.push_back(f);
      collect(f->message_type(), path + ".", groups, out);
      groups.pop_back();
      continue;
    }
    // A value field without its definition would be a parameter nobody can read about.
    if (!f->options().HasExtension(kerf::v1::param)) {
      throw std::logic_error("scene.proto: " + path + " has no (param) option");
    }
    out.push_back({path, groups, f, &f->options().GetExtension(kerf::v1::param)});
  }
}

}  // namespace

bool SceneParameter::is_number() const {
  switch (field->cpp_type()) {
    case pb::FieldDescriptor::CPPTYPE_DOUBLE:
    case pb::FieldDescriptor::CPPTYPE_FLOAT:
    case pb::FieldDescriptor::CPPTYPE_INT32:
    case pb::FieldDescriptor::CPPTYPE_INT64:
    case pb::FieldDescriptor::CPPTYPE_UINT32:
    case pb::FieldDescriptor::CPPTYPE_UINT64: return true;
    default: return false;
  }
}

const std::vector<SceneParameter>& scene_parameters() {
  static const std::vector<SceneParameter> all = [] {
    std::vector<SceneParameter> out;
    std::vector<const pb::FieldDescriptor*> groups;
    collect(kerf::v1::Scene::descriptor(), "", groups, out);
    return out;
  }();
  return all;
}

const pb::Message& holder_of(const kerf::v1::Scene& scene, const SceneParameter& p) {
  const pb::Message* m = &scene;
  for (const pb::FieldDescriptor* g : p.groups) m = &m->GetReflection()->GetMessage(*m, g);
  return *m;
}

pb::Message& mutable_holder_of(kerf::v1::Scene& scene, const SceneParameter& p) {
  pb::Message* m = &scene;
  for (const pb::FieldDescriptor* g : p.groups) m = m->GetReflection()->MutableMessage(m, g);
  return *m;
}

bool is_set(const kerf::v1::Scene& scene, const SceneParameter& p) {
  const pb::Message& m = holder_of(scene, p);
  return !p.field->has_presence() || m.GetReflection()->HasField(m, p.field);
}

double number_value(const kerf::v1::Scene& scene, const SceneParameter& p) {
  const pb::Message& m = holder_of(scene, p);
  const pb::Reflection* r = m.GetReflection();
  switch (p.field->cpp_type()) {
    case pb::FieldDescriptor::CPPTYPE_DOUBLE: return r->GetDouble(m, p.field);
    case pb::FieldDescriptor::CPPTYPE_FLOAT: return r->GetFloat(m, p.field);
    case pb::FieldDescriptor::CPPTYPE_INT32: return r->GetInt32(m, p.field);
    case pb::FieldDescriptor::CPPTYPE_INT64: return static_cast<double>(r->GetInt64(m, p.field));
    case pb::FieldDescriptor::CPPTYPE_UINT32: return r->GetUInt32(m, p.field);
    case pb::FieldDescriptor::CPPTYPE_UINT64: return static_cast<double>(r->GetUInt64(m, p.field));
    default: throw std::logic_error(p.path + " is not a number");
  }
}

void set_number(kerf::v1::Scene& scene, const SceneParameter& p, double value) {
  pb::Message& m = mutable_holder_of(scene, p);
  const pb::Reflection* r = m.GetReflection();
  switch (p.field->cpp_type()) {
    case pb::FieldDescriptor::CPPTYPE_DOUBLE: r->SetDouble(&m, p.field, value); break;
    case pb::FieldDescriptor::CPPTYPE_FLOAT: r->SetFloat(&m, p.field, static_cast<float>(value)); break;
    case pb::FieldDescriptor::CPPTYPE_INT32: r->SetInt32(&m, p.field, static_cast<int32_t>(value)); break;
    case pb::FieldDescriptor::CPPTYPE_INT64: r->SetInt64(&m, p.field, static_cast<int64_t>(value)); break;
    case pb::FieldDescriptor::CPPTYPE_UINT32: r->SetUInt32(&m, p.field, static_cast<uint32_t>(value)); break;
    case pb::FieldDescriptor::CPPTYPE_UINT64: r->SetUInt64(&m, p.field, static_cast<uint64_t>(value)); break;
    default: throw std::logic_error(p.path + " is not a number");
  }
}

}  // namespace kerf
