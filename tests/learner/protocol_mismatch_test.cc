// An envelope of another protocol version is answered, not dropped (issue 25, item 11): the
// decoder tells a mismatch from other bad input, and the Reject names both versions.
#include <gtest/gtest.h>

#include "common/wire/wire.h"

namespace dronerl {
namespace {

TEST(ProtocolMismatch, AnotherVersionIsAMismatchAnsweredWithBothVersions) {
  wire::Envelope old;
  old.set_protocol_version(static_cast<wire::ProtocolVersion>(2));
  old.mutable_heartbeat()->set_policy_version(5);
  const std::string bytes = old.SerializeAsString();
  WireLimits limits;
  wire::Envelope decoded;
  const Status status = DecodeEnvelope(bytes.data(), bytes.size(), limits, &decoded);
  ASSERT_FALSE(status.ok());
  EXPECT_EQ(status.code(), Status::Code::kMismatch);
  const auto reject = ProtocolMismatchReject(status, decoded);
  ASSERT_TRUE(reject.has_value());
  ASSERT_TRUE(reject->has_reject());
  EXPECT_EQ(reject->reject().peer_protocol_version(), 2u);
  EXPECT_EQ(reject->reject().learner_protocol_version(),
            static_cast<uint32_t>(wire::PROTOCOL_VERSION_CURRENT));
  const std::string& reason = reject->reject().reason();
  EXPECT_NE(reason.find("speaks 2"), std::string::npos) << reason;
  EXPECT_NE(reason.find("speaks " + std::to_string(wire::PROTOCOL_VERSION_CURRENT)),
            std::string::npos)
      << reason;
}

TEST(ProtocolMismatch, OtherBadInputGetsNoReject) {
  const std::string garbage = "\xff\x01 not an envelope";
  WireLimits limits;
  wire::Envelope decoded;
  const Status status = DecodeEnvelope(garbage.data(), garbage.size(), limits, &decoded);
  ASSERT_FALSE(status.ok());
  EXPECT_FALSE(ProtocolMismatchReject(status, decoded).has_value());
}

TEST(ProtocolMismatch, APeerReadsTheReasonOfARejectOfAnotherVersion) {
  wire::Envelope reject;
  reject.set_protocol_version(static_cast<wire::ProtocolVersion>(99));
  reject.mutable_reject()->set_reason("protocol version mismatch: upgrade");
  const std::string bytes = reject.SerializeAsString();
  WireLimits limits;
  wire::Envelope decoded;
  const Status status = DecodeEnvelope(bytes.data(), bytes.size(), limits, &decoded);
  EXPECT_NE(status.message().find("the other side says: protocol version mismatch"),
            std::string::npos)
      << status.message();
}

}  // namespace
}  // namespace dronerl
