// The process-wide worker pool behind parallel_for; see parallel_for.hpp.
#include "model/parallel_for.hpp"

#include <algorithm>
#include <condition_variable>
#include <deque>
#include <exception>
#include <memory>
#include <mutex>
#include <thread>
#include <vector>

namespace saccade::model {

namespace {

// One parallel_for call: its parts still to run and the count of parts not yet finished.
struct Job {
  const std::function<void(int, int)>* body;
  std::mutex mutex;
  std::condition_variable done;
  int unfinished = 0;
  std::exception_ptr error;

  void run(int begin, int end) {
    std::exception_ptr e;
    try {
      (*body)(begin, end);
    } catch (...) {
      e = std::current_exception();
    }
    const std::lock_guard lock(mutex);
    if (e && !error) error = e;
    if (--unfinished == 0) done.notify_all();
  }
};

struct Task {
  std::shared_ptr<Job> job;
  int begin, end;
};

// Workers that live for the whole process (detached at exit: they only ever wait for tasks).
class Pool {
 public:
  static Pool& instance() {
    static Pool* pool = new Pool;  // never destroyed: no worker outlives its pool
    return *pool;
  }
  void ensure_workers(int n) {
    const std::lock_guard lock(mutex_);
    while (static_cast<int>(workers_) < n) {
      std::thread([this] { work(); }).detach();
      ++workers_;
    }
  }
  void push(Task t) {
    {
      const std::lock_guard lock(mutex_);
      tasks_.push_back(std::move(t));
    }
    wake_.notify_one();
  }
  // A task of `job` that no worker has started, taken off the queue.
  bool take_of(const Job* job, Task& out) {
    const std::lock_guard lock(mutex_);
    const auto it = std::find_if(tasks_.begin(), tasks_.end(), [job](const Task& t) { return t.job.get() == job; });
    if (it == tasks_.end()) return false;
    out = std::move(*it);
    tasks_.erase(it);
    return true;
  }

 private:
  void work() {
    for (;;) {
      Task t;
      {
        std::unique_lock lock(mutex_);
        wake_.wait(lock, [this] { return !tasks_.empty(); });
        t = std::move(tasks_.front());
        tasks_.pop_front();
      }
      t.job->run(t.begin, t.end);
    }
  }
  std::mutex mutex_;
  std::condition_variable wake_;
  std::deque<Task> tasks_;
  size_t workers_ = 0;
};

}  // namespace

void parallel_for(int count, int parts, const std::function<void(int, int)>& body) {
  parts = std::min(parts, count);
  if (parts <= 1) {
    body(0, count);
    return;
  }
  auto bound = [count, parts](int k) { return static_cast<int>(static_cast<long long>(count) * k / parts); };
  Pool& pool = Pool::instance();
  pool.ensure_workers(parts - 1);
  auto job = std::make_shared<Job>();
  job->body = &body;
  job->unfinished = parts;
  for (int k = 1; k < parts; ++k) pool.push({job, bound(k), bound(k + 1)});
  job->run(bound(0), bound(1));
  for (Task t; pool.take_of(job.get(), t);) job->run(t.begin, t.end);
  std::unique_lock lock(job->mutex);
  job->done.wait(lock, [&] { return job->unfinished == 0; });
  if (job->error) std::rethrow_exception(job->error);
}

}  // namespace saccade::model
