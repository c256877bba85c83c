// A full disk, made on purpose: while one of these lives, this process cannot write files past
// max_bytes (RLIMIT_FSIZE; writes beyond fail with EFBIG, as they would fail with ENOSPC on a full
// disk, and SIGXFSZ is ignored so the writer sees the error). Root is bound by it too, unlike
// file permissions, so tests of "disk full" run the same under CI's root.
#pragma once

#include <sys/resource.h>

#include <csignal>
#include <stdexcept>

namespace quadruped_common {

class FileSizeLimit {
 public:
  explicit FileSizeLimit(rlim_t max_bytes) {
    if (getrlimit(RLIMIT_FSIZE, &saved_) != 0) throw std::runtime_error("getrlimit(RLIMIT_FSIZE) failed");
    previous_handler_ = std::signal(SIGXFSZ, SIG_IGN);
    rlimit limited = saved_;
    limited.rlim_cur = max_bytes;
    if (setrlimit(RLIMIT_FSIZE, &limited) != 0) throw std::runtime_error("setrlimit(RLIMIT_FSIZE) failed");
  }
  ~FileSizeLimit() {
    setrlimit(RLIMIT_FSIZE, &saved_);
    std::signal(SIGXFSZ, previous_handler_);
  }
  FileSizeLimit(const FileSizeLimit&) = delete;
  FileSizeLimit& operator=(const FileSizeLimit&) = delete;

 private:
  rlimit saved_{};
  void (*previous_handler_)(int) = SIG_DFL;
};

}  // namespace quadruped_common
