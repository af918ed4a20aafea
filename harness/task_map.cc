#include "harness/task_map.h"

#include <exception>

#include <tbb/parallel_for.h>

namespace kickbench::harness {

std::vector<std::string> LocalTaskMap::Map(int n, const std::function<std::string(int)>& task) const {
  std::vector<std::string> results(n);
  std::vector<std::exception_ptr> errors(n);
  const auto run = [&](int i) {
    try {
      results[i] = task(i);
    } catch (...) {
      errors[i] = std::current_exception();
    }
  };
  if (parallel_ && n > 1) {
    tbb::parallel_for(0, n, run);
  } else {
    for (int i = 0; i < n; ++i) run(i);
  }
  for (const std::exception_ptr& e : errors) {
    if (e) std::rethrow_exception(e);
  }
  return results;
}

}  // namespace kickbench::harness
