// Bridge tracking on synthetic sequences whose events are known by construction.
#include <gtest/gtest.h>

#include <map>

#include "arches/analyzer/BridgeTracker.h"

namespace arches::analyzer {
namespace {

TrackedFrame frame(std::uint64_t sequence, std::vector<std::vector<std::int64_t>> sets) {
  TrackedFrame f;
  f.key = static_cast<std::int64_t>(100 + sequence);
  f.sequence = sequence;
  f.cycle = static_cast<std::int64_t>(10 * sequence);
  for (std::size_t k = 0; k < sets.size(); ++k) f.bridges.push_back({static_cast<std::int64_t>(k), sets[k]});
  return f;
}

std::map<std::int64_t, std::int64_t> byLabel(const FrameAssignment& a) {
  return {a.label_track.begin(), a.label_track.end()};
}

std::vector<std::string> kinds(const std::vector<TrackEvent>& events) {
  std::vector<std::string> out;
  for (const auto& e : events) out.push_back(name(e.kind));
  return out;
}

TEST(BridgeTracker, FirstFrameStartsTracksWithoutEvents) {
  BridgeTracker tracker;
  std::vector<TrackEvent> events;
  const auto a = tracker.add(frame(0, {{1, 2, 3}, {4, 5}, {6}}), events);
  EXPECT_TRUE(events.empty());
  EXPECT_EQ(byLabel(a), (std::map<std::int64_t, std::int64_t>{{0, 0}, {1, 1}, {2, -1}}));  // {6}: below min_size
  ASSERT_EQ(tracker.tracks().size(), 2u);
  EXPECT_EQ(tracker.tracks()[0].born_by, "start");
}

TEST(BridgeTracker, AnUnchangedOrRelabelledBridgeSurvives) {
  BridgeTracker tracker;
  std::vector<TrackEvent> events;
  tracker.add(frame(0, {{1, 2, 3}, {4, 5}}), events);
  // Same sets, other labels, other order within the set.
  const auto a = tracker.add(frame(1, {{5, 4}, {3, 1, 2}}), events);
  EXPECT_EQ(kinds(events), (std::vector<std::string>{"survive", "survive"}));
  EXPECT_EQ(byLabel(a), (std::map<std::int64_t, std::int64_t>{{0, 1}, {1, 0}}));
  for (const auto& e : events) EXPECT_DOUBLE_EQ(e.jaccard, 1.0);
  const auto tracks = tracker.tracks();
  EXPECT_EQ(tracks[0].frames, 2);
  EXPECT_EQ(tracks[0].last_cycle, 10);
  EXPECT_EQ(tracks[0].ended_by, "end");
}

TEST(BridgeTracker, LosingOrGainingAMemberIsShrinkOrGrowth) {
  BridgeTracker tracker;
  std::vector<TrackEvent> events;
  tracker.add(frame(0, {{1, 2, 3, 4}, {7, 8}}), events);
  tracker.add(frame(1, {{1, 2, 3}, {4}, {7, 8, 9}}), events);
  ASSERT_EQ(kinds(events), (std::vector<std::string>{"shrink", "grow"}));
  EXPECT_DOUBLE_EQ(events[0].jaccard, 0.75);
  EXPECT_EQ(events[0].size_before, 4);
  EXPECT_EQ(events[0].size_after, 3);
  EXPECT_EQ(events[0].cycle, 10);
  events.clear();
  tracker.add(frame(2, {{1, 2, 9}, {7, 8, 3}}), events);  // same sizes, one member swapped each
  EXPECT_EQ(kinds(events), (std::vector<std::string>{"exchange", "exchange"}));
}

TEST(BridgeTracker, TwoBridgesMerge) {
  BridgeTracker tracker;
  std::vector<TrackEvent> events;
  tracker.add(frame(0, {{1, 2, 3}, {4, 5, 6}}), events);
  const auto a = tracker.add(frame(1, {{1, 2, 3, 4, 5, 6}}), events);
  // J = 1/2 with both: the tie goes to the larger overlap, then the lower index.
  ASSERT_EQ(kinds(events), (std::vector<std::string>{"grow", "merge"}));
  EXPECT_EQ(events[0].track, 0);
  EXPECT_EQ(events[1].track, 1);
  EXPECT_EQ(events[1].other_track, 0);
  EXPECT_EQ(byLabel(a).at(0), 0);
  EXPECT_EQ(tracker.tracks()[1].ended_by, "merge");
  EXPECT_EQ(tracker.tracks()[1].ended_cycle, 10);
}

TEST(BridgeTracker, ThreeSmallBridgesMergeIntoANewTrack) {
  BridgeTracker tracker;
  std::vector<TrackEvent> events;
  tracker.add(frame(0, {{1, 2}, {3, 4}, {5, 6}}), events);
  tracker.add(frame(1, {{1, 2, 3, 4, 5, 6}}), events);  // J = 1/3 < 1/2 with each
  ASSERT_EQ(kinds(events), (std::vector<std::string>{"merge", "merge", "merge"}));
  const auto tracks = tracker.tracks();
  ASSERT_EQ(tracks.size(), 4u);
  EXPECT_EQ(tracks[3].born_by, "merge");
  for (const auto& e : events) EXPECT_EQ(e.other_track, 3);
}

TEST(BridgeTracker, OneBridgeSplits) {
  BridgeTracker tracker;
  std::vector<TrackEvent> events;
  tracker.add(frame(0, {{1, 2, 3, 4, 5, 6}}), events);
  tracker.add(frame(1, {{1, 2, 3}, {4, 5, 6}}), events);
  ASSERT_EQ(kinds(events), (std::vector<std::string>{"shrink", "split"}));
  EXPECT_EQ(events[1].other_track, 0);
  EXPECT_EQ(tracker.tracks()[1].born_by, "split");
}

TEST(BridgeTracker, DisjointSetsAreDeathAndBirth) {
  BridgeTracker tracker;
  std::vector<TrackEvent> events;
  tracker.add(frame(0, {{1, 2}}), events);
  tracker.add(frame(1, {{7, 8}, {1}}), events);
  ASSERT_EQ(kinds(events), (std::vector<std::string>{"birth", "death"}));
  const auto tracks = tracker.tracks();
  EXPECT_EQ(tracks[0].ended_by, "death");
  EXPECT_EQ(tracks[0].ended_cycle, 10);
  EXPECT_EQ(tracks[1].born_by, "birth");
}

TEST(BridgeTracker, TheThresholdDecidesWhatStillCountsAsTheSameBridge) {
  for (const double threshold : {0.5, 0.8}) {
    BridgeTracker tracker({2, threshold});
    std::vector<TrackEvent> events;
    tracker.add(frame(0, {{1, 2, 3, 4}}), events);
    tracker.add(frame(1, {{1, 2, 3}}), events);  // J = 0.75
    if (threshold <= 0.75) {
      EXPECT_EQ(kinds(events), (std::vector<std::string>{"shrink"}));
    } else {
      EXPECT_EQ(kinds(events), (std::vector<std::string>{"birth", "death"}));
    }
  }
  EXPECT_THROW(BridgeTracker({2, 0.0}), std::invalid_argument);
  EXPECT_THROW(BridgeTracker({0, 0.5}), std::invalid_argument);
}

TEST(BridgeTracker, RefusesFramesOutOfOrderAndSpheresInTwoBridges) {
  BridgeTracker tracker;
  std::vector<TrackEvent> events;
  tracker.add(frame(3, {{1, 2}}), events);
  EXPECT_THROW(tracker.add(frame(3, {{1, 2}}), events), std::invalid_argument);
  EXPECT_THROW(tracker.add(frame(4, {{1, 2}, {2, 3}}), events), std::invalid_argument);
  EXPECT_THROW(tracker.add(frame(5, {{1, 1}}), events), std::invalid_argument);
}

}  // namespace
}  // namespace arches::analyzer
