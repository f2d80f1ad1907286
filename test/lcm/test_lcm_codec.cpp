// Decoding and checking untrusted bytes: fuzzing, malformed fields, authentication, replay,
// key files.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cmath>
#include <fstream>
#include <limits>

#include "lcm_test_support.h"
#include "wifi_map_merge/lcm/id_ranges.h"
#include "wifi_map_merge/lcm/replay_window.h"

namespace wifi_map_merge::lcm_link::test
{
namespace
{
const Bytes kKey(32, 0x5a);

/// A receiver on its own network, fed raw bytes.
struct Target
{
  explicit Target(Bytes key = {})
  {
    ReceiverOptions options;
    options.session_id = 9;
    options.key = std::move(key);
    options.clock = clock.clock();
    options.logger = log.logger();
    receiver = std::make_unique<VertexReceiver>(network.endpoint(), options);
    receiver->onVertex([this](const ReceivedVertex& vertex) { delivered.push_back(vertex); });
  }
  void feed(const Bytes& bytes, const std::string& channel = "WMM_VERTEX")
  {
    network.inject(channel, bytes);
    network.deliver();
  }
  ManualClock clock;
  RecordingLogger log;
  SimulatedNetwork network;
  std::unique_ptr<VertexReceiver> receiver;
  std::vector<ReceivedVertex> delivered;
};

wmm::vertex_t validVertex(std::int64_t sequence = 1, std::int64_t id = 0)
{
  wmm::vertex_t message;
  message.header.robot_id = "cam2";
  message.header.session_id = 42;
  message.header.sequence = sequence;
  message.header.tag_size = 0;
  message.vertex_id = id;
  message.stamp = 3.5;
  message.num_readings = 2;
  message.bssid = {"a4:2b:8c:01:02:03", "a4:2b:8c:01:02:04"};
  message.rssi = {-61.0, -80.0};
  message.num_edges = 0;
  message.thumbnail_size = 0;
  return message;
}

Bytes encode(wmm::vertex_t message, const Bytes& key = {})
{
  return encodeSigned(message, Authenticator(key));
}

std::string writeKeyFile(const std::string& name, const std::string& content, mode_t mode)
{
  const std::string path = ::testing::TempDir() + "wmm_lcm_" + std::to_string(::getpid()) + name;
  std::ofstream(path, std::ios::binary) << content;
  ::chmod(path.c_str(), mode);
  return path;
}
}  // namespace

TEST(LcmCodec, ValidVertexIsDelivered)
{
  Target target;
  target.feed(encode(validVertex()));
  ASSERT_EQ(target.delivered.size(), 1u);
  EXPECT_EQ(target.delivered[0].vertex.readings[0].bssid, "a4:2b:8c:01:02:03");
  EXPECT_EQ(target.receiver->counters().delivered, 1u);
}

TEST(LcmCodec, MalformedVerticesAreRejectedCountedAndLogged)
{
  std::vector<std::pair<std::string, wmm::vertex_t>> cases;
  auto add = [&](const std::string& name, auto change)
  {
    wmm::vertex_t message = validVertex(static_cast<std::int64_t>(cases.size()) + 1);
    change(message);
    cases.emplace_back(name, message);
  };
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  add("nan rssi", [&](wmm::vertex_t& m) { m.rssi[0] = nan; });
  add("inf rssi", [&](wmm::vertex_t& m) { m.rssi[0] = -inf; });
  add("rssi below -120", [](wmm::vertex_t& m) { m.rssi[1] = -121.0; });
  add("rssi above 0", [](wmm::vertex_t& m) { m.rssi[1] = 0.5; });
  add("nan stamp", [&](wmm::vertex_t& m) { m.stamp = nan; });
  add("empty bssid", [](wmm::vertex_t& m) { m.bssid[0] = ""; });
  add("bssid with comma", [](wmm::vertex_t& m) { m.bssid[0] = "a,b"; });
  add("bssid twice", [](wmm::vertex_t& m) { m.bssid[1] = m.bssid[0]; });
  add("negative id", [](wmm::vertex_t& m) { m.vertex_id = -4; });
  add("edge to a later vertex",
      [](wmm::vertex_t& m)
      {
        m.vertex_id = 5;
        m.num_edges = 1;
        m.edge_target = {6};
        m.edge_weight = {1.0};
      });
  add("edge to itself",
      [](wmm::vertex_t& m)
      {
        m.vertex_id = 5;
        m.num_edges = 1;
        m.edge_target = {5};
        m.edge_weight = {1.0};
      });
  add("zero weight",
      [](wmm::vertex_t& m)
      {
        m.vertex_id = 5;
        m.num_edges = 1;
        m.edge_target = {1};
        m.edge_weight = {0.0};
      });
  add("nan weight",
      [&](wmm::vertex_t& m)
      {
        m.vertex_id = 5;
        m.num_edges = 1;
        m.edge_target = {1};
        m.edge_weight = {nan};
      });
  add("thumbnail not a jpeg",
      [](wmm::vertex_t& m)
      {
        m.thumbnail_size = 8;
        m.thumbnail = Bytes(8, 7);
      });
  add("upper-case robot id", [](wmm::vertex_t& m) { m.header.robot_id = "Cam2"; });
  add("zero session", [](wmm::vertex_t& m) { m.header.session_id = 0; });
  add("tag of 5 bytes",
      [](wmm::vertex_t& m)
      {
        m.header.tag_size = 5;
        m.header.tag = Bytes(5, 1);
      });
  Target target;
  for (auto& [name, message] : cases)
  {
    // encodeSigned would clear the bad tag; encode the raw message.
    Bytes bytes(static_cast<std::size_t>(message.getEncodedSize()));
    message.encode(bytes.data(), 0, static_cast<int>(bytes.size()));
    const std::size_t lines = target.log.lines.size();
    target.feed(bytes);
    EXPECT_EQ(target.log.lines.size(), lines + 1) << name;
  }
  EXPECT_TRUE(target.delivered.empty());
  EXPECT_EQ(target.receiver->counters().rejected_malformed, cases.size());
  EXPECT_EQ(target.receiver->counters().received, cases.size());
}

TEST(LcmCodec, BadLengthsAndAbsurdSizesAreRejected)
{
  Target target;
  Bytes valid = encode(validVertex());
  Bytes trailing = valid;
  trailing.push_back(0);
  target.feed(trailing);
  target.feed(Bytes(Limits().max_message_bytes + 1, 0));
  // num_readings sits after the fingerprint, the header and id/stamp: set it negative.
  wmm::vertex_t message = validVertex();
  const std::size_t header_size = static_cast<std::size_t>(message.header.getEncodedSize()) - 8;
  Bytes negative = valid;
  const std::size_t count_at = 8 + header_size + 16;
  negative[count_at] = 0xFF;
  negative[count_at + 1] = 0xFE;
  target.feed(negative);
  Bytes huge_count = valid;
  huge_count[count_at] = 0x7F;
  huge_count[count_at + 1] = 0xFF;
  target.feed(huge_count);
  EXPECT_TRUE(target.delivered.empty());
  EXPECT_EQ(target.receiver->counters().rejected_malformed, 4u);
  target.feed(valid);
  EXPECT_EQ(target.delivered.size(), 1u);
}

TEST(LcmCodec, RandomAndTruncatedBytesNeverCrashOrDeliver)
{
  for (const bool authenticated : {false, true})
  {
    Target target(authenticated ? kKey : Bytes{});
    std::mt19937 random(authenticated ? 7 : 3);
    const std::vector<std::string> channels = {"WMM_VERTEX", "WMM_HEARTBEAT"};
    std::size_t fed = 0;
    for (int i = 0; i < 3000; ++i)
    {
      Bytes bytes(random() % 300);
      for (auto& byte : bytes) byte = static_cast<std::uint8_t>(random());
      // Half of them start with the right fingerprint, to reach the field decoders.
      const Bytes head = encode(validVertex());
      if (i % 2 == 0)
        std::copy(head.begin(), head.begin() + std::min<std::size_t>(8, bytes.size()),
                  bytes.begin());
      target.feed(bytes, channels[static_cast<std::size_t>(i) % 2]);
      ++fed;
    }
    const Bytes valid = encode(validVertex(), authenticated ? kKey : Bytes{});
    for (std::size_t length = 0; length < valid.size(); ++length)
    {
      target.feed(Bytes(valid.begin(), valid.begin() + static_cast<long>(length)));
      ++fed;
    }
    EXPECT_TRUE(target.delivered.empty());
    const ReceiverCounters counters = target.receiver->counters();
    EXPECT_EQ(counters.received, fed);
    EXPECT_EQ(counters.rejected_malformed + counters.rejected_auth, fed);
    target.feed(valid);
    EXPECT_EQ(target.delivered.size(), 1u) << "a valid message after the garbage";
  }
}

TEST(LcmCodec, EveryFlippedBitOfASignedMessageIsRejected)
{
  Target target(kKey);
  wmm::vertex_t message = validVertex();
  message.num_edges = 0;
  const Bytes valid = encode(message, kKey);
  for (std::size_t bit = 0; bit < valid.size() * 8; ++bit)
  {
    Bytes altered = valid;
    altered[bit / 8] ^= static_cast<std::uint8_t>(1u << (bit % 8));
    target.feed(altered);
  }
  EXPECT_TRUE(target.delivered.empty());
  const ReceiverCounters counters = target.receiver->counters();
  EXPECT_EQ(counters.rejected_auth + counters.rejected_malformed, valid.size() * 8);
  EXPECT_GT(counters.rejected_auth, valid.size() * 4);
}

TEST(LcmCodec, AuthenticationRejectsForgedAlteredReplayedWrongKeyAndMissingTag)
{
  Target target(kKey);
  // Missing tag.
  target.feed(encode(validVertex(1), {}));
  // Wrong key.
  target.feed(encode(validVertex(2), Bytes(32, 0x11)));
  // Forged: a random tag.
  wmm::vertex_t forged = validVertex(3);
  forged.header.tag_size = 32;
  forged.header.tag = Bytes(32, 0xab);
  Bytes forged_bytes(static_cast<std::size_t>(forged.getEncodedSize()));
  forged.encode(forged_bytes.data(), 0, static_cast<int>(forged_bytes.size()));
  target.feed(forged_bytes);
  // Altered: a signed message whose RSSI is changed afterwards (the tag is kept).
  wmm::vertex_t altered = validVertex(4);
  encodeSigned(altered, Authenticator(kKey));
  altered.rssi[0] = -30.0;
  Bytes altered_bytes(static_cast<std::size_t>(altered.getEncodedSize()));
  altered.encode(altered_bytes.data(), 0, static_cast<int>(altered_bytes.size()));
  target.feed(altered_bytes);
  EXPECT_TRUE(target.delivered.empty());
  EXPECT_EQ(target.receiver->counters().rejected_auth, 4u);

  // Good, then replayed verbatim, then an old sequence after newer ones.
  const Bytes good = encode(validVertex(10, 0), kKey);
  target.feed(good);
  target.feed(good);
  target.feed(encode(validVertex(5000, 1), kKey));
  target.feed(encode(validVertex(11, 2), kKey));  // 4989 behind the newest: outside the window
  ASSERT_EQ(target.delivered.size(), 2u);
  EXPECT_EQ(target.delivered[0].vertex.id, 0u);
  EXPECT_EQ(target.delivered[1].vertex.id, 1u);
  const ReceiverCounters counters = target.receiver->counters();
  EXPECT_EQ(counters.replayed, 2u);
  EXPECT_EQ(counters.rejected_auth, 4u);
  EXPECT_EQ(counters.delivered, 2u);
}

/// Camera robot cam3, session 5, with the team key.
SenderOptions cam3Options()
{
  SenderOptions options;
  options.robot_id = "cam3";
  options.session_id = 5;
  options.key = kKey;
  return options;
}

TEST(LcmCodec, SenderRejectsForgedResendRequestsAndResults)
{
  SimulatedNetwork network;
  SenderOptions options = cam3Options();
  RecordingLogger log;
  options.logger = log.logger();
  VertexSender sender(network.endpoint(), options);
  sender.publishVertex(makeVertex(0), {});
  network.deliver();
  wmm::resend_request_t request;
  request.header.robot_id = "merger";
  request.header.session_id = 1;
  request.header.sequence = 1;
  request.target_robot_id = "cam3";
  request.target_session_id = 5;
  request.num_ranges = 1;
  request.range_first = {0};
  request.range_last = {0};
  network.inject("WMM_RESEND", encodeSigned(request, Authenticator(Bytes(32, 1))));
  network.deliver();
  EXPECT_EQ(sender.counters().rejected_auth, 1u);
  EXPECT_EQ(sender.counters().vertices_resent, 0u);
  request.header.sequence = 2;
  const Bytes good = encodeSigned(request, Authenticator(kKey));
  network.inject("WMM_RESEND", good);
  network.inject("WMM_RESEND", good);
  network.deliver();
  EXPECT_EQ(sender.counters().vertices_resent, 1u);
  EXPECT_EQ(sender.counters().replayed, 1u);
  network.inject("WMM_RESULT", Bytes{1, 2, 3});
  network.deliver();
  EXPECT_EQ(sender.counters().rejected_malformed, 1u);
  EXPECT_FALSE(sender.latestResult().has_value());
}

// Every camera robot hears every robot's results: one addressed to another stream is dropped
// before its tag is checked (a forged one counts not_for_us, not rejected_auth), and the target
// read in place is the decoder's.
TEST(LcmCodec, ResultsForOtherStreamsAreDroppedBeforeTheyAreVerified)
{
  SimulatedNetwork network;
  VertexSender sender(network.endpoint(), cam3Options());
  wmm::result_t result;
  result.header = {"merger", 1, 1, 0, {}};  // robot, session, sequence, no tag
  result.result_id = 1;
  result.part = 0;
  result.num_parts = 1;
  result.num_placements = 1;
  result.placements.resize(1);
  result.placements[0].vertex_id = 0;
  result.placements[0].map_name = "lab";
  const Authenticator forged(Bytes(32, 1));
  for (const auto& [robot, session] : std::vector<std::pair<std::string, std::int64_t>>{
           {"cam4", 5}, {"cam3", 6}, {"c", 123456789}})
  {
    result.target_robot_id = robot;
    result.target_session_id = session;
    for (const Authenticator* auth : {&forged, static_cast<const Authenticator*>(nullptr)})
    {
      const Bytes bytes =
          auth ? encodeSigned(result, *auth) : encodeSigned(result, Authenticator());
      const auto target = peekTarget(bytes.data(), bytes.size());
      ASSERT_TRUE(target.has_value());
      EXPECT_EQ(*target, std::make_pair(robot, session));
      EXPECT_FALSE(peekTarget(bytes.data(), 30).has_value()) << "cut inside the target";
    }
    network.inject("WMM_RESULT", encodeSigned(result, forged));
    network.deliver();
  }
  EXPECT_EQ(sender.counters().not_for_us, 3u);
  EXPECT_EQ(sender.counters().rejected_auth, 0u);
  result.target_robot_id = "cam3";
  result.target_session_id = 5;
  network.inject("WMM_RESULT", encodeSigned(result, forged));  // ours: verified and refused
  network.deliver();
  EXPECT_EQ(sender.counters().rejected_auth, 1u);
  result.header.sequence = 2;
  network.inject("WMM_RESULT", encodeSigned(result, Authenticator(kKey)));
  network.deliver();
  ASSERT_TRUE(sender.latestResult().has_value());
  EXPECT_EQ(sender.latestResult()->placements.size(), 1u);
}

TEST(LcmCodec, ReplayWindowAcceptsEachSequenceOnceWithinTheWindow)
{
  ReplayWindow window(8);
  EXPECT_TRUE(window.accept(5));
  EXPECT_FALSE(window.accept(5));
  EXPECT_TRUE(window.accept(3));
  EXPECT_TRUE(window.accept(12));
  EXPECT_FALSE(window.accept(4));  // 12 - 4 = 8: too old
  EXPECT_TRUE(window.accept(6));
  EXPECT_FALSE(window.accept(6));
  EXPECT_FALSE(window.accept(0));
  EXPECT_TRUE(window.accept(100));
  EXPECT_FALSE(window.accept(12));
}

TEST(LcmCodec, RangesAndDigests)
{
  EXPECT_EQ(toRanges({1, 2, 3, 7, 9, 10}), (std::vector<IdRange>{{1, 3}, {7, 7}, {9, 10}}));
  EXPECT_EQ(missingIn({0, 10}, {2, 3, 7}, 10), (std::vector<IdRange>{{0, 1}, {4, 6}, {8, 10}}));
  EXPECT_NE(rangesDigest({{0, 3}}), rangesDigest({{0, 4}}));
  RangeSet set;
  set.insert({5, 9});
  set.insert({10, 12});
  set.insert({1, 2});
  EXPECT_EQ(set.ranges(10), (std::vector<IdRange>{{1, 2}, {5, 12}}));
  set.erase(7);
  EXPECT_EQ(set.ranges(10), (std::vector<IdRange>{{1, 2}, {5, 6}, {8, 12}}));
  set.eraseSpan(2, 9);
  EXPECT_EQ(set.ranges(10), (std::vector<IdRange>{{1, 1}, {10, 12}}));
  EXPECT_TRUE(set.contains(11));
  EXPECT_FALSE(set.contains(5));
  EXPECT_TRUE(set.overlaps({0, 1}));
  EXPECT_TRUE(set.overlaps({12, 20}));
  EXPECT_TRUE(set.overlaps({2, 10}));
  EXPECT_FALSE(set.overlaps({2, 9}));
  EXPECT_FALSE(set.overlaps({13, 20}));
  EXPECT_EQ(set.absentIn({0, 20}), (std::vector<IdRange>{{0, 0}, {2, 9}, {13, 20}}));
  EXPECT_EQ(set.absentIn({10, 12}), (std::vector<IdRange>{}));
  EXPECT_EQ(set.absentIn({11, 14}), (std::vector<IdRange>{{13, 14}}));
  EXPECT_EQ(RangeSet().absentIn({3, 4}), (std::vector<IdRange>{{3, 4}}));
}

TEST(LcmCodec, TeamKeyFileRules)
{
  const std::string good = writeKeyFile("good", "0123456789abcdef0123\n", 0600);
  const std::string text = "0123456789abcdef0123";
  EXPECT_EQ(loadTeamKey(good), Bytes(text.begin(), text.end()));
  const auto message = [](const std::string& path)
  {
    try
    {
      loadTeamKey(path);
    }
    catch (const KeyFileError& error)
    {
      return std::string(error.what());
    }
    return std::string("no error");
  };
  const std::string open = writeKeyFile("open", "0123456789abcdef0123", 0644);
  EXPECT_NE(message(open).find(open), std::string::npos);
  EXPECT_NE(message(open).find("chmod 600"), std::string::npos);
  const std::string empty = writeKeyFile("empty", "\n", 0600);
  EXPECT_NE(message(empty).find("is empty"), std::string::npos);
  const std::string short_key = writeKeyFile("short", "abc", 0600);
  EXPECT_NE(message(short_key).find("fewer than"), std::string::npos);
  EXPECT_NE(message("/nonexistent/wmm.key").find("/nonexistent/wmm.key"), std::string::npos);
  EXPECT_NE(message(::testing::TempDir()).find("not a regular file"), std::string::npos);
  for (const auto& path : {good, open, empty, short_key}) std::remove(path.c_str());
}

}  // namespace wifi_map_merge::lcm_link::test
