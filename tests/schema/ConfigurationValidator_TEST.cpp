// Each malformed field is rejected with a message naming it.
#include "arches/schema/ConfigurationValidator.h"

#include <cmath>
#include <limits>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "arches/core/Ids.h"
#include "arches/schema/SchemaVersion.h"

namespace arches::schema {
namespace {

using ::testing::HasSubstr;

// Two mobile spheres on three base spheres: sphere 0 on base 2,3,4; sphere 1 on 0,3,4.
v1::Configuration smallConfiguration() {
  v1::Configuration c;
  c.set_schema_version(kSchemaVersion);
  c.set_run_id("test");
  c.mutable_box()->set_lx(6);
  c.mutable_box()->set_ly(6);
  c.mutable_box()->set_periodic_x(true);
  c.mutable_box()->set_periodic_y(true);
  c.set_diameter(1.0);
  for (double v : {1.0, 1.0, 1.3, 1.5, 1.5, 2.1}) c.add_positions(v);
  for (double v : {0.5, 0.5, 0.5, 1.5, 0.5, 0.5, 1.0, 1.4, 0.5}) c.add_base_positions(v);
  for (int s : {2, 3, 4, 0, 3, 4}) c.add_supports(s);
  for (int s : {0, 2, 0, 3, 0, 4}) c.add_contacts(s);
  return c;
}

std::string errorOf(const v1::Configuration& c) {
  try {
    validate(c);
  } catch (const InvalidConfiguration& e) {
    return e.what();
  }
  return "";
}

TEST(ConfigurationValidator, AcceptsWellFormed) { EXPECT_EQ(errorOf(smallConfiguration()), ""); }

TEST(ConfigurationValidator, PerSphereDiametersAreEmptyOrComplete) {
  auto c = smallConfiguration();
  c.add_diameters(1.1);
  EXPECT_THAT(errorOf(c), HasSubstr("diameters has 1 values for 2 spheres"));
  c.add_diameters(0.9);
  EXPECT_EQ(errorOf(c), "");
  for (double d : {1.0, 1.2}) c.add_base_diameters(d);
  EXPECT_THAT(errorOf(c), HasSubstr("base_diameters has 2 values for 3 spheres"));
  c.add_base_diameters(std::numeric_limits<double>::quiet_NaN());
  EXPECT_THAT(errorOf(c), HasSubstr("base_diameters[2] = nan must be finite and positive"));
  c.set_base_diameters(2, 1e4);
  EXPECT_THAT(errorOf(c), HasSubstr("within a factor 1000"));
  c.set_base_diameters(2, 1.0);
  EXPECT_EQ(errorOf(c), "");
}

TEST(ConfigurationValidator, RejectsEmpty) {
  auto c = smallConfiguration();
  c.clear_positions();
  c.clear_supports();
  c.clear_contacts();
  EXPECT_THAT(errorOf(c), HasSubstr("empty configuration"));
}

TEST(ConfigurationValidator, RejectsWrongArrayLengths) {
  auto c = smallConfiguration();
  c.add_positions(0.0);
  EXPECT_THAT(errorOf(c), HasSubstr("positions has 7 values"));
  c = smallConfiguration();
  c.add_supports(1);
  EXPECT_THAT(errorOf(c), HasSubstr("supports has 7 entries"));
  c = smallConfiguration();
  c.add_contacts(1);
  EXPECT_THAT(errorOf(c), HasSubstr("not a whole number of pairs"));
}

TEST(ConfigurationValidator, RejectsOutOfRangeAndSelfSupport) {
  auto c = smallConfiguration();
  c.set_supports(4, 5);
  EXPECT_THAT(errorOf(c), HasSubstr("supports[4] (sphere 1) = 5 is out of range"));
  c = smallConfiguration();
  c.set_supports(3, 1);
  EXPECT_THAT(errorOf(c), HasSubstr("cannot support itself"));
  c = smallConfiguration();
  c.set_supports(4, 0);
  EXPECT_THAT(errorOf(c), HasSubstr("same support twice"));
  c = smallConfiguration();
  c.set_supports(0, kUnstableId);
  EXPECT_THAT(errorOf(c), HasSubstr("mixes UNSTABLE"));
}

TEST(ConfigurationValidator, RejectsNonFiniteCoordinates) {
  auto c = smallConfiguration();
  c.set_positions(2, std::numeric_limits<double>::quiet_NaN());
  EXPECT_THAT(errorOf(c), HasSubstr("positions[2] = nan is not finite"));
  c = smallConfiguration();
  c.set_base_positions(0, std::numeric_limits<double>::infinity());
  EXPECT_THAT(errorOf(c), HasSubstr("base_positions[0] = inf"));
  // Found by the fuzzer: x = 4e236 passed, and wrapping it into the box gave garbage.
  c = smallConfiguration();
  c.set_positions(0, 4e236);
  EXPECT_THAT(errorOf(c), HasSubstr("is more than 10⁹ diameters from the origin"));
}

TEST(ConfigurationValidator, RejectsBadBoxAndVersion) {
  auto c = smallConfiguration();
  c.mutable_box()->set_lx(-1);
  EXPECT_THAT(errorOf(c), HasSubstr("box.lx"));
  // Found by the fuzzer: a box 3.4e38σ wide passed, and the φ columns then overflowed an int.
  c = smallConfiguration();
  c.mutable_box()->set_ly(3.4e38);
  EXPECT_THAT(errorOf(c), HasSubstr("more than 10⁶ diameters"));
  c = smallConfiguration();
  c.mutable_box()->set_lx(1e6);
  EXPECT_EQ(errorOf(c), "");
  c = smallConfiguration();
  c.set_schema_version(7);
  EXPECT_THAT(errorOf(c), HasSubstr("schema_version 7"));
  c = smallConfiguration();
  c.set_diameter(0);
  EXPECT_THAT(errorOf(c), HasSubstr("diameter"));
}

TEST(ConfigurationValidator, AcceptsUnstableAndFloor) {
  auto c = smallConfiguration();
  for (int k = 3; k < 6; ++k) c.set_supports(k, kUnstableId);
  EXPECT_EQ(errorOf(c), "");
  for (int k = 0; k < 3; ++k) c.set_supports(k, kFloorId);
  EXPECT_EQ(errorOf(c), "");
}

}  // namespace
}  // namespace arches::schema
