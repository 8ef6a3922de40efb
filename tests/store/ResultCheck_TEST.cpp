// Every inconsistency between an analysis and its configuration is refused with a reason.
#include <gtest/gtest.h>

#include "ResultCheck.h"
#include "StoreFixtures.h"
#include "arches/transport/Rejections.h"

namespace arches::store {
namespace {

std::string reason(const v1::AnalysedResult& r) {
  v1::Configuration c;
  try {
    checkResult(r, c);
  } catch (const transport::RejectedMessage& e) {
    return e.category;
  }
  return "accepted";
}

class ResultCheckTest : public ::testing::Test {
 protected:
  v1::Configuration config = testing::smallConfiguration("r", 0);
  v1::AnalysedResult good = testing::smallResult("s", 0, config);
};

TEST_F(ResultCheckTest, AcceptsAConsistentResult) { EXPECT_EQ(reason(good), "accepted"); }

TEST_F(ResultCheckTest, RefusesBrokenConfigurations) {
  auto r = good;
  r.set_configuration("not a configuration");
  EXPECT_EQ(reason(r), "invalid-configuration");
  auto bad = config;
  bad.set_supports(0, 17);
  r = testing::smallResult("s", 0, bad);
  EXPECT_EQ(reason(r), "invalid-configuration");
}

TEST_F(ResultCheckTest, RefusesArraysThatDisagreeWithTheConfiguration) {
  auto r = good;
  r.mutable_analysis()->add_sphere_alpha(0);
  EXPECT_EQ(reason(r), "inconsistent");
  r = good;
  r.mutable_analysis()->set_sphere_bridge(0, 5);
  EXPECT_EQ(reason(r), "inconsistent");
  r = good;
  r.mutable_analysis()->mutable_bridges(0)->add_members(77);
  r.mutable_analysis()->mutable_bridges(0)->set_size(3);
  EXPECT_EQ(reason(r), "inconsistent");
  r = good;
  r.mutable_analysis()->mutable_bridges(1)->set_label(0);
  EXPECT_EQ(reason(r), "inconsistent");
  r = good;
  r.mutable_analysis()->set_run_id("other");
  EXPECT_EQ(reason(r), "inconsistent");
  r = good;
  r.mutable_analysis()->set_n_mobile(4);
  EXPECT_EQ(reason(r), "inconsistent");
  r = good;
  r.mutable_analysis()->mutable_bridges(0)->set_base(0, 99);
  EXPECT_EQ(reason(r), "inconsistent");
  r = good;
  r.clear_stream_id();
  EXPECT_EQ(reason(r), "inconsistent");
}

TEST_F(ResultCheckTest, RefusesCrystallinityCountsThatDoNotNest) {
  auto r = good;
  r.mutable_analysis()->set_n_crystalline(4);  // of 3 mobile spheres
  EXPECT_EQ(reason(r), "inconsistent");
  r = good;
  r.mutable_analysis()->set_largest_crystal(3);  // larger than the 2 crystalline spheres
  EXPECT_EQ(reason(r), "inconsistent");
  r = good;
  r.mutable_analysis()->set_crystalline_fraction(1.5);
  EXPECT_EQ(reason(r), "inconsistent");
  r = good;
  r.mutable_analysis()->set_crystal_bonds_aligned(2);  // of 1 horizontal bond
  EXPECT_EQ(reason(r), "inconsistent");
  r = good;
  r.mutable_analysis()->set_crystal_bonds_horizontal(2);  // of 1 crystal bond
  EXPECT_EQ(reason(r), "inconsistent");
}

}  // namespace
}  // namespace arches::store
