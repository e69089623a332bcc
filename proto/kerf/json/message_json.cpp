#include "kerf/json/message_json.h"

#include "kerf/json/json_text.h"

namespace kerf {

namespace pb = google::protobuf;
using Json = nlohmann::ordered_json;

namespace {

std::string base64(const std::string& bytes) {
  static constexpr char kDigits[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  std::size_t k = 0;
  for (; k + 2 < bytes.size(); k += 3) {
    const unsigned v = (static_cast<unsigned char>(bytes[k]) << 16) | (static_cast<unsigned char>(bytes[k + 1]) << 8) |
                       static_cast<unsigned char>(bytes[k + 2]);
    for (int shift = 18; shift >= 0; shift -= 6) out.push_back(kDigits[(v >> shift) & 63]);
  }
  if (const std::size_t rest = bytes.size() - k; rest > 0) {
    unsigned v = static_cast<unsigned char>(bytes[k]) << 16;
    if (rest == 2) v |= static_cast<unsigned char>(bytes[k + 1]) << 8;
    out.push_back(kDigits[(v >> 18) & 63]);
    out.push_back(kDigits[(v >> 12) & 63]);
    out.push_back(rest == 2 ? kDigits[(v >> 6) & 63] : '=');
    out.push_back('=');
  }
  return out;
}

Json enum_name(const pb::EnumDescriptor* type, int number) {
  const pb::EnumValueDescriptor* value = type->FindValueByNumber(number);
  return value != nullptr ? Json(value->name()) : Json(number);  // a number this build does not name
}

// One value of a field: the field's single value, or element `index` of a repeated one.
Json value_json(const pb::Message& m, const pb::FieldDescriptor* f, int index) {
  const pb::Reflection* r = m.GetReflection();
  const bool repeated = index >= 0;
  switch (f->cpp_type()) {
    case pb::FieldDescriptor::CPPTYPE_DOUBLE:
      return json_number(repeated ? r->GetRepeatedDouble(m, f, index) : r->GetDouble(m, f));
    case pb::FieldDescriptor::CPPTYPE_FLOAT:
      return json_number(repeated ? r->GetRepeatedFloat(m, f, index) : r->GetFloat(m, f));
    case pb::FieldDescriptor::CPPTYPE_INT32: return repeated ? r->GetRepeatedInt32(m, f, index) : r->GetInt32(m, f);
    case pb::FieldDescriptor::CPPTYPE_INT64: return repeated ? r->GetRepeatedInt64(m, f, index) : r->GetInt64(m, f);
    case pb::FieldDescriptor::CPPTYPE_UINT32: return repeated ? r->GetRepeatedUInt32(m, f, index) : r->GetUInt32(m, f);
    case pb::FieldDescriptor::CPPTYPE_UINT64: return repeated ? r->GetRepeatedUInt64(m, f, index) : r->GetUInt64(m, f);
    case pb::FieldDescriptor::CPPTYPE_BOOL: return repeated ? r->GetRepeatedBool(m, f, index) : r->GetBool(m, f);
    case pb::FieldDescriptor::CPPTYPE_ENUM:
      return enum_name(f->enum_type(), repeated ? r->GetRepeatedEnumValue(m, f, index) : r->GetEnumValue(m, f));
    case pb::FieldDescriptor::CPPTYPE_STRING: {
      std::string text = repeated ? r->GetRepeatedString(m, f, index) : r->GetString(m, f);
      return f->type() == pb::FieldDescriptor::TYPE_BYTES ? Json(base64(text)) : Json(std::move(text));
    }
    case pb::FieldDescriptor::CPPTYPE_MESSAGE:
      return message_json(repeated ? r->GetRepeatedMessage(m, f, index) : r->GetMessage(m, f));
  }
  return nullptr;
}

// A map field: an object keyed by the entries' keys as text, as protobuf's mapping has it.
Json map_json(const pb::Message& m, const pb::FieldDescriptor* f) {
  const pb::Reflection* r = m.GetReflection();
  const pb::FieldDescriptor* key = f->message_type()->map_key();
  const pb::FieldDescriptor* value = f->message_type()->map_value();
  Json out = Json::object();
  for (int k = 0; k < r->FieldSize(m, f); ++k) {
    const pb::Message& entry = r->GetRepeatedMessage(m, f, k);
    const Json key_json = value_json(entry, key, -1);
    out[key_json.is_string() ? key_json.get<std::string>() : key_json.dump()] = value_json(entry, value, -1);
  }
  return out;
}

}  // namespace

Json message_json(const pb::Message& message) {
  const pb::Descriptor* d = message.GetDescriptor();
  const pb::Reflection* r = message.GetReflection();
  Json out = Json::object();
  for (int k = 0; k < d->field_count(); ++k) {
    const pb::FieldDescriptor* f = d->field(k);
    if (f->is_map()) {
      out[f->name()] = map_json(message, f);
    } else if (f->is_repeated()) {
      Json list = Json::array();
      for (int i = 0; i < r->FieldSize(message, f); ++i) list.push_back(value_json(message, f, i));
      out[f->name()] = std::move(list);
    } else if (f->has_presence() && !r->HasField(message, f)) {
      out[f->name()] = nullptr;
    } else {
      out[f->name()] = value_json(message, f, -1);
    }
  }
  return out;
}

std::string message_json_text(const pb::Message& message) { return json_text(message_json(message)); }

}  // namespace kerf
