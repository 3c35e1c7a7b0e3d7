#include <gtest/gtest.h>

#include <cmath>

#include "common/config.hpp"
#include "common/envelope.hpp"
#include "common/number_text.hpp"
#include "common/rng.hpp"
#include "master/outputs.hpp"

namespace longjump {
namespace {

TEST(Envelope, RoundTripStampsTheVersion) {
  v1::Envelope e;
  e.mutable_task()->set_task_id(42);
  e.mutable_task()->set_genome(std::string("\x00\x01", 2));
  const auto decoded = decode_envelope(encode_envelope(e));
  ASSERT_TRUE(decoded.envelope.has_value()) << decoded.error;
  EXPECT_EQ(decoded.envelope->protocol_version(), v1::PROTOCOL_VERSION_CURRENT);
  EXPECT_EQ(decoded.envelope->task().task_id(), 42u);
}

TEST(Envelope, RejectsWrongVersionNoBodyAndOversize) {
  v1::Envelope e;
  e.mutable_heartbeat();
  e.set_protocol_version(static_cast<v1::ProtocolVersion>(7));
  const auto wrong = decode_envelope(e.SerializeAsString());
  EXPECT_FALSE(wrong.envelope.has_value());
  EXPECT_EQ(wrong.failure, DecodeFailure::kWrongVersion);
  EXPECT_NE(wrong.error.find("version 7"), std::string::npos);

  v1::Envelope empty;
  const auto no_body = decode_envelope(encode_envelope(empty));
  EXPECT_FALSE(no_body.envelope.has_value());
  EXPECT_EQ(no_body.failure, DecodeFailure::kNoBody);

  const auto huge = decode_envelope(std::string(kMaxMessageBytes + 1, '\0'));
  EXPECT_FALSE(huge.envelope.has_value());
  EXPECT_EQ(huge.failure, DecodeFailure::kOversized);
  EXPECT_NE(huge.error.find("exceeds"), std::string::npos);
}

TEST(Envelope, ABodyOfANewerProtocolIsUnknownNotMissing) {
  v1::Envelope e;
  e.set_protocol_version(v1::PROTOCOL_VERSION_CURRENT);
  const std::string newer = e.SerializeAsString() + std::string("\x5a\x01\x08", 3);  // field 11
  const auto decoded = decode_envelope(newer);
  EXPECT_FALSE(decoded.envelope.has_value());
  EXPECT_EQ(decoded.failure, DecodeFailure::kUnknownBody);
}

TEST(Envelope, ARejectOfAnotherVersionIsStillRead) {
  v1::Envelope e;
  e.set_protocol_version(static_cast<v1::ProtocolVersion>(9));
  e.mutable_reject()->set_reason("this master speaks version 9");
  const auto decoded = decode_envelope(e.SerializeAsString());
  EXPECT_EQ(decoded.failure, DecodeFailure::kWrongVersion);
  ASSERT_TRUE(decoded.foreign_reject.has_value());
  EXPECT_EQ(decoded.foreign_reject->reason(), "this master speaks version 9");
}

// Unknown groups nest without end in the wire format; protobuf's default would follow 100 levels.
TEST(Envelope, NestingBeyondTheLimitIsRefusedAndTheDeepestRealMessageIsNot) {
  auto nested = [](int depth) {
    std::string bytes = encode_envelope([] {
      v1::Envelope e;
      e.mutable_heartbeat();
      return e;
    }());
    for (int i = 0; i < depth; ++i) bytes += '\x7b';  // start group, field 15
    for (int i = 0; i < depth; ++i) bytes += '\x7c';  // end group, field 15
    return bytes;
  };
  EXPECT_TRUE(decode_envelope(nested(kMaxEnvelopeNesting - 2)).envelope.has_value());
  EXPECT_EQ(decode_envelope(nested(kMaxEnvelopeNesting + 1)).failure, DecodeFailure::kNotProtobuf);
  EXPECT_EQ(decode_envelope(nested(90)).failure, DecodeFailure::kNotProtobuf);

  v1::Envelope reply;
  reply.mutable_config_reply()->set_config_hash("h");
  *reply.mutable_config_reply()->mutable_config() = make_effective(load_preset("paper-case2"));
  EXPECT_TRUE(decode_envelope(encode_envelope(reply)).envelope.has_value());
}

TEST(Envelope, RandomBytesNeverCrashAndRarelyParse) {
  Rng rng(1, 2);
  for (int i = 0; i < 20000; ++i) {
    std::string bytes(rng.below(64), '\0');
    for (auto& c : bytes) c = static_cast<char>(rng.below(256));
    const auto decoded = decode_envelope(bytes);
    if (!decoded.envelope) {
      EXPECT_FALSE(decoded.error.empty());
    }
  }
}

TEST(Outputs, NumbersRoundTripExactly) {
  Rng rng(3, 4);
  for (int i = 0; i < 10000; ++i) {
    const double v =
        (rng.uniform01() - 0.5) * std::pow(10.0, static_cast<double>(rng.below(40)) - 20);
    EXPECT_EQ(std::stod(shortest_number_text(v)), v);
  }
  EXPECT_EQ(shortest_number_text(0.5), "0.5");
  EXPECT_EQ(shortest_number_text(std::nan("")), "nan");
}

}  // namespace
}  // namespace longjump
