// One loop over independent items shared out between the cores (the engine's only threading:
// no pool, since each call is long enough to pay for starting its threads).
#pragma once

#include <algorithm>
#include <atomic>
#include <cstddef>
#include <exception>
#include <mutex>
#include <thread>
#include <vector>

namespace wifi_map_merge
{
/// Calls work(i) for every i in [0, count), the items handed out one at a time to one thread
/// per core (at most 8), and returns when all are done. work(i) must be safe to run at the
/// same time as work(j) for j != i. When items throw, the others still run and the exception
/// of the lowest item that threw is rethrown here, the one a loop in order would have thrown.
template <typename Work>
void parallelFor(std::size_t count, Work&& work)
{
  const unsigned cores = std::max(1u, std::min(std::thread::hardware_concurrency(), 8u));
  const std::size_t workers = std::min<std::size_t>(count, cores);
  std::atomic<std::size_t> next{0};
  std::mutex failure_mutex;
  std::size_t failed_item = count;
  std::exception_ptr failure;
  auto run = [&]
  {
    for (std::size_t i = next++; i < count; i = next++)
    {
      try
      {
        work(i);
      }
      catch (...)
      {
        const std::lock_guard<std::mutex> lock(failure_mutex);
        if (i < failed_item)
        {
          failed_item = i;
          failure = std::current_exception();
        }
      }
    }
  };
  std::vector<std::thread> threads;
  for (std::size_t w = 1; w < workers; ++w) threads.emplace_back(run);
  run();
  for (std::thread& thread : threads) thread.join();
  if (failure) std::rethrow_exception(failure);
}

}  // namespace wifi_map_merge
