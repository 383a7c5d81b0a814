// Internal helper of the core (Similarity, GaussianProcess, ShapeModelFitting, RigidAlignment,
// ...): the one thread pool (WorkPool) and a parallel for over [0, n) on it
// (parallelChunks). Not part of the public core API.
#pragma once

#include "Mesh.h"

#include <algorithm>
#include <atomic>
#include <condition_variable>
#include <cstddef>
#include <cstdint>
#include <exception>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace ligament
{
namespace detail
{

/// `requested` threads, or all hardware threads for requested <= 0.
inline int threadCount(int requested)
{
  if (requested > 0)
  {
    return requested;
  }
  const unsigned hw = std::thread::hardware_concurrency();
  return hw > 0 ? static_cast<int>(hw) : 1;
}

/// A small pool of worker threads, kept as long as the pool lives (RigidAlignment keeps one
/// for a whole alignment: ICP calls it every iteration). runChunks(n, chunk, fn) runs
/// fn(begin, end) over chunks of [0, n) taken from a shared counter; the calling thread works
/// too and only waits for chunks a worker has actually taken. A worker that is not scheduled
/// in time (the machine is busy) simply misses the job, instead of making the caller wait for
/// it to start, as spawning and joining threads every iteration would. The first exception
/// thrown by fn is rethrown after all chunks have stopped. `progress`, if set, is called from
/// the calling thread only, with the fraction of [0, n) done.
class WorkPool
{
public:
  /// `threads` in all, the caller included (threads - 1 workers).
  explicit WorkPool(int threads)
  {
    for (int t = 1; t < threads; ++t)
    {
      workers_.emplace_back([this]() { this->loop(); });
    }
  }
  ~WorkPool()
  {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      stop_ = true;
    }
    wake_.notify_all();
    for (auto& w : workers_)
    {
      w.join();
    }
  }
  WorkPool(const WorkPool&) = delete;
  WorkPool& operator=(const WorkPool&) = delete;

  /// fn(i) for every i in [0, n), in chunks of 128.
  template <class Fn>
  void run(std::size_t n, const Fn& fn)
  {
    runChunks(n, kChunk, [&fn](std::size_t b, std::size_t e) {
      for (std::size_t i = b; i < e; ++i)
      {
        fn(i);
      }
    });
  }

  /// fn(begin, end) over chunks of [0, n) of `chunk` indices (>= 1).
  template <class Fn>
  void runChunks(std::size_t n, std::size_t chunk, const Fn& fn, const ProgressFn& progress = {})
  {
    const std::function<void(std::size_t, std::size_t)> job = fn;
    chunk = std::max<std::size_t>(1, chunk);
    const bool shared = !workers_.empty() && n > chunk;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      job_ = &job;
      n_ = n;
      chunk_ = chunk;
      next_.store(0);
      done_count_.store(0);
      error_ = nullptr;
      open_ = shared;
      ++generation_;
    }
    if (shared)
    {
      wake_.notify_all();
    }
    work(&progress);
    {
      std::unique_lock<std::mutex> lock(mutex_);
      open_ = false;
      done_.wait(lock, [this]() { return active_ == 0; });
      job_ = nullptr;
    }
    if (error_)
    {
      std::rethrow_exception(error_);
    }
  }

private:
  static constexpr std::size_t kChunk = 128;

  /// Takes chunks until none is left; `progress` only for the calling thread.
  void work(const ProgressFn* progress)
  {
    try
    {
      for (;;)
      {
        const std::size_t b = next_.fetch_add(chunk_);
        if (b >= n_)
        {
          break;
        }
        const std::size_t e = std::min(n_, b + chunk_);
        (*job_)(b, e);
        const std::size_t d = done_count_.fetch_add(e - b) + (e - b);
        if (progress && *progress)
        {
          (*progress)(static_cast<double>(d) / static_cast<double>(n_));
        }
      }
    }
    catch (...)
    {
      std::lock_guard<std::mutex> lock(mutex_);
      if (!error_)
      {
        error_ = std::current_exception();
      }
      next_.store(n_);
    }
  }

  void loop()
  {
    std::uint64_t seen = 0;
    for (;;)
    {
      {
        std::unique_lock<std::mutex> lock(mutex_);
        wake_.wait(lock, [&]() { return stop_ || (open_ && generation_ != seen); });
        if (stop_)
        {
          return;
        }
        seen = generation_;
        ++active_;
      }
      work(nullptr);
      {
        std::lock_guard<std::mutex> lock(mutex_);
        --active_;
      }
      done_.notify_all();
    }
  }

  std::vector<std::thread> workers_;
  std::mutex mutex_;
  std::condition_variable wake_;
  std::condition_variable done_;
  const std::function<void(std::size_t, std::size_t)>* job_ = nullptr;
  std::size_t n_ = 0;
  std::size_t chunk_ = kChunk;
  std::atomic<std::size_t> next_{ 0 };
  std::atomic<std::size_t> done_count_{ 0 };
  bool open_ = false;
  bool stop_ = false;
  std::uint64_t generation_ = 0;
  int active_ = 0;
  std::exception_ptr error_;
};

/// Runs fn(begin, end) over chunks of [0, n) on `threads` threads (the caller is one; see
/// threadCount), on a WorkPool made for the call. The first exception thrown by fn is
/// rethrown after all threads stopped. `progress`, if set, is called from the calling thread
/// only, with the fraction of [0, n) done.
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
  WorkPool pool(nt);
  pool.runChunks(n, chunk, fn, progress);
}

} // namespace detail
} // namespace ligament
