// Internal helper of the core (Similarity, GaussianProcess, ShapeModelFitting, ...): a small
// parallel for over [0, n) with std::thread. Not part of the public core API.
#pragma once

#include "Mesh.h"

#include <algorithm>
#include <atomic>
#include <cstddef>
#include <exception>
#include <mutex>
#include <thread>
#include <vector>

namespace ligament
{
namespace detail
{

inline int threadCount(int requested)
{
  if (requested > 0)
  {
    return requested;
  }
  const unsigned hw = std::thread::hardware_concurrency();
  return hw > 0 ? static_cast<int>(hw) : 1;
}

/// Runs fn(begin, end) over chunks of [0, n) on `threads` threads (the caller is one). The
/// first exception thrown by fn is rethrown after all threads stopped. `progress`, if set, is
/// called from the calling thread only, with the fraction of [0, n) done.
template <class Fn>
void parallelChunks(
  std::size_t n, int threads, std::size_t chunk, const Fn& fn, const ProgressFn& progress = {})
{
  if (n == 0)
  {
    return;
  }
  chunk = std::max<std::size_t>(1, chunk);
  const std::size_t chunks = (n + chunk - 1) / chunk;
  const int nt = static_cast<int>(std::max<std::size_t>(
    1, std::min<std::size_t>(static_cast<std::size_t>(threadCount(threads)), chunks)));
  std::atomic<std::size_t> next{ 0 };
  std::atomic<std::size_t> done{ 0 };
  std::exception_ptr error;
  std::mutex errorMutex;
  auto work = [&](bool caller) {
    try
    {
      for (;;)
      {
        const std::size_t b = next.fetch_add(chunk);
        if (b >= n)
        {
          break;
        }
        const std::size_t e = std::min(n, b + chunk);
        fn(b, e);
        const std::size_t d = done.fetch_add(e - b) + (e - b);
        if (caller && progress)
        {
          progress(static_cast<double>(d) / static_cast<double>(n));
        }
      }
    }
    catch (...)
    {
      std::lock_guard<std::mutex> lock(errorMutex);
      if (!error)
      {
        error = std::current_exception();
      }
      next = n;
    }
  };
  std::vector<std::thread> pool;
  pool.reserve(static_cast<std::size_t>(nt - 1));
  for (int t = 1; t < nt; ++t)
  {
    pool.emplace_back(work, false);
  }
  work(true);
  for (auto& t : pool)
  {
    t.join();
  }
  if (error)
  {
    std::rethrow_exception(error);
  }
}

} // namespace detail
} // namespace ligament
