// One loop over independent items shared out between the cores (the engine's only threading:
// no pool, since each call is long enough to pay for starting its threads).
#pragma once

#include <algorithm>
#include <atomic>
#include <cstddef>
#include <thread>
#include <vector>

namespace wifi_map_merge
{
/// Calls work(i) for every i in [0, count), the items handed out one at a time to one thread
/// per core (at most 8), and returns when all are done. work(i) must not throw and must be
/// safe to run at the same time as work(j) for j != i.
template <typename Work>
void parallelFor(std::size_t count, Work&& work)
{
  const unsigned cores = std::max(1u, std::min(std::thread::hardware_concurrency(), 8u));
  const std::size_t workers = std::min<std::size_t>(count, cores);
  std::atomic<std::size_t> next{0};
  auto run = [&]
  {
    for (std::size_t i = next++; i < count; i = next++) work(i);
  };
  std::vector<std::thread> threads;
  for (std::size_t w = 1; w < workers; ++w) threads.emplace_back(run);
  run();
  for (std::thread& thread : threads) thread.join();
}

}  // namespace wifi_map_merge
