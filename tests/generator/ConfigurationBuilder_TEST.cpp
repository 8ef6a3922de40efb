// Message conversion: ids as the packing's (mobile first, base after, FLOOR), contacts, metadata.
#include <gtest/gtest.h>

#include "arches/core/Ids.h"
#include "arches/generator/ConfigurationBuilder.h"
#include "arches/schema/ConfigurationValidator.h"
#include "arches/schema/SchemaVersion.h"

using namespace arches;
using namespace arches::generator;

TEST(ConfigurationBuilder, EncodesIdsContactsAndInfo) {
  Packing p(PeriodicBox{6, 6}, 1.0, 2);
  p.setPosition(0, Vec3(1.5, 1, 0.5 + std::sqrt(0.75)));  // on both base spheres
  p.setPosition(1, Vec3(4, 4, 0.5));                      // on the floor
  EXPECT_EQ(p.addBase(Vec3(1, 1, 0.5)), 2);
  EXPECT_EQ(p.addBase(Vec3(2, 1, 0.5)), 3);  // touches base 2
  RunInfo info;
  info.seed = 7;
  info.run_id = "r";
  info.parameters = {{"n", "2"}};
  const std::vector<SupportIds> supports = {SupportIds{2, 3, kUnstableId}, SupportIds{kFloorId, kFloorId, kFloorId}};
  EXPECT_THROW(toConfiguration(p, {supports[0]}, info, 1 + 1e-9), std::invalid_argument);
  auto c = toConfiguration(p, supports, info, 1 + 1e-9);
  EXPECT_EQ(c.schema_version(), arches::kSchemaVersion);
  EXPECT_EQ(c.positions_size(), 6);
  EXPECT_EQ(c.base_positions_size(), 6);
  EXPECT_EQ(c.supports(0), 2);
  EXPECT_EQ(c.supports(1), 3);
  EXPECT_EQ(c.supports(3), arches::kFloorId);
  // Contacts: (0,2) (0,3) mobile-base, (1,FLOOR), (2,FLOOR) (2,3) (3,FLOOR) of the base.
  std::vector<std::pair<int, int>> pairs;
  for (int k = 0; k < c.contacts_size(); k += 2) pairs.emplace_back(c.contacts(k), c.contacts(k + 1));
  const std::vector<std::pair<int, int>> expected = {{0, 2}, {0, 3}, {1, -1}, {2, -1}, {2, 3}, {3, -1}};
  EXPECT_EQ(pairs, expected);
  EXPECT_EQ(c.generation().seed(), 7u);
  EXPECT_EQ(c.generation().kind(), arches::v1::GENERATION_KIND_SEQUENTIAL);
  EXPECT_EQ(c.generation().parameters().at("n"), "2");
  EXPECT_FALSE(c.generation().generator_version().empty());
  c.set_supports(2, 1);  // a valid triple for the validator (the test triple had a mixed slot)
  EXPECT_NO_THROW(arches::schema::validate(c));
}
