// harness/task_map.h: the local task map keeps the index order, in parallel as serially, and
// a failed task's error comes out after every task has ended; task bytes read back exactly.
#include "harness/task_map.h"

#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace kickbench::harness {
namespace {

TEST(TaskMap, ResultsInIndexOrderParallelOrNot) {
  const auto task = [](int i) { return std::to_string(i * i); };
  const std::vector<std::string> parallel = LocalTaskMap(true).Map(200, task);
  const std::vector<std::string> serial = LocalTaskMap(false).Map(200, task);
  ASSERT_EQ(parallel.size(), 200u);
  EXPECT_EQ(parallel, serial);
  EXPECT_EQ(parallel[17], "289");
  EXPECT_TRUE(LocalTaskMap().Map(0, task).empty());
}

TEST(TaskMap, TheFirstFailedTaskByIndexIsThrownAfterAllEnded) {
  std::atomic<int> ran{0};
  const auto task = [&](int i) -> std::string {
    ++ran;
    if (i == 7 || i == 3) throw std::runtime_error("task " + std::to_string(i));
    return "";
  };
  try {
    LocalTaskMap(true).Map(50, task);
    FAIL() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_STREQ(e.what(), "task 3");
  }
  EXPECT_EQ(ran.load(), 50);
}

TEST(TaskBytes, NumbersStringsAndVectorsReadBackBitForBit) {
  TaskBytesWriter out;
  out.Put<int>(-5);
  out.Put<double>(std::nextafter(0.1, 1.0));
  out.PutString(std::string("a\0b", 3));
  out.PutDoubles({1.0, -0.0, std::numeric_limits<double>::denorm_min()});
  const std::string bytes = out.Take();
  TaskBytesReader in(bytes);
  EXPECT_EQ(in.Get<int>(), -5);
  EXPECT_EQ(in.Get<double>(), std::nextafter(0.1, 1.0));
  EXPECT_EQ(in.GetString(), std::string("a\0b", 3));
  const std::vector<double> v = in.GetDoubles();
  ASSERT_EQ(v.size(), 3u);
  EXPECT_TRUE(std::signbit(v[1]));
  EXPECT_EQ(v[2], std::numeric_limits<double>::denorm_min());
  EXPECT_TRUE(in.AtEnd());
  EXPECT_THROW(in.Get<int>(), std::runtime_error);  // cut short
}

}  // namespace
}  // namespace kickbench::harness
