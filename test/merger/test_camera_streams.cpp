// CameraStreams: the LCM thread only queues (never a sync on it), vertices reach the engine
// after their sync, the INFO line of a start, start_fresh, reset, the silence warning.
#include "journal_test_support.h"
#include "wifi_map_merge/merger/camera_streams.h"

using namespace wifi_map_merge;
using namespace wifi_map_merge::merger;
using namespace wifi_map_merge::merger::test;

class CameraStreamsTest : public JournalTestBase
{
};

TEST_F(CameraStreamsTest, TheLcmThreadOnlyQueuesAndTheEngineGetsVerticesAfterTheSync)
{
  CountingSync sync(/*hold_first=*/true);
  LiveMerger live(
      quietEngine(), [](std::shared_ptr<const MergeSnapshot>) {}, [](const std::string&) {});
  CameraStreamsOptions options;
  options.journal_path = path_;
  options.sync_function = sync.function();
  CameraStreams streams(options, live, [](const std::string& e) { ADD_FAILURE() << e; });
  streams.replay();
  std::thread::id lcm_thread;
  // The receiver's callback thread: returns at once although the disk is held.
  std::thread lcm(
      [&]
      {
        lcm_thread = std::this_thread::get_id();
        streams.onVertex(received(0));
        for (VertexId id = 1; id < 50; ++id) streams.onVertex(received(id, {{id, id - 1, 2.0}}));
      });
  lcm.join();
  sync.waitForCalls(1);
  EXPECT_TRUE(live.graphs().empty());  // not in the engine (nor in a result) before it is synced
  sync.release();
  streams.flush();
  const std::vector<std::thread::id> threads = sync.threads();
  ASSERT_FALSE(threads.empty());
  EXPECT_LE(threads.size(), 2u);  // the first vertex, then the 49 that queued behind it
  for (const std::thread::id& id : threads) EXPECT_NE(id, lcm_thread);
  const auto graphs = live.graphs();
  ASSERT_EQ(graphs.count("cam"), 1u);
  EXPECT_EQ(graphs.at("cam").vertices.size(), 50u);
  EXPECT_EQ(graphs.at("cam").edges.size(), 49u);
  EXPECT_EQ(lines(), 50u);
}

TEST_F(CameraStreamsTest, AStartSaysHowManyVerticesOfWhichRobotsFromWhen)
{
  {
    VertexJournal journal(path_);
    journal.append({record(0, "cam", 1700000000.0), record(1, "cam", 1700000060.0),
                    record(0, "dog", 1700000030.0)});
  }
  LiveMerger live(
      quietEngine(), [](std::shared_ptr<const MergeSnapshot>) {}, [](const std::string&) {});
  CameraStreamsOptions options;
  options.journal_path = path_;
  CameraStreams streams(options, live, [](const std::string& e) { ADD_FAILURE() << e; });
  const ReplaySummary summary = streams.replay();
  EXPECT_EQ(summary.vertices, 3u);
  EXPECT_EQ(summary.appearance_maps, 2u);
  EXPECT_EQ(summary.robots, (std::map<std::string, std::size_t>{{"cam", 2}, {"dog", 1}}));
  EXPECT_EQ(summary.first_stamp, 1700000000.0);
  EXPECT_EQ(summary.last_stamp, 1700000060.0);
  EXPECT_EQ(describeReplay(summary),
            "replayed 3 vertices of 2 appearance maps from " + path_ +
                " (cam: 2, dog: 1), vertex stamps from 2023-11-14 22:13:20 UTC to 2023-11-14 "
                "22:14:20 UTC");
  EXPECT_EQ(live.graphs().at("dog").vertices.size(), 1u);
  EXPECT_TRUE(streams.streamOf("dog").has_value());

  ReplaySummary empty;
  empty.journal_path = path_;
  EXPECT_EQ(describeReplay(empty), "replayed 0 vertices: journal " + path_ + " is empty");
}

TEST_F(CameraStreamsTest, StartFreshEmptiesTheJournalInsteadOfReplayingIt)
{
  {
    VertexJournal journal(path_);
    journal.append({record(0), record(1)});
  }
  LiveMerger live(
      quietEngine(), [](std::shared_ptr<const MergeSnapshot>) {}, [](const std::string&) {});
  CameraStreamsOptions options;
  options.journal_path = path_;
  options.start_fresh = true;
  CameraStreams streams(options, live, [](const std::string& e) { ADD_FAILURE() << e; });
  const ReplaySummary summary = streams.replay();
  EXPECT_TRUE(summary.started_fresh);
  EXPECT_EQ(summary.vertices, 0u);
  EXPECT_NE(describeReplay(summary).find("started fresh"), std::string::npos);
  EXPECT_TRUE(live.graphs().empty());
  EXPECT_EQ(fs::file_size(path_), 0u);
  // A vertex sent again after the fresh start counts (it is not known from the old journal).
  streams.onVertex(received(1));
  streams.flush();
  EXPECT_EQ(lines(), 1u);
}

TEST_F(CameraStreamsTest, ResetEmptiesTheJournalAndTheEngineAndLaterVerticesStartOver)
{
  LiveMerger live(
      quietEngine(), [](std::shared_ptr<const MergeSnapshot>) {}, [](const std::string&) {});
  CameraStreamsOptions options;
  options.journal_path = path_;
  CameraStreams streams(options, live, [](const std::string& e) { ADD_FAILURE() << e; });
  streams.replay();
  streams.onVertex(received(0));
  streams.onVertex(received(1, {{1, 0, 2.0}}));
  streams.onVertex(received(2, {{2, 1, 2.0}}));
  streams.flush();
  ASSERT_EQ(lines(), 3u);
  streams.reset();
  EXPECT_EQ(fs::file_size(path_), 0u);
  EXPECT_TRUE(live.graphs().empty());
  EXPECT_FALSE(streams.streamOf("cam").has_value());
  EXPECT_EQ(streams.vertices(), 0u);
  // The robot goes on: its next vertex starts the map again; its edge to a forgotten vertex
  // is dropped, not handed to the engine.
  streams.onVertex(received(3, {{3, 2, 2.0}}));
  streams.flush();
  const auto records = VertexJournal(path_).load();
  ASSERT_EQ(records.size(), 1u);
  EXPECT_EQ(records[0].vertex.id, 3u);
  EXPECT_TRUE(records[0].edges.empty());
  const auto graphs = live.graphs();
  ASSERT_EQ(graphs.count("cam"), 1u);
  EXPECT_EQ(graphs.at("cam").vertices.size(), 1u);
}

TEST_F(CameraStreamsTest, EverythingQueuedIsReplayedAfterARestart)
{
  {
    LiveMerger live(
        quietEngine(), [](std::shared_ptr<const MergeSnapshot>) {}, [](const std::string&) {});
    CameraStreamsOptions options;
    options.journal_path = path_;
    CameraStreams streams(options, live, [](const std::string& e) { ADD_FAILURE() << e; });
    streams.replay();
    for (VertexId id = 0; id < 20; ++id) streams.onVertex(received(id));
  }  // destroyed without a flush: the writer commits what is queued before it stops
  LiveMerger live(
      quietEngine(), [](std::shared_ptr<const MergeSnapshot>) {}, [](const std::string&) {});
  CameraStreamsOptions options;
  options.journal_path = path_;
  CameraStreams streams(options, live, [](const std::string& e) { ADD_FAILURE() << e; });
  EXPECT_EQ(streams.replay().vertices, 20u);
  streams.onVertex(received(5));  // sent again: already journaled
  streams.flush();
  EXPECT_EQ(lines(), 20u);
}

TEST(CameraSilenceWarningTest, WarnsAfterTheDelayUntilACameraRobotIsHeardSayingWhatItSaw)
{
  lcm_link::ReceiverCounters nothing;
  const std::string url = "udpm://239.255.76.67:7667?ttl=0";
  EXPECT_EQ(cameraSilenceWarning(29.0, 30.0, false, nothing, url, ""), "");
  EXPECT_EQ(cameraSilenceWarning(300.0, 0.0, false, nothing, url, ""), "");  // off
  EXPECT_EQ(cameraSilenceWarning(300.0, 30.0, true, nothing, url, ""), "");  // heard
  const std::string silent = cameraSilenceWarning(31.0, 30.0, false, nothing, url, "TEAM2_");
  EXPECT_NE(silent.find("no camera robot heard in 31 s on LCM " + url + " (channels TEAM2_WMM_*)"),
            std::string::npos)
      << silent;
  EXPECT_NE(silent.find("no message at all"), std::string::npos) << silent;
  lcm_link::ReceiverCounters forged;
  forged.received = 12;
  forged.rejected_auth = 12;
  const std::string key = cameraSilenceWarning(31.0, 30.0, false, forged, url, "");
  EXPECT_NE(key.find("12 messages refused for their authentication tag"), std::string::npos) << key;
  EXPECT_NE(key.find("~lcm_key_file"), std::string::npos) << key;
}
