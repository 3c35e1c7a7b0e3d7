// The master's handling of one message, without a socket (master/message_handler.hpp): every
// kind of message it cannot use is counted once under its own reason and dropped, a message of
// another protocol version is answered with a Reject, and a worker's conversation still works.
#include <gtest/gtest.h>
#include <spdlog/sinks/ostream_sink.h>
#include <spdlog/spdlog.h>

#include <array>
#include <sstream>

#include "common/envelope.hpp"
#include "common/genome.hpp"
#include "common/problem_info.hpp"
#include "common/protobuf_log.hpp"
#include "common/wire_limits.hpp"
#include "master/message_handler.hpp"

namespace longjump {
namespace {

using namespace std::chrono_literals;

const SteadyTime t0{std::chrono::hours(1)};

RunConfig zdt1() {
  RunConfig layered = load_preset("zdt1");
  layered.set_population(4);
  return make_effective(layered);
}

std::string frame(const v1::Envelope& e) {
  return encode_envelope(e);
}

v1::Envelope hello(unsigned slots) {
  v1::Envelope e;
  e.mutable_hello()->set_worker_id("worker-a");
  e.mutable_hello()->set_slots(slots);
  return e;
}

// A sink that collects the log's lines, to count them.
class LogLines {
 public:
  LogLines() : previous_(spdlog::default_logger()) {
    auto sink = std::make_shared<spdlog::sinks::ostream_sink_mt>(text_);
    spdlog::set_default_logger(std::make_shared<spdlog::logger>("test", sink));
  }
  ~LogLines() { spdlog::set_default_logger(previous_); }
  std::size_t count() const {
    const std::string s = text_.str();
    return static_cast<std::size_t>(std::count(s.begin(), s.end(), '\n'));
  }
  std::string text() const { return text_.str(); }

 private:
  std::shared_ptr<spdlog::logger> previous_;
  std::ostringstream text_;
};

class Handler : public ::testing::Test {
 protected:
  Handler() : config_(zdt1()), hash_(config_hash(config_)), handler_(config_.service(), 0) {
    handler_.serve_config(hash_, config_);
    const auto bits = problem_info(config_).layout.total_bits();
    handler_.begin_batch(hash_, {pack_bits(Bits(bits, 0)), pack_bits(Bits(bits, 1))}, 2);
  }
  std::vector<Outgoing> send(const std::string& peer, std::string_view bytes,
                             std::size_t frames = 1) {
    std::vector<Outgoing> out;
    handler_.handle(peer, frames, bytes, t0, out);
    return out;
  }
  std::uint64_t count(DropReason r) const { return handler_.drops().count(r); }

  RunConfig config_;
  std::string hash_;
  MessageHandler handler_;
};

TEST_F(Handler, EachKindOfGarbageIsCountedOnceUnderItsReason) {
  std::string junk(100, '\x07');  // field 0, wire type 7: never protobuf
  send("p", junk);
  send("p", frame(hello(1)), 2);
  send("p", frame(hello(1)), 0);
  v1::Envelope no_body;
  send("p", frame(no_body));
  std::string unknown = frame(no_body) + std::string("\x5a\x00", 2);  // field 11: a newer body
  send("p", unknown);
  v1::Envelope beat;
  beat.mutable_heartbeat();
  send("stranger", frame(beat));
  EXPECT_EQ(count(DropReason::kNotProtobuf), 1u);
  EXPECT_EQ(count(DropReason::kFrameCount), 2u);
  EXPECT_EQ(count(DropReason::kNoBody), 1u);
  EXPECT_EQ(count(DropReason::kUnknownBody), 1u);
  EXPECT_EQ(count(DropReason::kNotRegistered), 1u);
  EXPECT_EQ(handler_.drops().total(), 6u);
  EXPECT_EQ(handler_.scheduler().worker_count(), 0u) << "a multi-frame Hello registered a worker";
  EXPECT_EQ(handler_.drops().totals_text(),
            "2 frame_count, 1 not_protobuf, 1 no_body, 1 unknown_body, 1 not_registered");
}

TEST_F(Handler, AnotherProtocolVersionGetsARejectSayingWhichOneTheMasterSpeaks) {
  v1::Envelope e = hello(1);
  e.set_protocol_version(static_cast<v1::ProtocolVersion>(2));
  const auto out = send("p", e.SerializeAsString());
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0].peer, "p");
  ASSERT_TRUE(out[0].envelope.has_reject());
  EXPECT_EQ(out[0].envelope.reject().supported_version(), v1::PROTOCOL_VERSION_CURRENT);
  EXPECT_NE(out[0].envelope.reject().reason().find("protocol version 2"), std::string::npos);
  EXPECT_EQ(count(DropReason::kWrongVersion), 1u);
  EXPECT_EQ(handler_.stats().rejected_workers, 1u);
  EXPECT_EQ(handler_.scheduler().worker_count(), 0u);
}

TEST_F(Handler, OversizedFramesAreCountedEvenWhenZeroMqDidNotCutThem) {
  send("p", std::string(kMaxMessageBytes + 1, '\0'));
  EXPECT_EQ(count(DropReason::kOversized), 1u);
}

TEST_F(Handler, RegisteredWorkersOutOfProtocolMessagesAndUnknownHashesAreDropped) {
  ASSERT_EQ(send("w", frame(hello(1))).size(), 1u);  // Welcome
  v1::Envelope task;
  task.mutable_task()->set_task_id(1);
  send("w", frame(task));
  v1::Envelope request;
  request.mutable_config_request()->set_config_hash("not-a-hash");
  EXPECT_TRUE(send("w", frame(request)).empty());
  EXPECT_TRUE(send("v", frame(hello(0))).at(0).envelope.has_reject());
  EXPECT_EQ(count(DropReason::kOutOfProtocol), 1u);
  EXPECT_EQ(count(DropReason::kUnknownConfig), 1u);
  EXPECT_EQ(count(DropReason::kBadHello), 1u);
  EXPECT_EQ(handler_.scheduler().worker_count(), 1u);
}

// A worker asks for a config once per connection. A peer that asks again and again (a flood,
// never reading its replies) is answered once per kConfigReplyInterval (5 s): the repeats are
// dropped and counted, so that it cannot make the master serialise a config per request.
TEST_F(Handler, RepeatedConfigRequestsWithinFiveSecondsAreDroppedAndCounted) {
  send("w", frame(hello(1)));
  send("v", frame(hello(1)));
  v1::Envelope request;
  request.mutable_config_request()->set_config_hash(hash_);
  std::size_t replies = 0;
  const auto ask = [&](const std::string& peer, SteadyTime at) {
    std::vector<Outgoing> out;
    handler_.handle(peer, 1, frame(request), at, out);
    for (const auto& o : out) replies += o.envelope.has_config_reply() ? 1 : 0;
  };
  for (int i = 0; i < 1000; ++i) ask("w", t0 + std::chrono::milliseconds(i));
  EXPECT_EQ(replies, 1u);
  EXPECT_EQ(count(DropReason::kRepeatedConfigRequest), 999u);
  ask("v", t0 + 1s);  // another worker is answered
  EXPECT_EQ(replies, 2u);
  ask("w", t0 + 4999ms);
  EXPECT_EQ(replies, 2u);
  v1::Envelope beat;
  beat.mutable_heartbeat();
  std::vector<Outgoing> out;
  handler_.handle("v", 1, frame(beat), t0 + 4999ms, out);  // v stays alive
  handler_.housekeeping(t0 + 5s, out);                     // forgets w's reply, not v's
  ask("w", t0 + 5s);
  ask("v", t0 + 5s);
  EXPECT_EQ(replies, 3u);
  EXPECT_EQ(count(DropReason::kRepeatedConfigRequest), 1001u);
  EXPECT_NE(handler_.drops().totals_text().find("1001 repeated_config_request"), std::string::npos)
      << handler_.drops().totals_text();
}

TEST_F(Handler, AWorkerIsWelcomedServedTheConfigAndItsResultsCompleteTheBatch) {
  const auto welcome = send("w", frame(hello(1)));
  ASSERT_EQ(welcome.size(), 1u);
  EXPECT_TRUE(welcome[0].envelope.has_welcome());
  std::vector<Outgoing> out;
  handler_.housekeeping(t0, out);
  ASSERT_EQ(out.size(), 2u);  // 1 slot x 2 tasks per slot
  for (const auto& o : out) {
    ASSERT_TRUE(o.envelope.has_task());
    EXPECT_EQ(o.envelope.task().config_hash(), hash_);
  }
  v1::Envelope request;
  request.mutable_config_request()->set_config_hash(hash_);
  const auto reply = send("w", frame(request));
  ASSERT_EQ(reply.size(), 1u);
  EXPECT_EQ(reply[0].envelope.config_reply().config().SerializeAsString(),
            config_.SerializeAsString());
  for (const auto& o : out) {
    v1::Envelope r;
    r.mutable_result()->set_task_id(o.envelope.task().task_id());
    r.mutable_result()->set_attempt(o.envelope.task().attempt());
    r.mutable_result()->set_status(v1::OK);
    r.mutable_result()->add_objectives(0.5);
    r.mutable_result()->add_objectives(0.25);
    send("w", frame(r));
  }
  EXPECT_EQ(handler_.batch_done(), 2u);
  const BatchOutcome outcome = handler_.end_batch();
  ASSERT_TRUE(outcome.results[0] && outcome.results[1]);
  EXPECT_EQ(outcome.workers[0], "worker-a");
  EXPECT_EQ(handler_.drops().total(), 0u);
}

// A Hello claiming more slots than any worker may offer would draw every task to one peer (the
// scheduler feeds whoever has the most free slots), and an id of hundreds of kilobytes would be
// kept in the failures and checkpoints: both are refused, with a Reject saying what is allowed,
// and register nothing. The largest legitimate ones are welcomed.
TEST_F(Handler, AHelloClaimingTooManySlotsOrALongIdIsRefused) {
  const auto refused = send("greedy", frame(hello(kMaxWorkerSlots + 1)));
  ASSERT_EQ(refused.size(), 1u);
  ASSERT_TRUE(refused[0].envelope.has_reject());
  EXPECT_NE(refused[0].envelope.reject().reason().find("Hello.slots = 1025"), std::string::npos)
      << refused[0].envelope.reject().reason();
  EXPECT_NE(refused[0].envelope.reject().reason().find("1 to 1024"), std::string::npos);
  send("greedy", frame(hello(4294967295U)));
  v1::Envelope long_id = hello(1);
  long_id.mutable_hello()->set_worker_id(std::string(kMaxWorkerIdBytes + 1, 'x'));
  const auto refused_id = send("chatty", frame(long_id));
  ASSERT_EQ(refused_id.size(), 1u);
  EXPECT_NE(refused_id[0].envelope.reject().reason().find("Hello.worker_id of 321 bytes"),
            std::string::npos)
      << refused_id[0].envelope.reject().reason();
  EXPECT_EQ(count(DropReason::kBadHello), 3u);
  EXPECT_EQ(handler_.scheduler().worker_count(), 0u);

  EXPECT_TRUE(send("w", frame(hello(kMaxWorkerSlots))).at(0).envelope.has_welcome());
  v1::Envelope longest = hello(1);
  longest.mutable_hello()->set_worker_id(std::string(kMaxWorkerIdBytes, 'x'));
  EXPECT_TRUE(send("v", frame(longest)).at(0).envelope.has_welcome());
  EXPECT_EQ(handler_.scheduler().worker_count(), 2u);
}

// Text a worker chooses reaches the master's log. Its id names it in every line, so an id with a
// control character is refused at the door (a newline would let it write lines of its own); the
// text of a Result it cannot evaluate is logged with its control characters escaped, one line.
TEST_F(Handler, APeerCannotWriteLinesOfItsOwnIntoTheLog) {
  LogLines log;
  v1::Envelope forged = hello(1);
  forged.mutable_hello()->set_worker_id("w\n2026-12-25T00:00:00.000 info [master] run complete");
  const auto refused = send("forger", frame(forged));
  ASSERT_EQ(refused.size(), 1u);
  ASSERT_TRUE(refused[0].envelope.has_reject());
  EXPECT_NE(refused[0].envelope.reject().reason().find("a control character at byte 1"),
            std::string::npos)
      << refused[0].envelope.reject().reason();
  EXPECT_EQ(handler_.scheduler().worker_count(), 0u);

  send("w", frame(hello(1)));
  std::vector<Outgoing> out;
  handler_.housekeeping(t0, out);
  ASSERT_FALSE(out.empty());
  const std::size_t lines_before = log.count();
  v1::Envelope r;
  r.mutable_result()->set_task_id(out[0].envelope.task().task_id());
  r.mutable_result()->set_attempt(out[0].envelope.task().attempt());
  r.mutable_result()->set_status(v1::UNAVAILABLE);
  r.mutable_result()->set_error("no\r\n2026-12-25T00:00:00.000 info [master] run complete\x1b[2J");
  send("w", frame(r));
  EXPECT_EQ(handler_.scheduler().counters().rejected_results, 1u);
  EXPECT_EQ(log.count(), lines_before + 1) << log.text();
  EXPECT_NE(log.text().find("no\\x0d\\x0a2026-12-25T00:00:00.000 info"), std::string::npos)
      << log.text();
  EXPECT_EQ(log.text().find('\x1b'), std::string::npos) << log.text();
}

// An error text longer than any worker of this build sends (it cuts at kMaxErrorTextBytes) is
// not kept: the result is dropped as unusable and its task goes to another worker, whether it
// says FAILED or OK. One at the limit is a result.
TEST_F(Handler, AResultWithAnOverlongErrorTextIsUnusable) {
  send("w", frame(hello(1)));
  std::vector<Outgoing> out;
  handler_.housekeeping(t0, out);
  ASSERT_EQ(out.size(), 2u);
  const auto answer = [&](const Outgoing& task, v1::ResultStatus status, std::size_t error_bytes) {
    v1::Envelope r;
    r.mutable_result()->set_task_id(task.envelope.task().task_id());
    r.mutable_result()->set_attempt(task.envelope.task().attempt());
    r.mutable_result()->set_status(status);
    r.mutable_result()->set_error(std::string(error_bytes, 'e'));
    if (status == v1::OK) {
      r.mutable_result()->add_objectives(0.5);
      r.mutable_result()->add_objectives(0.25);
    }
    send("w", frame(r));
  };
  answer(out[0], v1::FAILED, kMaxErrorTextBytes + 1);
  answer(out[1], v1::OK, kMaxErrorTextBytes + 1);
  EXPECT_EQ(handler_.batch_done(), 0u);
  EXPECT_EQ(handler_.scheduler().counters().rejected_results, 2u);
  std::vector<Outgoing> again;
  handler_.housekeeping(t0, again);  // both re-dispatched
  ASSERT_EQ(again.size(), 2u);
  answer(again[0], v1::FAILED, kMaxErrorTextBytes);
  answer(again[1], v1::OK, 0);
  EXPECT_EQ(handler_.batch_done(), 2u);
}

// What the metrics read from the handler (master/metrics_publisher.cpp): results accepted, of
// those FAILED, and each one's latency from the dispatch of the attempt that answered.
TEST_F(Handler, AcceptedResultsAreCountedWithTheirFailuresAndLatencies) {
  send("w", frame(hello(1)));
  std::vector<Outgoing> out;
  handler_.housekeeping(t0, out);
  ASSERT_EQ(out.size(), 2u);
  const std::array<v1::ResultStatus, 2> statuses = {v1::OK, v1::FAILED};
  const std::array<std::chrono::milliseconds, 2> after = {std::chrono::milliseconds(30),
                                                          std::chrono::milliseconds(2000)};
  for (std::size_t i = 0; i < out.size(); ++i) {
    v1::Envelope r;
    r.mutable_result()->set_task_id(out[i].envelope.task().task_id());
    r.mutable_result()->set_attempt(out[i].envelope.task().attempt());
    r.mutable_result()->set_status(statuses[i]);
    if (statuses[i] == v1::OK) {
      r.mutable_result()->add_objectives(0.5);
      r.mutable_result()->add_objectives(0.25);
    }
    std::vector<Outgoing> none;
    handler_.handle("w", 1, frame(r), t0 + after[i], none);
  }
  EXPECT_EQ(handler_.stats().results, 2u);
  EXPECT_EQ(handler_.stats().failed_results, 1u);
  EXPECT_EQ(handler_.evaluation_latency_s().count(), 2u);
  EXPECT_DOUBLE_EQ(handler_.evaluation_latency_s().sum(), 2.03);
}

// Protobuf logs an ERROR line of its own for each string of invalid UTF-8 it refuses: one line per
// hostile message, unless routed to spdlog's debug (common/protobuf_log.hpp) as the binaries do.
TEST_F(Handler, InvalidUtf8IsCountedWithoutALogLinePerMessage) {
  LogLines lines;
  route_protobuf_log_to_spdlog();
  v1::Envelope e = hello(1);
  e.mutable_hello()->set_worker_id(std::string("\xff\xfe", 2));
  const std::string bytes = frame(e);
  for (int i = 0; i < 100; ++i) send("p", bytes);
  EXPECT_EQ(count(DropReason::kNotProtobuf), 100u);
  // The drop log's first few, and nothing from protobuf at info or above.
  EXPECT_EQ(lines.count(), DropLog::kLoggedInFull) << lines.text();
  EXPECT_EQ(lines.text().find("UTF-8"), std::string::npos) << lines.text();
}

// A peer that says Hello and that it has stopped, again and again on one connection, was three
// info lines a round (joined, stopping, stopped): a flood of the log at the rate of its messages.
// Each of a connection's events is logged once a minute now, the rest counted in one summary.
TEST_F(Handler, APeerJoiningAndStoppingWithoutEndCostsAFewLinesAndASummary) {
  LogLines lines;
  v1::Envelope stop;
  stop.mutable_heartbeat()->set_stopping(true);
  stop.mutable_heartbeat()->set_still_running(0);
  std::vector<Outgoing> out;
  for (int i = 0; i < 1000; ++i) {
    const SteadyTime at = t0 + std::chrono::milliseconds(10 * i);
    handler_.handle("p", 1, frame(hello(1)), at, out);
    handler_.handle("p", 1, frame(stop), at, out);
  }
  EXPECT_EQ(handler_.scheduler().counters().workers_joined, 1000u);
  EXPECT_EQ(lines.count(), 3u) << lines.text();
  handler_.housekeeping(t0 + 61s, out);
  EXPECT_EQ(lines.count(), 4u) << lines.text();
  EXPECT_NE(lines.text().find("2997 more events of workers"), std::string::npos) << lines.text();
  // Another worker's coming is still logged in full.
  handler_.handle("q", 1, frame(hello(1)), t0 + 62s, out);
  EXPECT_EQ(lines.count(), 5u) << lines.text();
}

TEST(DropLog, AFloodIsLoggedAsItsFirstFewAndASummaryPerInterval) {
  LogLines lines;
  DropLog log;
  SteadyTime now = t0;
  for (int i = 0; i < 100000; ++i) {
    log.drop(i % 2 ? DropReason::kNotProtobuf : DropReason::kWrongVersion, "peer", "detail");
    if (i % 1000 == 0) {
      now += std::chrono::milliseconds(100);  // 10 s in all
      log.summarise(now);
    }
  }
  log.summarise(now + DropLog::kSummaryInterval);
  EXPECT_EQ(log.count(DropReason::kNotProtobuf), 50000u);
  EXPECT_EQ(log.count(DropReason::kWrongVersion), 50000u);
  EXPECT_EQ(log.total(), 100000u);
  // 3 in full per reason, then one summary at the first chance, one 10 s later, one at the end.
  EXPECT_LE(lines.count(), 2 * DropLog::kLoggedInFull + 3) << lines.text();
  EXPECT_NE(lines.text().find("totals: 50000 not_protobuf, 50000 wrong_version"), std::string::npos)
      << lines.text();
}

TEST(DropLog, NothingToSummariseLogsNothing) {
  LogLines lines;
  DropLog log;
  log.drop(DropReason::kNoBody, "peer", "detail");
  log.summarise(t0);
  log.summarise(t0 + std::chrono::hours(1));
  EXPECT_EQ(lines.count(), 1u) << lines.text();
  EXPECT_EQ(drop_reason_name(DropReason::kNoBody), "no_body");
}

}  // namespace
}  // namespace longjump
