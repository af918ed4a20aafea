// Where an experiment's independent tasks run. The motor experiments (harness/
// motor_experiments.h) hand their simulations (a motor's step recordings, a robot's delay
// trials or walking run) to a TaskMap as tasks whose results travel as bytes, so a map may run
// them in this process (LocalTaskMap: TBB threads) or on the ranks of an MPI job
// (engine/mpi/mpi_executor.h: RunEverywhere). Every map gives the same bytes for the same
// tasks: a task depends only on its index and the experiment's inputs, never on where or in
// what order it runs.
#pragma once

#include <cstdint>
#include <cstring>
#include <functional>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

namespace kickbench::harness {

class TaskMap {
 public:
  virtual ~TaskMap() = default;
  // results[i] = task(i) for i in [0, n). A task that throws makes Map throw (the first
  // failed task's error, by index), after every task has ended.
  virtual std::vector<std::string> Map(int n, const std::function<std::string(int)>& task) const = 0;
};

// In this process: TBB tasks (parallel) or one after another.
class LocalTaskMap : public TaskMap {
 public:
  explicit LocalTaskMap(bool parallel = true) : parallel_(parallel) {}
  std::vector<std::string> Map(int n, const std::function<std::string(int)>& task) const override;

 private:
  bool parallel_;
};

// A task's result as bytes: numbers as their raw bytes (every rank runs the same binary on
// the same architecture), strings and vectors with their length first.
class TaskBytesWriter {
 public:
  template <typename T>
  void Put(const T& v) {
    static_assert(std::is_trivially_copyable_v<T>);
    bytes_.append(reinterpret_cast<const char*>(&v), sizeof v);
  }
  void PutString(const std::string& s) {
    Put<uint64_t>(s.size());
    bytes_ += s;
  }
  void PutDoubles(const std::vector<double>& v) {
    Put<uint64_t>(v.size());
    bytes_.append(reinterpret_cast<const char*>(v.data()), v.size() * sizeof(double));
  }
  std::string Take() { return std::move(bytes_); }

 private:
  std::string bytes_;
};

class TaskBytesReader {
 public:
  explicit TaskBytesReader(const std::string& bytes) : bytes_(bytes) {}
  template <typename T>
  T Get() {
    static_assert(std::is_trivially_copyable_v<T>);
    T v;
    std::memcpy(&v, Take(sizeof v), sizeof v);
    return v;
  }
  std::string GetString() {
    const uint64_t n = Get<uint64_t>();
    return std::string(Take(n), n);
  }
  std::vector<double> GetDoubles() {
    const uint64_t n = Get<uint64_t>();
    if (n > bytes_.size() / sizeof(double)) throw std::runtime_error("task result: a vector longer than its bytes");
    std::vector<double> v(n);
    std::memcpy(v.data(), Take(n * sizeof(double)), n * sizeof(double));
    return v;
  }
  bool AtEnd() const { return at_ == bytes_.size(); }

 private:
  const char* Take(size_t n) {
    if (n > bytes_.size() - at_) throw std::runtime_error("task result: cut short");
    const char* p = bytes_.data() + at_;
    at_ += n;
    return p;
  }
  const std::string& bytes_;
  size_t at_ = 0;
};

}  // namespace kickbench::harness
