// The scene's parameters as scene.proto defines them: every value field of kerf.v1.Scene with
// its dotted path and its (param) option (parameter.proto), found by walking the descriptors,
// so that a field added to scene.proto is filled, checked and documented without code here.
#pragma once

#include <string>
#include <vector>

#include <google/protobuf/descriptor.h>
#include <google/protobuf/message.h>

#include "kerf/v1/parameter.pb.h"
#include "kerf/v1/scene.pb.h"

namespace kerf {

struct SceneParameter {
  std::string path;                                              // "wire.speed_m_per_s"
  std::vector<const google::protobuf::FieldDescriptor*> groups;  // the way to it: Scene.wire
  const google::protobuf::FieldDescriptor* field = nullptr;      // Wire.speed_m_per_s
  const kerf::v1::Parameter* definition = nullptr;               // its (param) option

  bool is_number() const;  // a double or an integer field
  bool is_choice() const { return field->enum_type() != nullptr; }
};

// Every parameter, in the order of scene.proto.
const std::vector<SceneParameter>& scene_parameters();

// The message that holds the parameter (the scene itself or one of its groups); the mutable
// one creates the group when absent.
const google::protobuf::Message& holder_of(const kerf::v1::Scene& scene, const SceneParameter& p);
google::protobuf::Message& mutable_holder_of(kerf::v1::Scene& scene, const SceneParameter& p);

bool is_set(const kerf::v1::Scene& scene, const SceneParameter& p);

// A number field's value, and setting one (rounded toward zero for an integer field).
double number_value(const kerf::v1::Scene& scene, const SceneParameter& p);
void set_number(kerf::v1::Scene& scene, const SceneParameter& p, double value);

}  // namespace kerf
