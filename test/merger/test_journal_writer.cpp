// Group commit of the journal (JournalWriter): one sync per batch of what queued up, each batch
// handed on only after its sync.
#include "journal_test_support.h"
#include "wifi_map_merge/merger/journal_writer.h"

using namespace wifi_map_merge;
using namespace wifi_map_merge::merger;
using namespace wifi_map_merge::merger::test;

class JournalWriterTest : public JournalTestBase
{
};

TEST_F(JournalWriterTest, OneSyncPerBatchAndEachBatchHandedOnAfterItsSync)
{
  CountingSync sync(/*hold_first=*/true);
  VertexJournal journal(path_, true, sync.function());
  std::vector<std::size_t> batch_sizes;
  std::vector<std::size_t> syncs_at_commit;
  JournalWriter writer(journal,
                       [&](const std::vector<QueuedVertex>& batch, const std::string& error)
                       {
                         EXPECT_TRUE(error.empty()) << error;
                         batch_sizes.push_back(batch.size());
                         syncs_at_commit.push_back(sync.threads().size());
                       });
  writer.enqueue(QueuedVertex{"cam", record(0), {}});
  sync.waitForCalls(1);  // the writer is in the first sync: the next 255 queue up behind it
  for (VertexId id = 1; id < 256; ++id) writer.enqueue(QueuedVertex{"cam", record(id), {}});
  EXPECT_TRUE(batch_sizes.empty());  // nothing handed on before its sync returned
  sync.release();
  writer.flush();
  EXPECT_EQ(sync.threads().size(), 2u);  // not 256
  EXPECT_EQ(batch_sizes, (std::vector<std::size_t>{1, 255}));
  EXPECT_EQ(syncs_at_commit, (std::vector<std::size_t>{1, 2}));
  EXPECT_EQ(writer.stats().batches, 2u);
  EXPECT_EQ(lines(), 256u);
}
