// Internal helper of the shape-model code (GaussianProcess, ShapeModelFitting, ...): a small
// parallel for over [0, n) with std::thread. Not part of the public core API.
#pragma once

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
/// first exception thrown by fn is rethrown after all threads stopped.
template <class Fn>
void parallelChunks(std::size_t n, int threads, std::size_t chunk, const Fn& fn)
{
  if (n == 0)
  {
    return;
  }
  chunk = std::max<std::size_t>(1, chunk);
  const std::size_t chunks = (n + chunk - 1) / chunk;
  const int nt = static_cast<int>(std::max<std::size_t>(
    1, std::min<std::size_t>(static_cast<std::size_t>(threadCount(threads)), chunks)));
  if (nt == 1)
  {
    fn(std::size_t(0), n);
    return;
  }
  std::atomic<std::size_t> next{ 0 };
  std::exception_ptr error;
  std::mutex errorMutex;
  auto work = [&]() {
    try
    {
      for (;;)
      {
        const std::size_t b = next.fetch_add(chunk);
        if (b >= n)
        {
          break;
        }
        fn(b, std::min(n, b + chunk));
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
    pool.emplace_back(work);
  }
  work();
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
