#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "wifi_map_merge/merger/journal.h"

namespace fs = std::filesystem;
using namespace wifi_map_merge;
using namespace wifi_map_merge::merger;

namespace
{
JournalRecord record(VertexId id, std::vector<AppearanceEdge> edges = {})
{
  JournalRecord r;
  r.robot_id = "cam";
  r.session_id = 1234567890123LL;
  r.vertex.id = id;
  r.vertex.stamp = 10.0 + 0.1 * static_cast<double>(id);  // not exact in binary: tests %.17g
  r.vertex.readings = {{"a4:2b:8c:01:02:03", -61.5}, {"a4:2b:8c:01:02:04", -70.0 - 1.0 / 3.0}};
  r.edges = std::move(edges);
  return r;
}

class JournalTest : public ::testing::Test
{
 protected:
  void SetUp() override
  {
    dir_ = fs::temp_directory_path() / ("wmm_journal_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    path_ = (dir_ / "sub" / "merger.journal").string();
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string text() const
  {
    std::ifstream in(path_);
    return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  }
  fs::path dir_;
  std::string path_;
};
}  // namespace

TEST_F(JournalTest, RecordsSurviveReopeningExactly)
{
  {
    VertexJournal journal(path_);
    EXPECT_TRUE(journal.load().empty());
    journal.append({record(0)});
    journal.append({record(1, {{1, 0, 212.0}}), record(2, {{2, 0, 3.5}, {2, 1, 40.0}})});
  }
  VertexJournal journal(path_);
  const auto records = journal.load();
  ASSERT_EQ(records.size(), 3u);
  for (std::size_t i = 0; i < 3; ++i)
  {
    const JournalRecord expected = record(i);
    EXPECT_EQ(records[i].robot_id, "cam");
    EXPECT_EQ(records[i].session_id, expected.session_id);
    EXPECT_EQ(records[i].vertex.id, i);
    EXPECT_EQ(records[i].vertex.stamp, expected.vertex.stamp);  // bit for bit
    ASSERT_EQ(records[i].vertex.readings.size(), 2u);
    EXPECT_EQ(records[i].vertex.readings[1].bssid, "a4:2b:8c:01:02:04");
    EXPECT_EQ(records[i].vertex.readings[1].rssi, expected.vertex.readings[1].rssi);
  }
  ASSERT_EQ(records[2].edges.size(), 2u);
  EXPECT_EQ(records[2].edges[1].source, 2u);
  EXPECT_EQ(records[2].edges[1].target, 1u);
  EXPECT_EQ(records[2].edges[1].weight, 40.0);
}

TEST_F(JournalTest, AVertexWithNoReadingAndNoEdgeRoundTrips)
{
  JournalRecord empty = record(7);
  empty.vertex.readings.clear();
  const JournalRecord back = parseRecord(formatRecord(empty));
  EXPECT_EQ(back.vertex.id, 7u);
  EXPECT_TRUE(back.vertex.readings.empty());
  EXPECT_TRUE(back.edges.empty());
}

TEST_F(JournalTest, ATornLastLineIsCutAndTheRestKept)
{
  {
    VertexJournal journal(path_);
    journal.append({record(0), record(1)});
  }
  const std::string complete = text();
  std::ofstream(path_, std::ios::app) << formatRecord(record(2)).substr(0, 20);  // killed mid-write
  {
    VertexJournal journal(path_);
    EXPECT_EQ(journal.load().size(), 2u);
    EXPECT_EQ(text(), complete);  // the torn tail is gone, so the next append starts a clean line
    journal.append({record(3)});
  }
  VertexJournal journal(path_);
  const auto records = journal.load();
  ASSERT_EQ(records.size(), 3u);
  EXPECT_EQ(records[2].vertex.id, 3u);
}

TEST_F(JournalTest, ACorruptLineInTheMiddleIsAnErrorNamingFileAndLine)
{
  {
    VertexJournal journal(path_);
    journal.append({record(0)});
  }
  std::ofstream(path_, std::ios::app) << "v1 cam 12 x\n" << formatRecord(record(1)) << "\n";
  VertexJournal journal(path_);
  try
  {
    journal.load();
    FAIL() << "no error";
  }
  catch (const JournalError& error)
  {
    EXPECT_NE(std::string(error.what()).find(path_ + ":2:"), std::string::npos) << error.what();
  }
}

TEST(JournalRecordTest, ParseRefusesBadRecords)
{
  const std::string good = formatRecord(record(5, {{5, 4, 1.0}}));
  EXPECT_NO_THROW(parseRecord(good));
  EXPECT_THROW(parseRecord("v2" + good.substr(2)), std::invalid_argument);  // unknown version
  EXPECT_THROW(parseRecord(good.substr(0, good.size() - 4)), std::invalid_argument);  // no "end"
  EXPECT_THROW(parseRecord(good + " extra"), std::invalid_argument);
  EXPECT_THROW(parseRecord("v1 cam 1 5 10.0 1 a4:2b:8c:01:02:03 nan 0 end"), std::invalid_argument);
  EXPECT_THROW(parseRecord("v1 cam 1 5 10.0 2 a4:2b:8c:01:02:03 -50 0 end"), std::invalid_argument);
}

TEST(JournalRecordTest, RssiIsRangeCheckedAsTheCsvReaderDoes)
{
  EXPECT_NO_THROW(parseRecord("v1 cam 1 5 10.0 1 a4:2b:8c:01:02:03 0 0 end"));
  EXPECT_NO_THROW(parseRecord("v1 cam 1 5 10.0 1 a4:2b:8c:01:02:03 -120 0 end"));
  for (const char* rssi : {"50", "0.5", "-120.5", "-1e9"})
  {
    try
    {
      parseRecord(std::string("v1 cam 1 5 10.0 1 a4:2b:8c:01:02:03 ") + rssi + " 0 end");
      ADD_FAILURE() << "rssi " << rssi << " accepted";
    }
    catch (const std::invalid_argument& error)
    {
      EXPECT_NE(std::string(error.what()).find("outside [-120, 0] dBm"), std::string::npos)
          << error.what();
    }
  }
}

TEST(JournalOpenTest, AnUnwritablePathIsAnErrorNamingIt)
{
  try
  {
    VertexJournal journal("/proc/wmm_no_such_dir/merger.journal");
    FAIL() << "no error";
  }
  catch (const std::runtime_error& error)
  {
    EXPECT_NE(std::string(error.what()).find("/proc/wmm_no_such_dir"), std::string::npos)
        << error.what();
  }
}
