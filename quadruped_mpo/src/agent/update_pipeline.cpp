#include "quadruped_mpo/agent/update_pipeline.h"

#include <stdexcept>
#include <utility>

namespace quadruped_mpo {

UpdatePipeline::UpdatePipeline() : thread_([this] { run(); }) {}

UpdatePipeline::~UpdatePipeline() {
  // Work still out finishes first (its failure has no one to go to any more).
  {
    std::unique_lock<std::mutex> lock(mutex_);
    changed_.wait(lock, [this] { return !running_; });
    stop_ = true;
  }
  changed_.notify_all();
  thread_.join();
}

void UpdatePipeline::launch(std::function<void()> work) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (launched_) throw std::logic_error("UpdatePipeline::launch: the previous work was not waited for");
  work_ = std::move(work);
  launched_ = running_ = true;
  failure_ = nullptr;
  changed_.notify_all();
}

void UpdatePipeline::wait() {
  std::unique_lock<std::mutex> lock(mutex_);
  if (!launched_) return;
  changed_.wait(lock, [this] { return !running_; });
  launched_ = false;
  if (failure_) std::rethrow_exception(std::exchange(failure_, nullptr));
}

void UpdatePipeline::run() {
  std::unique_lock<std::mutex> lock(mutex_);
  while (true) {
    // Sleep until work comes or the owner ends the thread.
    changed_.wait(lock, [this] { return stop_ || (running_ && work_); });
    if (stop_) return;
    // The work runs outside the lock; its end, or what it threw, is handed back under it.
    std::function<void()> work = std::move(work_);
    work_ = nullptr;
    lock.unlock();
    std::exception_ptr failure;
    try {
      work();
    } catch (...) {
      failure = std::current_exception();
    }
    lock.lock();
    failure_ = failure;
    running_ = false;
    changed_.notify_all();
  }
}

}  // namespace quadruped_mpo
