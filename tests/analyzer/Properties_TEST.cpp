// Properties that must hold on any support graph: partition, normalisation, the two <Z>, the
// base definition, and independence of sphere numbering and slot order.
#include <algorithm>
#include <cmath>
#include <map>
#include <numeric>
#include <random>
#include <set>
#include <vector>

#include <gtest/gtest.h>

#include "SyntheticPacking.h"
#include "arches/analyzer/Analyzer.h"

namespace arches::analyzer {
namespace {

using synthetic::makeSyntheticPacking;
using synthetic::SyntheticPackingOptions;

std::vector<v1::Configuration> randomPackings() {
  std::vector<v1::Configuration> out;
  for (std::uint64_t seed = 1; seed <= 6; ++seed) {
    SyntheticPackingOptions o;
    o.n_mobile = 300 + 150 * static_cast<std::int32_t>(seed);
    o.box = seed % 2 ? 6.0 : 4.0;
    o.chain_continue = 0.4 + 0.08 * static_cast<double>(seed);
    o.chain_start = 0.5 + 0.07 * static_cast<double>(seed);
    o.unstable = 0.05;
    o.seed = seed;
    out.push_back(makeSyntheticPacking(o));
  }
  return out;
}

bool supports(const v1::Configuration& c, int s, int i) {
  return s >= 0 && s < c.positions_size() / 3 &&
         (c.supports(3 * s) == i || c.supports(3 * s + 1) == i || c.supports(3 * s + 2) == i);
}

TEST(Properties, BridgesPartitionTheSpheres) {
  for (const auto& c : randomPackings()) {
    const v1::Analysis a = analyze(c, defaultRequest());
    const int n = c.positions_size() / 3;
    std::vector<int> seen(n, 0);
    for (const v1::Bridge& b : a.bridges()) {
      EXPECT_EQ(b.size(), static_cast<unsigned>(b.members_size()));
      EXPECT_TRUE(std::is_sorted(b.members().begin(), b.members().end()));
      for (int m : b.members()) {
        ++seen[m];
        EXPECT_EQ(a.sphere_bridge(m), b.label());
      }
    }
    EXPECT_TRUE(std::all_of(seen.begin(), seen.end(), [](int k) { return k == 1; }));
    EXPECT_GT(a.bridges(0).size(), 3u) << "the synthetic packing should hold multi-sphere bridges";
  }
}

TEST(Properties, SizeDistributionIsNormalisedAndZAgrees) {
  for (const auto& c : randomPackings()) {
    const v1::Analysis a = analyze(c, defaultRequest());
    double sum_pn = 0;
    for (int size = 1; size < a.size_counts_size(); ++size)
      sum_pn += static_cast<double>(size) * a.size_counts(size) / a.n_stabilised();
    EXPECT_NEAR(sum_pn, 1.0, 1e-12);
    EXPECT_NEAR(std::accumulate(a.p_alpha().begin(), a.p_alpha().end(), 0.0), 1.0, 1e-12);
    EXPECT_NEAR(a.z_mean_eq1(), a.z_mean_contacts(), 1e-12);
    EXPECT_GT(a.n_unstabilised(), 0u);
    EXPECT_LT(a.z_mean_eq1(), 6.0);
  }
}

TEST(Properties, AlphaAndBaseFollowTheirDefinitions) {
  for (const auto& c : randomPackings()) {
    const v1::Analysis a = analyze(c, defaultRequest());
    const int n = c.positions_size() / 3;
    for (int i = 0; i < n; ++i) {
      if (c.supports(3 * i) == kUnstableId) {
        EXPECT_EQ(a.sphere_alpha(i), -1);
        continue;
      }
      int alpha = 0;
      for (int k = 0; k < 3; ++k) alpha += supports(c, c.supports(3 * i + k), i);
      EXPECT_EQ(a.sphere_alpha(i), alpha);
    }
    for (const v1::Bridge& b : a.bridges()) {
      const std::set<int> members(b.members().begin(), b.members().end());
      std::set<int> expected;
      for (int m : members)
        for (int k = 0; k < 3; ++k) {
          const int s = c.supports(3 * m + k);
          if (s == kUnstableId || members.count(s)) continue;
          bool supported_by_member = false;
          for (int q : members) supported_by_member |= supports(c, s, q);  // s rests on q
          if (!supported_by_member) expected.insert(s);
        }
      EXPECT_EQ(std::set<int>(b.base().begin(), b.base().end()), expected);
    }
  }
}

// Renumbers the mobile spheres by `perm` (old id -> new id) and shuffles each support triple.
v1::Configuration permuted(const v1::Configuration& c, const std::vector<int>& perm, std::mt19937_64& rng) {
  v1::Configuration p = c;
  const int n = c.positions_size() / 3;
  for (int i = 0; i < n; ++i) {
    for (int k = 0; k < 3; ++k) p.set_positions(3 * perm[i] + k, c.positions(3 * i + k));
    std::array<int, 3> s{};
    for (int k = 0; k < 3; ++k) {
      const int id = c.supports(3 * i + k);
      s[k] = (id >= 0 && id < n) ? perm[id] : id;
    }
    std::shuffle(s.begin(), s.end(), rng);
    for (int k = 0; k < 3; ++k) p.set_supports(3 * perm[i] + k, s[k]);
  }
  return p;
}

TEST(Properties, BridgesDoNotDependOnSphereNumberingOrSlotOrder) {
  std::mt19937_64 rng(2024);
  for (const auto& c : randomPackings()) {
    const int n = c.positions_size() / 3;
    std::vector<int> perm(n);
    std::iota(perm.begin(), perm.end(), 0);
    std::shuffle(perm.begin(), perm.end(), rng);
    const v1::Analysis a = analyze(c, defaultRequest());
    const v1::Analysis b = analyze(permuted(c, perm, rng), defaultRequest());
    ASSERT_EQ(a.bridges_size(), b.bridges_size());
    EXPECT_EQ(std::vector<unsigned>(a.size_counts().begin(), a.size_counts().end()),
              std::vector<unsigned>(b.size_counts().begin(), b.size_counts().end()));
    EXPECT_DOUBLE_EQ(a.z_mean_eq1(), b.z_mean_eq1());
    // Map each original bridge's member set through perm, find it in b, compare everything.
    std::map<std::set<int>, const v1::Bridge*> by_members;
    for (const v1::Bridge& br : b.bridges()) by_members[std::set<int>(br.members().begin(), br.members().end())] = &br;
    for (const v1::Bridge& br : a.bridges()) {
      std::set<int> mapped;
      for (int m : br.members()) mapped.insert(perm[m]);
      const auto it = by_members.find(mapped);
      ASSERT_NE(it, by_members.end());
      const v1::Bridge& other = *it->second;
      std::set<int> base;
      for (int s : br.base()) base.insert(s >= 0 && s < n ? perm[s] : s);
      EXPECT_EQ(base, std::set<int>(other.base().begin(), other.base().end()));
      EXPECT_EQ(br.string_like(), other.string_like());
      EXPECT_EQ(br.wraps(), other.wraps());
      EXPECT_NEAR(br.theta(), other.theta(), 1e-9);
      EXPECT_NEAR(br.inertia(), other.inertia(), 1e-9);
      EXPECT_NEAR(br.sharpness(), other.sharpness(), 1e-9);
      EXPECT_NEAR(br.inertia_sum(), other.inertia_sum(), 1e-9);
      EXPECT_NEAR(br.sharpness_sum(), other.sharpness_sum(), 1e-9);
      EXPECT_NEAR(br.com_z(), other.com_z(), 1e-9);
    }
    // Labels sort by size first: the size sequence is identical.
    for (int l = 0; l < a.bridges_size(); ++l) EXPECT_EQ(a.bridges(l).size(), b.bridges(l).size());
  }
}

TEST(Properties, LabelOrderIsSizeDescendingThenSmallestMember) {
  for (const auto& c : randomPackings()) {
    const v1::Analysis a = analyze(c, defaultRequest());
    for (int l = 1; l < a.bridges_size(); ++l) {
      const auto& p = a.bridges(l - 1);
      const auto& q = a.bridges(l);
      EXPECT_TRUE(p.size() > q.size() || (p.size() == q.size() && p.members(0) < q.members(0)));
    }
  }
}

TEST(Properties, SumFormsAreNTimesMAndSharpnessOverRootN) {
  for (const auto& c : randomPackings()) {
    const v1::Analysis a = analyze(c, defaultRequest());
    for (const v1::Bridge& b : a.bridges()) {
      const double n = b.size();
      EXPECT_NEAR(b.inertia_sum(), n * b.inertia(), 1e-12 * (1 + b.inertia_sum())) << "bridge " << b.label();
      EXPECT_NEAR(b.sharpness_sum(), b.sharpness() / std::sqrt(n), 1e-12 * (1 + b.sharpness()))
          << "bridge " << b.label();
      if (b.size() == 1) {
        EXPECT_EQ(b.sharpness_sum(), 0.0);
      }
    }
  }
}

TEST(Properties, NoDescriptorIsNaN) {
  for (const auto& c : randomPackings()) {
    const v1::Analysis a = analyze(c, defaultRequest());
    for (const v1::Bridge& b : a.bridges()) {
      for (double v : {b.com_x(), b.com_y(), b.com_z(), b.axis_x(), b.axis_y(), b.axis_z(), b.theta(), b.inertia(),
                       b.sharpness(), b.inertia_sum(), b.sharpness_sum()})
        EXPECT_TRUE(std::isfinite(v)) << "bridge " << b.label();
      EXPECT_GE(b.axis_z(), 0.0);
    }
  }
}

}  // namespace
}  // namespace arches::analyzer
