#pragma once
// A sweep's jobs spread over MPI ranks (`mpirun -np N blastgran sweep ...`; needs <mpi.h>: the
// driver built with -DBLASTGRAN_MPI=ON). Rank 0 is the one writer: it owns the job list, hands
// each job's argument vector to a rank with a free worker slot (itself included), and reports
// every end through the same JobRunner interface as ProcessPool, so the tables are the
// single-process sweep's. The other ranks only start and watch worker processes (serve_jobs).
// The run folders are on a file system every rank sees (one machine, or a shared one).
//
// Messages (all small, so MPI_Send completes eagerly): job (rank 0 -> r: index, log path and
// argv, NUL-separated), done (r -> 0: index and exit code), stop (0 -> r: the signal to pass
// on), quit (0 -> r: no more jobs). A stop reaches each worker process once, whether the rank
// saw the signal itself (mpirun forwards SIGTERM and SIGINT to every rank) or heard of it.
#include <blastgran/core/error.hpp>
#include <blastgran/core/mpi.hpp>
#include <blastgran/core/process.hpp>
#include <blastgran/study/job_runner.hpp>

#include <fmt/core.h>
#include <signal.h>

#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <functional>
#include <string>
#include <string_view>
#include <thread>
#include <vector>

namespace blastgran::study {

namespace mpi_tag {
inline constexpr int job = 101, done = 102, stop = 103, quit = 104;
}

/// A job for a serving rank: its index, then the log path and the arguments, each NUL-ended.
inline std::vector<char> pack_job(std::int64_t index, const std::string& log,
                                  const std::vector<std::string>& argv) {
  std::vector<char> bytes(sizeof index);
  std::memcpy(bytes.data(), &index, sizeof index);
  const auto append = [&bytes](const std::string& s) {
    bytes.insert(bytes.end(), s.begin(), s.end());
    bytes.push_back('\0');
  };
  append(log);
  for (const auto& a : argv) append(a);
  return bytes;
}

struct PackedJob {
  std::int64_t index = -1;
  std::string log;
  std::vector<std::string> argv;
};

/// The inverse of pack_job; a malformed message (no index, no NUL-ended log) is an error.
inline PackedJob unpack_job(const std::vector<char>& bytes) {
  PackedJob job;
  require(bytes.size() > sizeof job.index && bytes.back() == '\0',
          "mpi sweep: a job message of {} bytes is malformed", bytes.size());
  std::memcpy(&job.index, bytes.data(), sizeof job.index);
  std::size_t start = sizeof job.index;
  bool first = true;
  for (std::size_t k = start; k < bytes.size(); ++k) {
    if (bytes[k] != '\0') continue;
    std::string item(bytes.data() + start, k - start);
    if (first)
      job.log = std::move(item);
    else
      job.argv.push_back(std::move(item));
    first = false;
    start = k + 1;
  }
  return job;
}

/// Where this process stands in MPI_COMM_WORLD.
struct MpiPlace {
  int rank = 0, size = 1;
};

inline MpiPlace mpi_place(MPI_Comm comm = MPI_COMM_WORLD) {
  MpiPlace p;
  MPI_Comm_rank(comm, &p.rank);
  MPI_Comm_size(comm, &p.size);
  return p;
}

/// This process's environment without the MPI launcher's variables (OMPI_*, PMIX_*, PMI_*): a
/// worker is a plain single process; with them it would try to join the MPI job as a rank.
inline std::vector<std::string> environment_without_mpi() {
  std::vector<std::string> kept;
  for (char** e = environ; *e; ++e) {
    const std::string_view entry(*e);
    if (entry.starts_with("OMPI_") || entry.starts_with("PMIX_") || entry.starts_with("PMI_")) continue;
    kept.emplace_back(entry);
  }
  return kept;
}

/// Started worker processes of one rank, each stopped at most once.
class LocalWorkers {
 public:
  struct Running {
    pid_t pid;
    std::int64_t index;
  };

  /// Starts `argv` with its output appended to `log`, after a line naming this rank. False if it
  /// could not be started.
  bool start(std::int64_t index, const std::vector<std::string>& argv, const std::string& log,
             const MpiPlace& at) {
    if (std::FILE* f = std::fopen(log.c_str(), "a")) {
      std::fprintf(f, "sweep: started by MPI rank %d of %d\n", at.rank, at.size);
      std::fclose(f);
    }
    const pid_t pid = spawn_program(argv, log, &environment_);
    if (pid < 0) return false;
    running_.push_back({pid, index});
    return true;
  }

  /// Passes `signal` on to every running worker, once per worker for the life of this object.
  void stop(int signal) {
    if (stopped_ != 0) return;
    for (const auto& r : running_) ::kill(r.pid, signal);
    stopped_ = signal;
  }
  int stopped() const { return stopped_; }

  /// The workers that ended since the last call: (index, exit code).
  std::vector<std::pair<std::int64_t, int>> reap() {
    std::vector<std::pair<std::int64_t, int>> ended;
    for (std::size_t k = 0; k < running_.size();) {
      if (const auto code = poll_program(running_[k].pid)) {
        ended.emplace_back(running_[k].index, *code);
        running_.erase(running_.begin() + std::ptrdiff_t(k));
      } else {
        ++k;
      }
    }
    return ended;
  }

  std::size_t count() const { return running_.size(); }

 private:
  std::vector<Running> running_;
  std::vector<std::string> environment_ = environment_without_mpi();
  int stopped_ = 0;
};

/// Rank 0's side: `workers` worker processes on every rank.
class MpiPool final : public JobRunner {
 public:
  using Command = ProcessPool::Command;
  using Log = ProcessPool::Log;

  MpiPool(int workers_per_rank, Command command, Log log, MPI_Comm comm = MPI_COMM_WORLD)
      : workers_(workers_per_rank), command_(std::move(command)), log_(std::move(log)), comm_(comm) {
    require(workers_ >= 1, "mpi sweep: {} workers per rank must be >= 1", workers_);
    place_ = mpi_place(comm_);
    require(place_.rank == 0, "mpi sweep: the job list is run from rank 0, not rank {}", place_.rank);
  }

  void run(const std::vector<SweepJob>& jobs, const std::function<void(const JobEnd&)>& finished,
           const std::function<int()>& stop_requested) override {
    std::vector<int> busy(std::size_t(place_.size), 0);  // running jobs per rank
    LocalWorkers local;
    std::size_t next = 0;
    int remote_running = 0, forwarded = 0;
    for (;;) {
      const int stop = stop_requested ? stop_requested() : 0;
      if (stop > 0 && forwarded == 0) {
        local.stop(stop);
        for (int r = 1; r < place_.size; ++r) MPI_Send(&stop, 1, MPI_INT, r, mpi_tag::stop, comm_);
        forwarded = stop;
      }
      bool any = false;
      // Fill the serving ranks first (round robin), then rank 0's own slots.
      while (stop == 0 && next < jobs.size()) {
        int target = -1;
        for (int k = 1; k <= place_.size && target < 0; ++k) {
          const int r = k % place_.size;
          if (busy[std::size_t(r)] < workers_) target = r;
        }
        if (target < 0) break;
        const auto argv = command_(jobs[next]);
        const auto log = log_(jobs[next]).string();
        if (target == 0) {
          if (local.start(std::int64_t(next), argv, log, place_))
            ++busy[0];
          else
            finished(JobEnd{next, -1});
        } else {
          const auto bytes = pack_job(std::int64_t(next), log, argv);
          MPI_Send(bytes.data(), int(bytes.size()), MPI_CHAR, target, mpi_tag::job, comm_);
          ++busy[std::size_t(target)];
          ++remote_running;
        }
        ++next;
        any = true;
      }
      for (const auto& [index, code] : local.reap()) {
        --busy[0];
        finished(JobEnd{std::size_t(index), code});
        any = true;
      }
      for (;;) {
        int flag = 0;
        MPI_Status status;
        MPI_Iprobe(MPI_ANY_SOURCE, mpi_tag::done, comm_, &flag, &status);
        if (!flag) break;
        std::int64_t message[2];
        MPI_Recv(message, 2, MPI_INT64_T, status.MPI_SOURCE, mpi_tag::done, comm_, MPI_STATUS_IGNORE);
        --busy[std::size_t(status.MPI_SOURCE)];
        --remote_running;
        finished(JobEnd{std::size_t(message[0]), int(message[1])});
        any = true;
      }
      if (local.count() == 0 && remote_running == 0 && (next == jobs.size() || stop > 0)) break;
      // Polling notices a stop at once; 20 Hz costs nothing next to a run.
      if (!any) std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
  }

 private:
  int workers_;
  Command command_;
  Log log_;
  MPI_Comm comm_;
  MpiPlace place_;
};

/// Held by rank 0 for the life of a sweep, from before its arguments are checked: its end (the
/// sweep done, or left on an error) tells every serving rank to quit, so none waits for ever.
class ServingRanks {
 public:
  explicit ServingRanks(MPI_Comm comm = MPI_COMM_WORLD) : comm_(comm), place_(mpi_place(comm)) {}
  ServingRanks(const ServingRanks&) = delete;
  ServingRanks& operator=(const ServingRanks&) = delete;
  ~ServingRanks() {
    for (int r = 1; r < place_.size; ++r) MPI_Send(nullptr, 0, MPI_CHAR, r, mpi_tag::quit, comm_);
  }

 private:
  MPI_Comm comm_;
  MpiPlace place_;
};

/// A serving rank (not 0): starts the jobs rank 0 sends on up to `workers` processes, reports
/// their ends, passes a stop on once, and returns when rank 0 says quit and its workers are done.
inline void serve_jobs(int workers, const std::function<int()>& stop_requested,
                       MPI_Comm comm = MPI_COMM_WORLD) {
  const MpiPlace place = mpi_place(comm);
  LocalWorkers local;
  bool quit = false;
  for (;;) {
    bool any = false;
    int flag = 0;
    MPI_Status status;
    MPI_Iprobe(0, MPI_ANY_TAG, comm, &flag, &status);
    if (flag) {
      any = true;
      int count = 0;
      MPI_Get_count(&status, MPI_CHAR, &count);
      if (status.MPI_TAG == mpi_tag::job) {
        std::vector<char> bytes(std::size_t(count > 0 ? count : 0));
        MPI_Recv(bytes.data(), count, MPI_CHAR, 0, mpi_tag::job, comm, MPI_STATUS_IGNORE);
        const PackedJob job = unpack_job(bytes);
        // A job sent before rank 0 heard of a stop is not started: it ends as interrupted.
        std::int64_t refused[2] = {job.index, local.stopped() ? 128 + local.stopped() : -1};
        if (local.stopped() || int(local.count()) >= workers ||
            !local.start(job.index, job.argv, job.log, place))
          MPI_Send(refused, 2, MPI_INT64_T, 0, mpi_tag::done, comm);
      } else if (status.MPI_TAG == mpi_tag::stop) {
        int signal = 0;
        MPI_Recv(&signal, 1, MPI_INT, 0, mpi_tag::stop, comm, MPI_STATUS_IGNORE);
        local.stop(signal);
      } else {
        MPI_Recv(nullptr, 0, MPI_CHAR, 0, status.MPI_TAG, comm, MPI_STATUS_IGNORE);
        quit = true;
        local.stop(SIGTERM);  // only running if rank 0 left early (an error): let them checkpoint
      }
    }
    if (const int stop = stop_requested ? stop_requested() : 0; stop > 0) local.stop(stop);
    for (const auto& [index, code] : local.reap()) {
      if (!quit) {
        const std::int64_t message[2] = {index, code};
        MPI_Send(message, 2, MPI_INT64_T, 0, mpi_tag::done, comm);
      }
      any = true;
    }
    if (quit && local.count() == 0) return;
    if (!any) std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
}

}  // namespace blastgran::study
