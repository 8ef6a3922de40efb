// Envelope framing: what decode accepts and the reason category of everything it refuses.
#include <gtest/gtest.h>

#include "arches/transport/Envelope.h"
#include "arches/transport/Rejections.h"

namespace arches::transport {
namespace {

v1::Envelope workEnvelope() {
  v1::Envelope e;
  e.mutable_work()->set_stream_id("s");
  e.mutable_work()->set_item(7);
  e.mutable_work()->set_configuration(std::string(100, 'x'));
  return e;
}

std::string categoryOf(const zmq::message_t& frame, std::size_t max, v1::Envelope::BodyCase body) {
  try {
    decode(frame, max, body);
  } catch (const RejectedMessage& e) {
    return e.category;
  }
  return "accepted";
}

TEST(Envelope, RoundTripStampsProtocolVersion) {
  const zmq::message_t frame = encode(workEnvelope());
  const v1::Envelope back = decode(frame, 1 << 20, v1::Envelope::kWork);
  EXPECT_EQ(back.protocol_version(), kProtocolVersion);
  EXPECT_EQ(back.work().item(), 7u);
  EXPECT_EQ(back.work().configuration().size(), 100u);
}

TEST(Envelope, OversizedFrameIsRejectedBeforeParsing) {
  const zmq::message_t frame = encode(workEnvelope());
  EXPECT_EQ(categoryOf(frame, frame.size() - 1, v1::Envelope::kWork), "oversized");
  EXPECT_EQ(categoryOf(frame, frame.size(), v1::Envelope::kWork), "accepted");
}

TEST(Envelope, TruncatedAndRandomBytesAreUndecodable) {
  const zmq::message_t frame = encode(workEnvelope());
  zmq::message_t truncated(frame.data(), frame.size() / 2);
  EXPECT_EQ(categoryOf(truncated, 1 << 20, v1::Envelope::kWork), "undecodable");
  const std::string junk = "\xff\xff\xff\xff\xff\xff\xff\xff\xff\xff\x01";
  zmq::message_t random(junk.data(), junk.size());
  EXPECT_EQ(categoryOf(random, 1 << 20, v1::Envelope::kWork), "undecodable");
}

TEST(Envelope, WrongVersionEmptyBodyAndWrongBodyAreRefused) {
  v1::Envelope e = workEnvelope();
  e.set_protocol_version(99);
  EXPECT_EQ(categoryOf(encode(e), 1 << 20, v1::Envelope::kWork), "protocol");
  v1::Envelope empty;
  empty.set_protocol_version(kProtocolVersion);
  EXPECT_EQ(categoryOf(encode(empty), 1 << 20, v1::Envelope::kWork), "unexpected");
  EXPECT_EQ(categoryOf(encode(workEnvelope()), 1 << 20, v1::Envelope::kResult), "unexpected");
  zmq::message_t nothing;
  EXPECT_EQ(categoryOf(nothing, 1 << 20, v1::Envelope::kWork), "protocol");
}

TEST(Rejections, CountsByCategory) {
  Rejections r("test");
  r.record("sock", RejectedMessage("oversized", "big"));
  r.record("sock", RejectedMessage("oversized", "big"));
  r.record("sock", RejectedMessage("undecodable", "junk"));
  EXPECT_EQ(r.total(), 3u);
  EXPECT_EQ(r.count("oversized"), 2u);
  EXPECT_EQ(r.summary(), "oversized=2 undecodable=1");
}

}  // namespace
}  // namespace arches::transport
