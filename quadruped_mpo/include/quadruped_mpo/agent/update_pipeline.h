// The pipelined schedule's worker (AgentConfig::schedule pipelined): one long-lived thread that
// runs the gradient steps the agent hands it while the agent's own thread acts and steps the
// environment. Long-lived so that the learner's OpenMP team is made once, not at every update.
#pragma once

#include <condition_variable>
#include <exception>
#include <functional>
#include <mutex>
#include <thread>

namespace quadruped_mpo {

class UpdatePipeline {
 public:
  UpdatePipeline();
  // Waits for the work in progress, then ends the thread.
  ~UpdatePipeline();
  UpdatePipeline(const UpdatePipeline&) = delete;
  UpdatePipeline& operator=(const UpdatePipeline&) = delete;

  // Starts work on the worker thread; std::logic_error while earlier work has not been waited for.
  void launch(std::function<void()> work);
  // Blocks until the launched work has ended and rethrows what it threw; no-op when none is out.
  void wait();
  // Whether work was launched and not yet waited for.
  bool busy() const { return launched_; }

 private:
  void run();

  std::mutex mutex_;
  std::condition_variable changed_;
  std::function<void()> work_;  // set by launch, cleared by the worker when it has run it
  bool launched_ = false;       // launched and not waited for (the owner's side)
  bool running_ = false;        // the worker holds work (its side)
  bool stop_ = false;
  std::exception_ptr failure_;
  std::thread thread_;
};

}  // namespace quadruped_mpo
