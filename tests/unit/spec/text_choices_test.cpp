// A scene serialised while the choices were text reads back with its choices.
#include <gtest/gtest.h>

#include <google/protobuf/unknown_field_set.h>

#include "kerf/spec/canonical_json.h"
#include "kerf/spec/scene_defaults.h"
#include "kerf/spec/scene_file.h"
#include "kerf/spec/text_choices.h"
#include "choices_as_text.h"

namespace kerf {
namespace {

namespace pb = google::protobuf;
namespace v1 = kerf::v1;
using test_support::write_choices_as_text;

v1::Scene chosen() {
  return resolve_defaults(parse_scene_json(
      R"({"numerics": {"integrator": "gear5"}, "fracture": {"event_rule": "first_peak"},)"
      R"( "contact": {"friction_rule": "arithmetic_mean"}, "run": {"warmup": "fixed"}})",
      "test"));
}

TEST(TextChoices, AScenesTextChoicesComeBackAsItsEnums) {
  const v1::Scene modern = chosen();
  v1::Scene legacy = modern;
  write_choices_as_text(legacy);
  v1::Scene read;
  ASSERT_TRUE(read.ParseFromString(legacy.SerializeAsString()));
  // As parsed, the choices are not there: the run would take the defaults.
  ASSERT_FALSE(read.numerics().has_integrator());
  recover_text_choices(read);
  EXPECT_EQ(read.numerics().integrator(), v1::Numerics::Integrator::gear5);
  EXPECT_EQ(read.fracture().event_rule(), v1::Fracture::EventRule::first_peak);
  EXPECT_EQ(read.contact().friction_rule(), v1::Contact::FrictionRule::arithmetic_mean);
  EXPECT_EQ(read.run().warmup(), v1::Run::Warmup::fixed);
  EXPECT_EQ(canonical_json(read), canonical_json(modern));
  EXPECT_EQ(read.SerializeAsString(), modern.SerializeAsString());  // nothing left unknown
}

TEST(TextChoices, ANameTheChoiceDoesNotHaveStaysUnknown) {
  v1::Scene s;
  s.mutable_numerics()->GetReflection()->MutableUnknownFields(s.mutable_numerics())->AddLengthDelimited(1, "rk4");
  v1::Scene read;
  ASSERT_TRUE(read.ParseFromString(s.SerializeAsString()));
  recover_text_choices(read);
  EXPECT_FALSE(read.numerics().has_integrator());
  EXPECT_EQ(read.numerics().GetReflection()->GetUnknownFields(read.numerics()).field_count(), 1);
}

}  // namespace
}  // namespace kerf
