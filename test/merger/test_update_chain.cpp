#include <gtest/gtest.h>

#include <memory>
#include <vector>

#include "wifi_map_merge/merger/update_chain.h"

using namespace wifi_map_merge::merger;

namespace
{
struct FakeUpdate
{
  std::size_t first_scan = 0;
  std::vector<int> scans;
};
using Update = std::shared_ptr<const FakeUpdate>;
using Chain = UpdateChain<Update>;

Update update(std::size_t first, std::size_t count)
{
  return std::make_shared<const FakeUpdate>(FakeUpdate{first, std::vector<int>(count)});
}

/// (first_scan, skip) of each ready update.
std::vector<std::pair<std::size_t, std::size_t>> firstAndSkip(const std::vector<Chain::Ready>& r)
{
  std::vector<std::pair<std::size_t, std::size_t>> out;
  for (const Chain::Ready& ready : r) out.emplace_back(ready.update->first_scan, ready.skip);
  return out;
}

using Pairs = std::vector<std::pair<std::size_t, std::size_t>>;
}  // namespace

TEST(UpdateChainTest, UpdatesInOrderFollowTheWholeMap)
{
  Chain chain;
  EXPECT_TRUE(chain.whole(10).empty());
  EXPECT_EQ(firstAndSkip(chain.add(update(10, 5))), (Pairs{{10, 0}}));
  EXPECT_EQ(firstAndSkip(chain.add(update(15, 1))), (Pairs{{15, 0}}));
  EXPECT_EQ(chain.expected(), 16u);
}

TEST(UpdateChainTest, AnUpdateBeforeItsWholeMapWaitsForItAndWhatTheMapHoldsIsSkipped)
{
  Chain chain;
  EXPECT_TRUE(chain.add(update(10, 5)).empty()) << "no whole map yet";
  EXPECT_TRUE(chain.add(update(15, 5)).empty());
  EXPECT_EQ(chain.held(), 2u);
  // The whole map came with 12 scans: the first update's first two are in it.
  EXPECT_EQ(firstAndSkip(chain.whole(12)), (Pairs{{10, 2}, {15, 0}}));
  EXPECT_EQ(chain.expected(), 20u);
  EXPECT_EQ(chain.held(), 0u);
}

TEST(UpdateChainTest, AGapIsHeldUntilFilledAndStaleUpdatesAreDropped)
{
  Chain chain;
  chain.whole(10);
  EXPECT_TRUE(chain.add(update(15, 5)).empty()) << "10-14 missing";
  EXPECT_EQ(firstAndSkip(chain.add(update(10, 5))), (Pairs{{10, 0}, {15, 0}}));
  EXPECT_TRUE(chain.add(update(12, 3)).empty()) << "all of its scans are held already";
  EXPECT_EQ(chain.stale(), 1u);
  EXPECT_TRUE(chain.whole(30).empty());
  EXPECT_EQ(firstAndSkip(chain.add(update(28, 4))), (Pairs{{28, 2}})) << "overlaps the map";
}

TEST(UpdateChainTest, HeldUpdatesAreBoundedAndForgottenWithTheMap)
{
  Chain chain;
  chain.whole(0);
  for (std::size_t i = 0; i < Chain::kMaxHeld + 3; ++i) chain.add(update(100 + i, 1));
  EXPECT_EQ(chain.held(), Chain::kMaxHeld);
  EXPECT_EQ(chain.dropped(), 3u);
  chain.forget();
  EXPECT_EQ(chain.held(), 0u);
  EXPECT_FALSE(chain.expected());
  EXPECT_TRUE(chain.add(update(0, 1)).empty()) << "waits for a whole map again";
}
