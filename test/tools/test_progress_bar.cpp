// tools::ProgressReporter: the engine's progress as a bar on a terminal, as lines when piped,
// nothing under --quiet. A fake clock: what is printed depends on the times the reports are
// given, not on how fast the test runs.
#include <gtest/gtest.h>

#include <sstream>
#include <stdexcept>

#include "wifi_map_merge/tools/progress_bar.h"

using namespace wifi_map_merge;
using tools::ProgressReporter;

namespace
{
struct FakeClock
{
  double seconds = 0.0;
  ProgressReporter::Now now()
  {
    return [this] { return seconds; };
  }
};
}  // namespace

TEST(ProgressReporter, PipedPrintsStartEndAndAPercentageEveryFewSeconds)
{
  std::ostringstream out;
  FakeClock clock;
  ProgressReporter reporter(out, ProgressReporter::Mode::kLines, clock.now());
  const ProgressSink sink = reporter.sink();
  ASSERT_TRUE(sink);
  auto at = [&](double t, const std::string& stage, std::size_t done, std::size_t total)
  {
    clock.seconds = t;
    sink(stage, done, total);
  };
  at(0.0, "train a: forest", 0, 60);
  at(1.0, "train a: forest", 10, 60);  // too soon after the start: nothing
  at(6.0, "train a: forest", 30, 60);
  at(7.0, "train a: forest", 40, 60);  // too soon after the last line
  at(8.5, "train a: forest", 60, 60);
  at(9.0, "place cam", 0, 1);
  at(10.0, "place cam", 1, 1);
  EXPECT_EQ(out.str(),
            "train a: forest: started (60)\n"
            "train a: forest: 50% (30/60)\n"
            "train a: forest: done in 8.5 s\n"
            "place cam: started\n"
            "place cam: done in 1.0 s\n");
}

TEST(ProgressReporter, OnATerminalTheBarRedrawsInPlaceAtMostTenTimesASecond)
{
  std::ostringstream out;
  FakeClock clock;
  ProgressReporter reporter(out, ProgressReporter::Mode::kBar, clock.now());
  const ProgressSink sink = reporter.sink();
  auto at = [&](double t, std::size_t done)
  {
    clock.seconds = t;
    sink("evaluate cam", done, 200);
  };
  at(0.0, 0);
  at(0.05, 100);  // within a tenth of a second of the last drawing: not drawn
  at(0.2, 150);
  at(0.3, 200);
  EXPECT_EQ(out.str(),
            "\revaluate cam [..............................]   0% 0/200 0.0 s"
            "\revaluate cam [######################........]  75% 150/200 0.2 s"
            "\revaluate cam [##############################] 100% 200/200 0.3 s\n");
}

TEST(ProgressReporter, AShorterRedrawCoversTheLongerLineBeforeIt)
{
  std::ostringstream out;
  FakeClock clock;
  ProgressReporter reporter(out, ProgressReporter::Mode::kBar, clock.now());
  reporter.report("s", 0, 1000);
  clock.seconds = 12.0;
  reporter.report("s", 999, 1000);  // "... 999/1000 12.0 s"
  clock.seconds = 13.0;
  // A sink that is not the core's might go back; the line must still be clean.
  reporter.report("s", 5, 1000);
  const std::string text = out.str();
  const std::string last = text.substr(text.rfind('\r'));
  EXPECT_EQ(last, "\rs [..............................]   0% 5/1000 13.0 s  ");
}

TEST(ProgressReporter, QuietPrintsNothingAndGivesNoSink)
{
  std::ostringstream out;
  ProgressReporter reporter(out, ProgressReporter::Mode::kQuiet);
  EXPECT_FALSE(reporter.sink());
  EXPECT_EQ(reporter.sinkPointer(), nullptr);
  reporter.report("train a: forest", 0, 60);
  reporter.report("train a: forest", 60, 60);
  tools::asStage(reporter, "read data", [] { return 1; });
  EXPECT_EQ(out.str(), "");
}

TEST(ProgressReporter, AStageCutShortEndsTheBarLineBeforeTheError)
{
  std::ostringstream out;
  FakeClock clock;
  ProgressReporter reporter(out, ProgressReporter::Mode::kBar, clock.now());
  EXPECT_THROW(tools::asStage(reporter, "read data",
                              []() -> int { throw std::runtime_error("no such folder"); }),
               std::runtime_error);
  EXPECT_EQ(out.str(), "\rread data [..............................]   0% 0.0 s\n");
  const int value = tools::asStage(reporter, "read again", [] { return 7; });
  EXPECT_EQ(value, 7);
  EXPECT_NE(out.str().find("read again [##############################] 100% 0.0 s\n"),
            std::string::npos);
}

TEST(ProgressArguments, QuietIsAFlagOfTheCommandLine)
{
  {
    tools::CommandLine cli("merge", "test command");
    const tools::ProgressArguments progress(cli);
    ASSERT_TRUE(cli.parse({"--quiet"}));
    EXPECT_TRUE(progress.quiet());
    EXPECT_EQ(progress.mode(), ProgressReporter::Mode::kQuiet);
    EXPECT_NE(cli.help().find("--quiet"), std::string::npos);
  }
  tools::CommandLine cli("merge", "test command");
  const tools::ProgressArguments progress(cli);
  ASSERT_TRUE(cli.parse({}));
  EXPECT_FALSE(progress.quiet());
  EXPECT_NE(progress.mode(), ProgressReporter::Mode::kQuiet);
}

TEST(ProgressReporter, AWarningDuringAStageGetsALineOfItsOwn)
{
  std::ostringstream out;
  FakeClock clock;
  ProgressReporter bar(out, ProgressReporter::Mode::kBar, clock.now());
  bar.report("slam a.bag", 0, 4);
  bar.interrupt();
  out << "warning: scan refused\n";
  clock.seconds = 1.0;
  bar.report("slam a.bag", 2, 4);
  EXPECT_EQ(out.str(),
            "\rslam a.bag [..............................]   0% 0/4 0.0 s\n"
            "warning: scan refused\n"
            "\rslam a.bag [###############...............]  50% 2/4 1.0 s");

  std::ostringstream piped;
  ProgressReporter lines(piped, ProgressReporter::Mode::kLines, clock.now());
  lines.report("slam a.bag", 0, 4);
  lines.interrupt();
  clock.seconds = 2.0;
  lines.report("slam a.bag", 4, 4);
  EXPECT_EQ(piped.str(), "slam a.bag: started (4)\nslam a.bag: done in 1.0 s\n")
      << "the stage goes on: not started again";
}
