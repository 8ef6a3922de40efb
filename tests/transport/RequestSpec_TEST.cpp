// Descriptor-group lists on the command line.
#include <gtest/gtest.h>

#include "arches/transport/RequestSpec.h"

namespace arches::transport {
namespace {

TEST(RequestSpec, AllSetsEveryGroup) {
  const auto r = parseRequestSpec("all");
  EXPECT_TRUE(r.sphere_states() && r.bridges() && r.bridge_geometry() && r.tetrahedra() && r.packing_fraction() &&
              r.crystallinity());
  EXPECT_FALSE(r.pair_distribution()) << "the g(r) diagnostic is not stored, so not part of all";
  EXPECT_EQ(describeRequest(r), "states,bridges,geometry,tetrahedra,phi,crystallinity");
}

TEST(RequestSpec, CrystallinityAlone) {
  const auto r = parseRequestSpec("crystallinity");
  EXPECT_TRUE(r.crystallinity());
  EXPECT_FALSE(r.sphere_states() || r.bridges() || r.packing_fraction());
  EXPECT_EQ(describeRequest(r), "crystallinity");
}

TEST(RequestSpec, GeometryImpliesBridges) {
  const auto r = parseRequestSpec("geometry");
  EXPECT_TRUE(r.bridges());
  EXPECT_FALSE(r.sphere_states());
}

TEST(RequestSpec, UnknownOrEmptyIsAnError) {
  EXPECT_THROW(parseRequestSpec("states,bogus"), std::invalid_argument);
  EXPECT_THROW(parseRequestSpec(""), std::invalid_argument);
  EXPECT_THROW(parseRequestSpec(",,"), std::invalid_argument);
}

}  // namespace
}  // namespace arches::transport
