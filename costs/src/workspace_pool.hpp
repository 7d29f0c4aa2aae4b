// Scratch space for concurrent callers of a const solver: each call takes a workspace of its own
// from the pool (or a new one) and gives it back, so that callers never share one and buffers are
// reused from call to call.
#pragma once

#include <memory>
#include <mutex>
#include <utility>
#include <vector>

namespace trussplan::detail {

template <typename Workspace>
class WorkspacePool {
 public:
  void release(std::unique_ptr<Workspace> workspace) {
    const std::lock_guard lock(mutex_);
    free_.push_back(std::move(workspace));
  }

  /// f(workspace) on a pooled workspace, a new one from make() when none is free. A workspace that
  /// f leaves by an exception may be half-updated: it is destroyed, not handed to the next caller.
  template <typename Make, typename F>
  auto with(Make&& make, F&& f) {
    std::unique_ptr<Workspace> workspace = acquire(std::forward<Make>(make));
    auto result = f(*workspace);
    release(std::move(workspace));
    return result;
  }

 private:
  template <typename Make>
  std::unique_ptr<Workspace> acquire(Make&& make) {
    {
      const std::lock_guard lock(mutex_);
      if (!free_.empty()) {
        std::unique_ptr<Workspace> workspace = std::move(free_.back());
        free_.pop_back();
        return workspace;
      }
    }
    return make();
  }

  std::mutex mutex_;
  std::vector<std::unique_ptr<Workspace>> free_;
};

}  // namespace trussplan::detail
