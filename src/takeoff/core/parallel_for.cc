#include "takeoff/core/parallel_for.h"

#include <algorithm>
#include <atomic>
#include <condition_variable>
#include <mutex>
#include <thread>
#include <vector>

#include "takeoff/core/check.h"

namespace takeoff {
namespace {

// A job shared by the caller and the workers that joined it.
struct Job {
  int num_items = 0;
  int chunk_size = 1;
  int num_chunks = 0;
  internal::ChunkFn fn = nullptr;
  void* context = nullptr;
  std::atomic<int> next_chunk{0};
  std::atomic<int> chunks_done{0};
  std::mutex error_mutex;
  std::exception_ptr error;

  // Takes chunks until none is left.
  void Work() {
    for (;;) {
      const int chunk = next_chunk.fetch_add(1, std::memory_order_relaxed);
      if (chunk >= num_chunks) return;
      const int begin = chunk * chunk_size;
      const int end = std::min(num_items, begin + chunk_size);
      try {
        fn(context, chunk, begin, end);
      } catch (...) {
        std::lock_guard<std::mutex> lock(error_mutex);
        if (!error) error = std::current_exception();
      }
      chunks_done.fetch_add(1, std::memory_order_acq_rel);
    }
  }
};

// Workers wait for a job; one job runs at a time (calls are serialised).
class Pool {
 public:
  static Pool& Instance() {
    static Pool pool;
    return pool;
  }

  void Run(Job* job, int num_threads) {
    std::lock_guard<std::mutex> run_lock(run_mutex_);
    const int helpers = std::min<int>(num_threads - 1, static_cast<int>(workers_.size()));
    {
      std::lock_guard<std::mutex> lock(mutex_);
      job_ = job;
      wanted_helpers_ = helpers;
      ++generation_;
    }
    if (helpers > 0) wake_.notify_all();
    job->Work();
    std::unique_lock<std::mutex> lock(mutex_);
    done_.wait(lock, [&] { return active_helpers_ == 0 && wanted_helpers_ <= 0; });
    job_ = nullptr;
  }

 private:
  Pool() {
    const int n = std::max(0, HardwareThreads() - 1);
    workers_.reserve(n);
    for (int i = 0; i < n; ++i) workers_.emplace_back([this] { Loop(); });
  }
  ~Pool() {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      stop_ = true;
    }
    wake_.notify_all();
    for (auto& worker : workers_) worker.join();
  }

  void Loop() {
    uint64_t seen = 0;
    std::unique_lock<std::mutex> lock(mutex_);
    for (;;) {
      wake_.wait(lock, [&] { return stop_ || (generation_ != seen && wanted_helpers_ > 0); });
      if (stop_) return;
      seen = generation_;
      --wanted_helpers_;
      ++active_helpers_;
      Job* job = job_;
      lock.unlock();
      job->Work();
      lock.lock();
      --active_helpers_;
      done_.notify_all();
    }
  }

  std::vector<std::thread> workers_;
  std::mutex run_mutex_;
  std::mutex mutex_;
  std::condition_variable wake_;
  std::condition_variable done_;
  Job* job_ = nullptr;
  int wanted_helpers_ = 0;
  int active_helpers_ = 0;
  uint64_t generation_ = 0;
  bool stop_ = false;
};

}  // namespace

int HardwareThreads() { return std::max(1u, std::thread::hardware_concurrency()); }

namespace internal {

void RunChunks(int num_items, int chunk_size, int num_threads, ChunkFn fn, void* context) {
  TAKEOFF_CHECK(chunk_size > 0);
  if (num_items <= 0) return;
  if (num_threads <= 0) num_threads = HardwareThreads();
  Job job;
  job.num_items = num_items;
  job.chunk_size = chunk_size;
  job.num_chunks = NumChunks(num_items, chunk_size);
  job.fn = fn;
  job.context = context;
  if (num_threads == 1 || job.num_chunks == 1) {
    job.Work();
  } else {
    Pool::Instance().Run(&job, std::min(num_threads, job.num_chunks));
  }
  if (job.error) std::rethrow_exception(job.error);
}

}  // namespace internal
}  // namespace takeoff
