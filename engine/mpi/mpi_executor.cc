// The MPI executor (engine/mpi/mpi_executor.h). The only file that includes mpi.h.
//
// Protocol (MPI_COMM_WORLD, byte messages in engine/wire.h's format; rank 0 "lead", the others
// "workers"):
//   worker -> lead  kHello    u8 ok, string: the inputs' fingerprint, or why they did not load
//   worker -> lead  kRequest  i32 n: n more trials, one per free thread
//   lead -> worker  kWork     u64 job, u32 count, count x (u32 position, string condition,
//                             i32 trial index, u64 seed)
//   worker -> lead  kResult   u64 job, u32 position, u8 ok, the outcome or the error's text
//   both ways       kAlive    nothing: sent every 2 s, so that silence means a dead peer
//   lead -> worker  kStop     nothing; the worker's last word is kStopAck (its RankStats)
// One thread per process makes every MPI call (MPI_THREAD_SERIALIZED): on the lead a service
// thread (the command runs on the main thread), on a worker its main thread. Trials run on
// plain threads, one trial per thread at a time, each taking the next trial when it is free
// (a TBB task would have to block while it waits for the next trial to arrive).
#include "engine/mpi/mpi_executor.h"

#include <mpi.h>
#include <signal.h>
#include <unistd.h>

#include <tbb/info.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <deque>
#include <exception>
#include <limits>
#include <list>
#include <mutex>
#include <optional>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "engine/files.h"
#include "engine/wire.h"

namespace kickbench::engine {

bool MpiAvailable() { return true; }

namespace {

using Clock = std::chrono::steady_clock;
constexpr auto kAliveEvery = std::chrono::seconds(2);
// MPI has no wait that both sleeps and wakes on a message (OpenMPI's blocking calls spin), so
// the thread that makes the MPI calls polls: rank 0 every 0.5 ms after a message, backing off to
// every 2 ms while nothing comes (polling every 0.5 ms throughout took 12 % more CPU than one
// process, from the trials); a worker every 0.5 ms while a thread of its waits for its next
// trial, and otherwise sleeps until a trial ends (or 5 ms, for rank 0's keep-alive and stop).
constexpr auto kPollEvery = std::chrono::microseconds(500);
constexpr auto kPollIdle = std::chrono::microseconds(2000);
constexpr auto kWorkerIdle = std::chrono::microseconds(5000);

std::chrono::microseconds Backoff(std::chrono::microseconds interval, bool busy) {
  return busy ? kPollEvery : std::min(2 * interval, kPollIdle);
}

enum Tag : int { kHello = 1, kRequest, kWork, kResult, kAlive, kStop, kStopAck };

int g_rank = 0;

// Ends the whole job with one line on stderr: for faults no rank can recover from (a dead or
// silent peer, a failed MPI call). What rank 0 had staged stays staged.
[[noreturn]] void AbortJob(const std::string& message) {
  signal(SIGTERM, SIG_DFL);  // this line says why; not rank 0's "the job was ended" after it
  const std::string who = g_rank == 0 ? "" : "MPI rank " + std::to_string(g_rank) + ": ";
  std::fprintf(stderr, "kickbench: %s%s\n", who.c_str(), message.c_str());
  std::fflush(stderr);
  MPI_Abort(MPI_COMM_WORLD, 1);
  std::_Exit(1);
}

void Check(int rc, const char* call) {
  if (rc == MPI_SUCCESS) return;
  char text[MPI_MAX_ERROR_STRING];
  int n = 0;
  MPI_Error_string(rc, text, &n);
  AbortJob(std::string(call) + " failed (" + std::string(text, n) +
           "): a rank died or its node is unreachable; ending the job (what is staged stays staged: run the "
           "same command again to resume)");
}

std::string Seconds(double s) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g s", s);
  return buf;
}

// What a rank's threads did (KICKBENCH_MPI_STATS=1 prints it): the trials and their wall time,
// and the waits of a thread between two trials of the same Executor::Run (the messages'
// cost per trial: the free thread's request, rank 0's answer, both ends' polling).
struct RankStats {
  uint64_t trials = 0, waits = 0;
  double trial_s = 0, wait_s = 0;
  void AddTrial(std::chrono::duration<double> d) { ++trials, trial_s += d.count(); }
  void AddWait(std::chrono::duration<double> d) { ++waits, wait_s += d.count(); }
  void Write(WireWriter* out) const {
    out->U64(trials);
    out->Double(trial_s);
    out->U64(waits);
    out->Double(wait_s);
  }
  static RankStats Read(WireReader* in) {
    RankStats s;
    s.trials = in->U64();
    s.trial_s = in->Double();
    s.waits = in->U64();
    s.wait_s = in->Double();
    return s;
  }
  std::string Describe() const {
    char buf[256];
    std::snprintf(buf, sizeof buf, "%llu trials, %.2f s in trials (%.3f s each), %llu waits for the next trial: %.3f ms each",
                  static_cast<unsigned long long>(trials), trial_s, trials ? trial_s / trials : 0.0,
                  static_cast<unsigned long long>(waits), waits ? 1e3 * wait_s / waits : 0.0);
    return buf;
  }
};

struct Message {
  int source = 0, tag = 0;
  std::string bytes;
};

// Non-blocking point-to-point messages: sends are kept until MPI has them, receives polled.
class Link {
 public:
  void Send(int dest, int tag, std::string bytes) {
    pending_.push_back({std::make_unique<std::string>(std::move(bytes)), MPI_REQUEST_NULL});
    Pending& p = pending_.back();
    Check(MPI_Isend(p.bytes->data(), static_cast<int>(p.bytes->size()), MPI_BYTE, dest, tag, MPI_COMM_WORLD,
                    &p.request),
          "MPI_Isend");
  }
  std::optional<Message> Poll() {
    Flushed();
    int flag = 0;
    MPI_Status status;
    Check(MPI_Iprobe(MPI_ANY_SOURCE, MPI_ANY_TAG, MPI_COMM_WORLD, &flag, &status), "MPI_Iprobe");
    if (!flag) return std::nullopt;
    int count = 0;
    Check(MPI_Get_count(&status, MPI_BYTE, &count), "MPI_Get_count");
    Message m{status.MPI_SOURCE, status.MPI_TAG, std::string(count, '\0')};
    Check(MPI_Recv(m.bytes.data(), count, MPI_BYTE, m.source, m.tag, MPI_COMM_WORLD, MPI_STATUS_IGNORE), "MPI_Recv");
    return m;
  }
  // Whether every send has left (MPI holds its own copy).
  bool Flushed() {
    for (auto it = pending_.begin(); it != pending_.end();) {
      int done = 0;
      Check(MPI_Test(&it->request, &done, MPI_STATUS_IGNORE), "MPI_Test");
      it = done ? pending_.erase(it) : std::next(it);
    }
    return pending_.empty();
  }

 private:
  struct Pending {
    std::unique_ptr<std::string> bytes;
    MPI_Request request;
  };
  std::list<Pending> pending_;
};

int ThreadCount(int threads) { return threads > 0 ? threads : std::max(1, tbb::info::default_concurrency()); }

// ---------------------------------------------------------------------------------------
// Rank 0.

class LeadExecutor : public Executor {
 public:
  LeadExecutor(int size, int threads, double timeout_s, std::string fingerprint)
      : state_(std::make_unique<State>()), threads_(ThreadCount(threads)), timeout_s_(timeout_s),
        fingerprint_(std::move(fingerprint)) {
    state_->workers.resize(size);
    for (Worker& w : state_->workers) w.heard = Clock::now();
    service_ = std::thread([this] { Serve(); });
  }
  ~LeadExecutor() override { Finish(); }

  std::vector<harness::TrialOutcome> Run(const robot_model::RobotModel& model,
                                         const std::vector<harness::TrialSpec>& specs,
                                         const harness::ControllerFactory& factory,
                                         const Progress& progress) const override;

  // Stops the workers and the service thread.
  void Finish() {
    {
      std::lock_guard<std::mutex> lock(state_->mutex);
      if (state_->stopping) return;
      state_->stopping = true;
    }
    state_->wake.notify_all();
    service_.join();
    const char* stats = std::getenv("KICKBENCH_MPI_STATS");
    if (stats != nullptr && std::strcmp(stats, "1") == 0) {
      std::fprintf(stderr, "kickbench: MPI rank 0: %s\n", state_->local.Describe().c_str());
      for (size_t r = 1; r < state_->workers.size(); ++r) {
        std::fprintf(stderr, "kickbench: MPI rank %zu: %s\n", r, state_->workers[r].stats.Describe().c_str());
      }
    }
  }

 private:
  struct Job {
    uint64_t id = 0;
    const std::vector<harness::TrialSpec>* specs = nullptr;
    std::vector<harness::TrialOutcome>* outcomes = nullptr;
    std::vector<char> have;
    size_t next = 0;  // the first trial not handed out yet
    size_t done = 0;
    std::string error;
    bool input_error = false;  // a rank's inputs: std::invalid_argument
  };
  struct Worker {
    Clock::time_point heard;
    int wanted = 0;       // trials it asked for and has not been sent
    bool ready = false;   // said hello with rank 0's fingerprint
    std::string failed;   // why it cannot run trials
    bool acked = false;   // answered kStop
    RankStats stats;      // sent with kStopAck
  };
  struct State {
    std::mutex mutex;
    std::condition_variable wake;  // the service thread: a job or a stop
    std::condition_variable done;  // Run: a trial finished or the job failed
    std::optional<Job> job;
    uint64_t jobs = 0;
    std::vector<Worker> workers;  // [0] unused
    bool stopping = false;
    RankStats local;  // rank 0's own threads
  };

  void Fail(Job* job, const std::string& error, bool input) const {
    if (!job->error.empty()) return;
    job->error = error;
    job->input_error = input;
    job->next = job->specs->size();
    state_->done.notify_all();
  }
  void Serve();
  void Handle(const Message& m, Link* link);
  void Assign(Link* link);

  std::unique_ptr<State> state_;
  mutable std::mutex run_mutex_;
  const int threads_;
  const double timeout_s_;
  const std::string fingerprint_;
  std::thread service_;
};

std::vector<harness::TrialOutcome> LeadExecutor::Run(const robot_model::RobotModel& model,
                                                     const std::vector<harness::TrialSpec>& specs,
                                                     const harness::ControllerFactory& factory,
                                                     const Progress& progress) const {
  std::vector<harness::TrialOutcome> outcomes(specs.size());
  if (specs.empty()) return outcomes;
  // One job at a time: callers on several threads (the discrepancy workflow's parallel fits)
  // take turns; each job's trials still spread over every rank.
  const std::lock_guard<std::mutex> one_job(run_mutex_);
  State& s = *state_;
  std::unique_lock<std::mutex> lock(s.mutex);
  for (const Worker& w : s.workers) {
    if (!w.failed.empty()) throw std::invalid_argument(w.failed);
  }
  s.job.emplace(Job{});  // (not emplace(): clang 14 rejects it for a nested struct with member initializers)
  Job& job = *s.job;
  job.id = ++s.jobs;
  job.specs = &specs;
  job.outcomes = &outcomes;
  job.have.assign(specs.size(), 0);
  lock.unlock();
  s.wake.notify_all();

  // This rank's share: each thread takes the next trial not handed out.
  std::vector<std::thread> local;
  for (int t = 0; t < threads_; ++t) {
    local.emplace_back([&] {
      for (;;) {
        size_t i = 0;
        {
          std::lock_guard<std::mutex> l(s.mutex);
          if (job.next >= specs.size()) return;
          i = job.next++;
        }
        const Clock::time_point start = Clock::now();
        std::optional<harness::TrialOutcome> o;
        std::string error;
        try {
          o = harness::RunTrial(model, specs[i], factory);
        } catch (const std::exception& e) {
          error = "trial " + std::to_string(specs[i].index) + " of " + specs[i].condition + ": " + e.what();
        }
        std::lock_guard<std::mutex> l(s.mutex);
        s.local.AddTrial(Clock::now() - start);
        if (!error.empty()) {
          Fail(&job, error, false);
        } else if (!job.have[i]) {
          outcomes[i] = std::move(*o);
          job.have[i] = 1;
          ++job.done;
          s.done.notify_all();
        }
      }
    });
  }

  // Progress on this thread, in order, one call per finished trial.
  int reported = 0;
  lock.lock();
  for (;;) {
    s.done.wait(lock, [&] { return static_cast<int>(job.done) > reported || !job.error.empty(); });
    if (!job.error.empty()) break;
    const int done = static_cast<int>(job.done);
    if (progress) {
      lock.unlock();
      while (reported < done) progress(++reported);
      lock.lock();
    }
    reported = done;
    if (job.done == specs.size()) break;
  }
  const std::string error = job.error;
  const bool input_error = job.input_error;
  lock.unlock();
  for (std::thread& t : local) t.join();
  lock.lock();
  s.job.reset();  // late results of a failed job are dropped
  lock.unlock();
  if (!error.empty()) {
    if (input_error) throw std::invalid_argument(error);
    throw std::runtime_error(error);
  }
  return outcomes;
}

void LeadExecutor::Handle(const Message& m, Link* link) {
  State& s = *state_;
  if (m.source <= 0 || m.source >= static_cast<int>(s.workers.size())) {
    AbortJob("a message from rank " + std::to_string(m.source) + ", which is no worker of this job");
  }
  const std::string rank = "MPI rank " + std::to_string(m.source);
  WireReader in(m.bytes, rank + "'s message (tag " + std::to_string(m.tag) + ")");
  std::lock_guard<std::mutex> lock(s.mutex);
  Worker& w = s.workers[m.source];
  w.heard = Clock::now();
  try {
    switch (m.tag) {
      case kHello: {
        const bool ok = in.U8() != 0;
        const std::string text = in.String();
        if (!ok) {
          w.failed = rank + ": " + text;
        } else if (text != fingerprint_) {
          w.failed = rank + " read other inputs than rank 0 (the suite, gate, robot or data files, or the binary "
                     "differ): every rank must see the same files and run the same build";
        } else {
          w.ready = true;
        }
        if (!w.failed.empty() && s.job) Fail(&*s.job, w.failed, true);
        break;
      }
      case kRequest:
        w.wanted += in.I32();
        break;
      case kResult: {
        const uint64_t id = in.U64();
        const uint32_t position = in.U32();
        const bool ok = in.U8() != 0;
        if (!s.job || s.job->id != id) break;  // of a failed job
        Job& job = *s.job;
        if (position >= job.specs->size()) AbortJob(rank + " returned trial position " + std::to_string(position));
        const harness::TrialSpec& spec = (*job.specs)[position];
        if (!ok) {
          Fail(&job, rank + ": " + in.String(), false);
          break;
        }
        harness::TrialOutcome o = DecodeOutcome(&in);
        if (o.index != spec.index || o.seed != spec.seed || o.condition != spec.condition) {
          Fail(&job, rank + " returned another trial than trial " + std::to_string(spec.index) + " of " +
                         spec.condition + " (its inputs differ from rank 0's)", true);
          break;
        }
        if (!job.have[position]) {
          (*job.outcomes)[position] = std::move(o);
          job.have[position] = 1;
          ++job.done;
          s.done.notify_all();
        }
        break;
      }
      case kAlive:
        break;
      case kStopAck:
        w.acked = true;
        w.stats = RankStats::Read(&in);
        break;
      default:
        AbortJob(rank + " sent a message with tag " + std::to_string(m.tag) + ", which this build does not know");
    }
  } catch (const std::runtime_error& e) {
    AbortJob(std::string("a garbled message: ") + e.what());
  }
  (void)link;
}

void LeadExecutor::Assign(Link* link) {
  State& s = *state_;
  if (!s.job || !s.job->error.empty()) return;
  Job& job = *s.job;
  for (size_t r = 1; r < s.workers.size() && job.next < job.specs->size(); ++r) {
    Worker& w = s.workers[r];
    if (!w.ready || w.wanted <= 0) continue;
    const size_t count = std::min<size_t>(w.wanted, job.specs->size() - job.next);
    WireWriter out;
    out.U64(job.id);
    out.U32(static_cast<uint32_t>(count));
    for (size_t k = 0; k < count; ++k, ++job.next) {
      const harness::TrialSpec& spec = (*job.specs)[job.next];
      out.U32(static_cast<uint32_t>(job.next));
      out.String(spec.condition);
      out.I32(spec.index);
      out.U64(spec.seed);
    }
    w.wanted -= static_cast<int>(count);
    link->Send(static_cast<int>(r), kWork, out.bytes());
  }
}

void LeadExecutor::Serve() {
  State& s = *state_;
  Link link;
  const auto timeout = std::chrono::duration<double>(timeout_s_);
  auto last_alive = Clock::now();
  bool stop_sent = false;
  std::chrono::microseconds interval = kPollEvery;
  for (;;) {
    bool busy = false;
    while (std::optional<Message> m = link.Poll()) {
      busy = true;
      Handle(*m, &link);
    }
    std::unique_lock<std::mutex> lock(s.mutex);
    Assign(&link);
    if (s.stopping && !stop_sent) {
      for (size_t r = 1; r < s.workers.size(); ++r) link.Send(static_cast<int>(r), kStop, "");
      stop_sent = true;
    }
    bool all_acked = true;
    const Clock::time_point now = Clock::now();
    for (size_t r = 1; r < s.workers.size(); ++r) {
      const Worker& w = s.workers[r];
      all_acked = all_acked && w.acked;
      if (!w.acked && now - w.heard > timeout) {
        AbortJob("MPI rank " + std::to_string(r) + " has sent nothing for " + Seconds(timeout_s_) +
                 " (it died, hangs, or its node is unreachable): ending the job (the conditions finished so far "
                 "stay staged: run the same command again, with any number of ranks, to resume)");
      }
    }
    if (stop_sent && all_acked && link.Flushed()) return;
    if (!stop_sent && now - last_alive >= kAliveEvery) {
      for (size_t r = 1; r < s.workers.size(); ++r) link.Send(static_cast<int>(r), kAlive, "");
      last_alive = now;
    }
    interval = Backoff(interval, busy);
    if (!busy) s.wake.wait_for(lock, interval);  // a new job or a stop wakes it at once
  }
}

// ---------------------------------------------------------------------------------------
// The other ranks.

struct Item {
  uint64_t job = 0;
  uint32_t position = 0;
  std::string condition;
  int index = 0;
  uint64_t seed = 0;
};

// `threads` threads running the items they are given; the encoded results go to `results`.
class TrialPool {
 public:
  TrialPool(const TrialSource& source, int threads) : source_(source) {
    for (int t = 0; t < threads; ++t) threads_.emplace_back([this] { Work(); });
  }
  ~TrialPool() { Stop(); }
  void Add(Item item) {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      items_.push_back(std::move(item));
    }
    have_items_.notify_one();
  }
  // Waits up to `wait` for results; returns the ones there are.
  std::vector<std::string> Results(std::chrono::microseconds wait) {
    std::unique_lock<std::mutex> lock(mutex_);
    have_results_.wait_for(lock, wait, [&] { return !results_.empty(); });
    std::vector<std::string> r(std::make_move_iterator(results_.begin()), std::make_move_iterator(results_.end()));
    results_.clear();
    return r;
  }
  RankStats stats() {
    std::lock_guard<std::mutex> lock(mutex_);
    return stats_;
  }
  // Drops the items not started and waits for the running ones.
  void Stop() {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      stop_ = true;
      items_.clear();
    }
    have_items_.notify_all();
    for (std::thread& t : threads_) {
      if (t.joinable()) t.join();
    }
  }

 private:
  void Work() {
    Clock::time_point free_since;
    uint64_t last_job = 0;
    for (;;) {
      Item item;
      {
        std::unique_lock<std::mutex> lock(mutex_);
        have_items_.wait(lock, [&] { return stop_ || !items_.empty(); });
        if (stop_) return;
        item = std::move(items_.front());
        items_.pop_front();
        if (item.job == last_job) stats_.AddWait(Clock::now() - free_since);
      }
      const Clock::time_point start = Clock::now();
      WireWriter out;
      out.U64(item.job);
      out.U32(item.position);
      try {
        const TrialRecipe r = source_.Trial(item.condition, item.index);
        if (r.spec.seed != item.seed) {
          throw std::invalid_argument("trial " + std::to_string(item.index) + " of " + item.condition + " has seed " +
                                      std::to_string(r.spec.seed) + " here, " + std::to_string(item.seed) +
                                      " on rank 0: the ranks read other inputs");
        }
        const harness::TrialOutcome o = harness::RunTrial(*r.model, r.spec, r.factory);
        out.U8(1);
        EncodeOutcome(o, &out);
      } catch (const std::exception& e) {
        out = WireWriter();
        out.U64(item.job);
        out.U32(item.position);
        out.U8(0);
        out.String("trial " + std::to_string(item.index) + " of " + item.condition + ": " + e.what());
      }
      free_since = Clock::now();
      last_job = item.job;
      {
        std::lock_guard<std::mutex> lock(mutex_);
        results_.push_back(out.bytes());
        stats_.AddTrial(free_since - start);
      }
      have_results_.notify_one();
    }
  }

  const TrialSource& source_;
  std::mutex mutex_;
  RankStats stats_;
  std::condition_variable have_items_, have_results_;
  std::deque<Item> items_;
  std::vector<std::string> results_;
  bool stop_ = false;
  std::vector<std::thread> threads_;
};

// Serves trials until rank 0 says stop.
void ServeTrials(const std::function<std::unique_ptr<TrialSource>()>& make_source, int thread_option,
                 double timeout_s) {
  Link link;
  std::unique_ptr<TrialSource> source;
  WireWriter hello;
  try {
    source = make_source();
    const std::string fingerprint = source->Fingerprint();
    source->Prepare();
    hello.U8(1);
    hello.String(fingerprint);
  } catch (const std::exception& e) {
    source.reset();
    hello = WireWriter();
    hello.U8(0);
    hello.String(e.what());
  }
  link.Send(0, kHello, hello.bytes());
  const int threads = ThreadCount(thread_option);
  std::optional<TrialPool> pool;
  if (source) pool.emplace(*source, threads);

  const auto timeout = std::chrono::duration<double>(timeout_s);
  Clock::time_point heard = Clock::now(), last_alive = heard;
  int in_flight = 0, requested = 0;
  for (;;) {
    bool busy = false;
    bool stop = false;
    while (std::optional<Message> m = link.Poll()) {
      busy = true;
      heard = Clock::now();
      if (m->source != 0) AbortJob("a message from rank " + std::to_string(m->source) + ", expected rank 0's only");
      WireReader in(m->bytes, "rank 0's message (tag " + std::to_string(m->tag) + ")");
      try {
        if (m->tag == kWork) {
          const uint64_t job = in.U64();
          const uint32_t count = in.U32();
          for (uint32_t k = 0; k < count; ++k) {
            Item item;
            item.job = job;
            item.position = in.U32();
            item.condition = in.String();
            item.index = in.I32();
            item.seed = in.U64();
            if (pool) pool->Add(std::move(item));
          }
          requested -= static_cast<int>(count);
          in_flight += static_cast<int>(count);
        } else if (m->tag == kStop) {
          stop = true;
        } else if (m->tag != kAlive) {
          AbortJob("rank 0 sent a message with tag " + std::to_string(m->tag) + ", which this build does not know");
        }
      } catch (const std::runtime_error& e) {
        AbortJob(std::string("a garbled message: ") + e.what());
      }
      if (stop) break;
    }
    if (stop) {
      RankStats stats;
      if (pool) {
        pool->Stop();
        stats = pool->stats();
      }
      WireWriter ack;
      stats.Write(&ack);
      link.Send(0, kStopAck, ack.bytes());
      while (!link.Flushed()) std::this_thread::sleep_for(kPollEvery);
      return;
    }
    if (pool) {
      for (std::string& r : pool->Results(std::chrono::microseconds(0))) {
        link.Send(0, kResult, std::move(r));
        --in_flight;
        busy = true;
      }
      const int free = threads - in_flight - requested;
      if (free > 0) {
        WireWriter out;
        out.I32(free);
        link.Send(0, kRequest, out.bytes());
        requested += free;
      }
    }
    const Clock::time_point now = Clock::now();
    if (now - heard > timeout) {
      AbortJob("no word from rank 0 for " + Seconds(timeout_s) +
               " (it died, hangs, or its node is unreachable): ending the job");
    }
    if (now - last_alive >= kAliveEvery) {
      link.Send(0, kAlive, "");
      last_alive = now;
    }
    if (!busy) {
      if (pool) {
        // All threads busy: nothing to poll for but a stop; a finished trial wakes it at once.
        const bool waiting = in_flight < threads;
        for (std::string& r : pool->Results(waiting ? kPollEvery : kWorkerIdle)) {
          link.Send(0, kResult, std::move(r));
          --in_flight;
        }
      } else {
        std::this_thread::sleep_for(kWorkerIdle);
      }
    }
  }
}

// Rank 0's one line when the job is ended from outside (mpirun after a rank died, scancel).
char g_sigterm_message[512];
void OnSigterm(int) {
  const ssize_t ignored = ::write(2, g_sigterm_message, std::strlen(g_sigterm_message));
  (void)ignored;
  ::_exit(128 + SIGTERM);
}

double TimeoutSeconds(double fallback) {
  const char* env = std::getenv("KICKBENCH_MPI_TIMEOUT_S");
  if (env == nullptr || *env == '\0') return fallback;
  char* end = nullptr;
  const double v = std::strtod(env, &end);
  if (*end != '\0' || !std::isfinite(v) || v <= 0) {
    throw std::invalid_argument(std::string("environment variable KICKBENCH_MPI_TIMEOUT_S: expected a number of "
                                            "seconds > 0, got '") + std::string(env).substr(0, 40) + "'");
  }
  return v;
}

// Runs `call` (MPI_Init, MPI_Finalize: collective, and no timeout of their own) and ends the
// process with one line if it has not returned within `timeout_s` (a rank that never started,
// or hangs): a non-zero exit, on which mpirun ends the job.
template <typename Call>
int WithDeadline(double timeout_s, const char* what, Call call) {
  std::mutex mutex;
  std::condition_variable returned;
  bool done = false;
  std::thread watchdog([&] {
    std::unique_lock<std::mutex> lock(mutex);
    if (!returned.wait_for(lock, std::chrono::duration<double>(timeout_s), [&] { return done; })) {
      std::fprintf(stderr, "kickbench: %s%s has not returned after %s (a rank did not start, or hangs): ending the job\n",
                   g_rank == 0 ? "" : ("MPI rank " + std::to_string(g_rank) + ": ").c_str(), what,
                   Seconds(timeout_s).c_str());
      std::fflush(stderr);
      std::_Exit(1);
    }
  });
  const int rc = call();
  {
    std::lock_guard<std::mutex> lock(mutex);
    done = true;
  }
  returned.notify_one();
  watchdog.join();
  return rc;
}

}  // namespace

namespace {

// MPI for one command: started with a deadline (MPI_Init is collective, with no timeout of its
// own), errors returned rather than fatal, this rank and the job's size.
struct Session {
  explicit Session(double fallback_timeout_s) : timeout_s(fallback_timeout_s) {
    // The timeout before MPI_Init; a bad value is said after it, by rank 0.
    try {
      timeout_s = TimeoutSeconds(fallback_timeout_s);
    } catch (...) {
      error = std::current_exception();
    }
    int provided = 0;
    if (WithDeadline(timeout_s, "MPI_Init_thread", [&] {
          return MPI_Init_thread(nullptr, nullptr, MPI_THREAD_SERIALIZED, &provided);
        }) != MPI_SUCCESS) {
      throw std::runtime_error("MPI_Init_thread failed");
    }
    MPI_Comm_set_errhandler(MPI_COMM_WORLD, MPI_ERRORS_RETURN);
    Check(MPI_Comm_rank(MPI_COMM_WORLD, &g_rank), "MPI_Comm_rank");
    Check(MPI_Comm_size(MPI_COMM_WORLD, &size), "MPI_Comm_size");
    if (provided < MPI_THREAD_SERIALIZED) AbortJob("the MPI library offers no MPI_THREAD_SERIALIZED");
    SetContextMpiRanks(size);
  }
  void Finalize() const { WithDeadline(timeout_s, "MPI_Finalize", [] { return MPI_Finalize(); }); }

  double timeout_s;
  int size = 1;
  std::exception_ptr error;  // KICKBENCH_MPI_TIMEOUT_S's: every rank reads the same variable
};

// Rank 0's one line when the job is ended from outside.
void SayWhenTerminated(const char* what_stays) {
  std::snprintf(g_sigterm_message, sizeof g_sigterm_message,
                "kickbench: the MPI job was ended (SIGTERM: a rank died, or the job was cancelled or ran out of "
                "time); %s\n",
                what_stays);
  struct sigaction action = {};
  action.sa_handler = OnSigterm;
  sigaction(SIGTERM, &action, nullptr);
}

// Waits for `request` (a non-blocking collective) until `deadline`; past it, ends the job.
void WaitOrAbort(MPI_Request* request, Clock::time_point deadline, const std::string& what) {
  for (;;) {
    int done = 0;
    Check(MPI_Test(request, &done, MPI_STATUS_IGNORE), "MPI_Test");
    if (done) return;
    if (Clock::now() > deadline) {
      AbortJob(what + ": a rank has not joined in time (it died, hangs, or its node is unreachable); ending the job");
    }
    std::this_thread::sleep_for(kPollEvery);
  }
}

// The task map of RunEverywhere: task i on rank i mod size, every result to every rank.
class RankTaskMap : public harness::TaskMap {
 public:
  RankTaskMap(int size, int threads, double timeout_s) : size_(size), threads_(threads), timeout_s_(timeout_s) {}
  std::vector<std::string> Map(int n, const std::function<std::string(int)>& task) const override {
    const Clock::time_point start = Clock::now();
    std::vector<int> mine;
    for (int i = g_rank; i < n; i += size_) mine.push_back(i);
    std::vector<std::string> results(mine.size());
    std::vector<std::string> errors(mine.size());
    tbb::task_arena arena(threads_ > 0 ? threads_ : tbb::task_arena::automatic);
    arena.execute([&] {
      tbb::parallel_for(size_t{0}, mine.size(), [&](size_t k) {
        try {
          results[k] = task(mine[k]);
        } catch (const std::exception& e) {
          errors[k] = e.what();
          if (errors[k].empty()) errors[k] = "a task failed";
        }
      });
    });
    WireWriter out;
    for (size_t k = 0; k < mine.size(); ++k) {
      out.U32(static_cast<uint32_t>(mine[k]));
      out.U8(errors[k].empty() ? 1 : 0);
      out.String(errors[k].empty() ? results[k] : errors[k]);
    }
    const std::string bytes = out.bytes();
    if (bytes.size() > static_cast<size_t>(std::numeric_limits<int>::max())) {
      AbortJob("a rank's task results exceed 2 GB, more than one MPI message carries");
    }
    // Twice this rank's own share's time: the others' shares are of the same size.
    const Clock::time_point deadline =
        Clock::now() + std::chrono::duration_cast<Clock::duration>(2 * (Clock::now() - start) +
                                                                    std::chrono::duration<double>(timeout_s_));
    int length = static_cast<int>(bytes.size());
    std::vector<int> lengths(size_), offsets(size_, 0);
    MPI_Request request;
    Check(MPI_Iallgather(&length, 1, MPI_INT, lengths.data(), 1, MPI_INT, MPI_COMM_WORLD, &request), "MPI_Iallgather");
    WaitOrAbort(&request, deadline, "gathering the task results");
    size_t total = 0;
    for (int r = 0; r < size_; ++r) {
      offsets[r] = static_cast<int>(total);
      total += static_cast<size_t>(lengths[r]);
    }
    if (total > static_cast<size_t>(std::numeric_limits<int>::max())) AbortJob("the task results exceed 2 GB");
    std::string all(total, '\0');
    Check(MPI_Iallgatherv(bytes.data(), length, MPI_BYTE, all.data(), lengths.data(), offsets.data(), MPI_BYTE,
                          MPI_COMM_WORLD, &request),
          "MPI_Iallgatherv");
    WaitOrAbort(&request, deadline, "gathering the task results");

    std::vector<std::string> gathered(n);
    std::vector<char> have(n, 0);
    std::string first_error;
    int first_error_task = n;
    WireReader in(all, "the gathered task results");
    for (int r = 0; r < size_; ++r) {
      for (int i = r; i < n; i += size_) {
        const uint32_t index = in.U32();
        const bool ok = in.U8() != 0;
        std::string text = in.String();
        if (index >= static_cast<uint32_t>(n) || have[index]) AbortJob("MPI rank " + std::to_string(r) + " returned task " + std::to_string(index));
        have[index] = 1;
        if (ok) {
          gathered[index] = std::move(text);
        } else if (static_cast<int>(index) < first_error_task) {
          first_error_task = static_cast<int>(index);
          first_error = std::move(text);
        }
      }
    }
    if (!first_error.empty()) throw std::runtime_error(first_error);  // the same on every rank
    return gathered;
  }

 private:
  const int size_;
  const int threads_;
  const double timeout_s_;
};

}  // namespace

int RunDistributed(const MpiRunOptions& options, const std::function<int(const Executor&)>& lead,
                   const std::function<std::unique_ptr<TrialSource>()>& source) {
  const Session session(options.timeout_s);
  const double timeout_s = session.timeout_s;
  std::exception_ptr error = session.error;
  // The other ranks exit 0 but for their own fatal errors: rank 0's status is the job's (a
  // rank that exits non-zero first makes mpirun end the others, rank 0 before it has said why).
  if (error) {  // every rank reads the same variable; rank 0 says it
    session.Finalize();
    if (g_rank == 0) std::rethrow_exception(error);
    return 0;
  }

  if (g_rank != 0) {
    ServeTrials(source, options.threads, timeout_s);
    session.Finalize();
    return 0;
  }

  SayWhenTerminated("the conditions finished so far stay staged: run the same command again, with any number "
                    "of ranks, to resume");
  int status = 0;
  std::string fingerprint;
  try {
    fingerprint = source()->Fingerprint();
  } catch (...) {
    error = std::current_exception();
  }
  {
    LeadExecutor executor(session.size, options.threads, timeout_s, fingerprint);
    if (!error) {
      try {
        status = lead(executor);
      } catch (...) {
        error = std::current_exception();
      }
    }
    executor.Finish();
  }
  signal(SIGTERM, SIG_DFL);
  session.Finalize();
  if (error) std::rethrow_exception(error);
  return status;
}

int RunEverywhere(const MpiRunOptions& options, const std::function<std::string()>& fingerprint,
                  const std::function<int(const harness::TaskMap& tasks, bool lead)>& body) {
  const Session session(options.timeout_s);
  std::exception_ptr error = session.error;
  if (g_rank == 0) SayWhenTerminated("nothing was written");
  // Every rank's inputs against rank 0's (a hash of each fingerprint, gathered on rank 0).
  if (!error) {
    std::string mine;
    try {
      mine = ContentHash(fingerprint());
    } catch (...) {
      error = std::current_exception();
      mine = "unreadable";
    }
    mine.resize(32, ' ');
    std::string all(32 * static_cast<size_t>(session.size), ' ');
    MPI_Request request;
    Check(MPI_Igather(mine.data(), 32, MPI_CHAR, all.data(), 32, MPI_CHAR, 0, MPI_COMM_WORLD, &request), "MPI_Igather");
    WaitOrAbort(&request, Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                             std::chrono::duration<double>(session.timeout_s)),
                "comparing the ranks' inputs");
    int differs = 0;
    if (g_rank == 0) {
      for (int r = 1; r < session.size && !differs; ++r) differs = all.compare(32 * r, 32, mine) != 0 ? r : 0;
    }
    Check(MPI_Bcast(&differs, 1, MPI_INT, 0, MPI_COMM_WORLD), "MPI_Bcast");
    if (differs && !error) {
      error = std::make_exception_ptr(std::invalid_argument(
          "MPI rank " + std::to_string(differs) + " read other inputs than rank 0 (the robot, data files or the "
          "binary differ): every rank must see the same files and run the same build"));
    }
  }
  int status = 0;
  if (!error) {
    const RankTaskMap tasks(session.size, options.threads, session.timeout_s);
    try {
      status = body(tasks, g_rank == 0);
    } catch (const std::exception& e) {
      // The same inputs and the same gathered results give every rank the same error; rank 0
      // says it. An error of this rank alone (its own files) ends the job with its line.
      if (g_rank != 0 && dynamic_cast<const std::invalid_argument*>(&e) == nullptr &&
          dynamic_cast<const std::runtime_error*>(&e) == nullptr) {
        AbortJob(e.what());
      }
      error = std::current_exception();
    }
  }
  // The other ranks wait for rank 0 to have written (however long its figures take) before
  // MPI_Finalize, whose deadline is short.
  MPI_Request done;
  Check(MPI_Ibarrier(MPI_COMM_WORLD, &done), "MPI_Ibarrier");
  for (int finished = 0; !finished; std::this_thread::sleep_for(kWorkerIdle)) {
    Check(MPI_Test(&done, &finished, MPI_STATUS_IGNORE), "MPI_Test");
  }
  if (g_rank == 0) signal(SIGTERM, SIG_DFL);
  session.Finalize();
  if (g_rank != 0) return 0;
  if (error) std::rethrow_exception(error);
  return status;
}

}  // namespace kickbench::engine
