// vsopt suite: every task of a benchmark suite (docs/interface.md §1, §7), each in its own
// `vsopt optimise` process (docs/development.md: Ipopt's MUMPS is not thread-safe, and a crash
// stays in its task), J at a time. A task whose result file exists is done, so a rerun on the same
// folder runs only what is missing; --shard I/N runs every N-th task for job arrays. SIGTERM or
// SIGINT (scancel, a Slurm time limit or pre-emption, kill, Ctrl-C) stops it: no new task starts,
// the running ones get SIGTERM, and the suite ends once they have, so that no task outlives it
// and writes its run later (Slurm's proctrack/linuxproc, or a plain kill of the suite, would miss
// a task started in the meantime).
#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/file.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iostream>
#include <map>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <system_error>
#include <vector>

#include "model/input_error.hpp"
#include "model/toml_reader.hpp"
#include "optimisers/harness.hpp"
#include "optimisers/registry.hpp"
#include "results/hdf5.hpp"
#include "results/run_file.hpp"
#include "studies/cli/checks.hpp"
#include "studies/cli/commands.hpp"
#include "studies/cli/format.hpp"
#include "studies/cli/settings.hpp"
#include "studies/suite.hpp"

extern char** environ;

namespace vsopt::cli {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

struct SuiteArgs {
  std::string suite;
  std::string out;
  int jobs = 1;
  std::string shard = "1/1";
};

// --- Planning: what this run of the suite does, decided and checked before any task starts ---

struct SuitePlan {
  studies::Suite suite;
  studies::Shard shard;
  std::vector<studies::SuiteTask> tasks;    // of the shard
  std::vector<studies::SuiteTask> pending;  // those without a result file, as they will run
  fs::path out;                             // absolute
};

// The harness./stop. values exactly as `optimise --set` takes them (LoadSuite checked the
// optimisers' own), so that a bad one stops the suite before any task rather than failing each.
void CheckSharedSettings(const studies::Suite& suite) {
  for (std::size_t i = 0; i < suite.settings.size(); ++i) {
    const std::string& setting = suite.settings[i];
    const std::string prefix = setting.substr(0, setting.find('.'));
    if (prefix != "harness" && prefix != "stop") continue;
    auto optimiser = optimisers::MakeOptimiser(suite.optimisers.front());
    optimisers::HarnessOptions harness;
    try {
      ApplySetting(setting, Family(suite.optimisers.front()), *optimiser, harness);
    } catch (const std::exception& e) {
      throw InputError(suite.file.string(), model::IndexedKey("settings", i), e.what());
    }
  }
}

SuitePlan PlanSuite(const SuiteArgs& args) {
  SuitePlan plan;
  plan.suite = studies::LoadSuite(args.suite);
  CheckSharedSettings(plan.suite);
  plan.shard = studies::ParseShard(args.shard);
  if (args.jobs < 1) throw std::invalid_argument("suite: --jobs must be at least 1");
  plan.tasks = studies::TasksOfShard(plan.suite.tasks, plan.shard);
  plan.out = fs::absolute(args.out);
  RequireOutputFolder("--out", plan.out);
  // J processes share the cores: one thread each for finite-difference probes unless the suite
  // says otherwise (the results do not depend on the thread count).
  bool threads_given = false;
  for (const std::string& s : plan.suite.settings) {
    threads_given |= s.rfind("harness.threads=", 0) == 0;
  }
  for (studies::SuiteTask task : plan.tasks) {
    if (fs::exists(task.ResultFile(plan.out))) continue;
    if (args.jobs > 1 && !threads_given) task.settings.push_back("harness.threads=1");
    plan.pending.push_back(std::move(task));
  }
  return plan;
}

// --- Running: one `vsopt optimise` process per task, J at a time, stopped by SIGTERM/SIGINT ---

std::string ReadText(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

// The fd a task's process holds its lock on (TryLockTask).
constexpr int kTaskLockFd = 3;

// A task's lock: an flock on <out>/.logs/<run_id>.lock, taken before the task starts and handed
// to its process (as fd kTaskLockFd), so that it is held while the task runs, whether or not the
// suite that started it still lives. A second suite on the same folder, or a suite resumed after
// a kill of the suite alone, skips a task whose process still runs and never removes its
// temporaries (docs/command_line.md, "Two suites on one folder"). The fd (>= 10, close-on-exec)
// or -1 with `holder` set ("process 1234"): the lock file holds the pid of the task's process.
int TryLockTask(const fs::path& lock, std::string& holder) {
  const int opened = ::open(lock.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (opened < 0) {
    throw std::system_error(errno, std::generic_category(), "suite: cannot open " + lock.string());
  }
  // Never fd 3 itself: the dup2 onto kTaskLockFd at the spawn must make a new descriptor.
  const int fd = ::fcntl(opened, F_DUPFD_CLOEXEC, 10);
  ::close(opened);
  if (fd < 0) throw std::system_error(errno, std::generic_category(), "suite: fcntl");
  if (::flock(fd, LOCK_EX | LOCK_NB) == 0) return fd;
  const int error = errno;
  ::close(fd);
  if (error != EWOULDBLOCK) {
    throw std::system_error(error, std::generic_category(), "suite: cannot lock " + lock.string());
  }
  holder = ReadText(lock);
  while (!holder.empty() && (holder.back() == '\n' || holder.back() == ' ')) holder.pop_back();
  if (holder.empty()) holder = "another process";
  return -1;
}

// Records the task's process in its lock file, for the message of a suite that finds it held.
void RecordLockHolder(int fd, pid_t pid) {
  const std::string text = "process " + std::to_string(pid) + "\n";
  if (::ftruncate(fd, 0) == 0) {
    [[maybe_unused]] const ssize_t written = ::pwrite(fd, text.data(), text.size(), 0);
  }
}

// Starts `exe optimise ...` with stdout and stderr to the task's log files, the signal mask and
// the task's lock as fd kTaskLockFd.
pid_t Spawn(const fs::path& exe, const studies::SuiteTask& task, const fs::path& out,
            const sigset_t& mask, int lock_fd) {
  std::vector<std::string> argv_text{exe.string()};
  for (std::string& a : task.OptimiseArguments(task.ResultFile(out))) argv_text.push_back(a);
  std::vector<char*> argv;
  for (std::string& a : argv_text) argv.push_back(a.data());
  argv.push_back(nullptr);

  const fs::path stdout_log = task.StdoutLog(out);
  const fs::path stderr_log = task.StderrLog(out);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, STDIN_FILENO, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, stdout_log.c_str(),
                                   O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_addopen(&actions, STDERR_FILENO, stderr_log.c_str(),
                                   O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&actions, lock_fd, kTaskLockFd);
  // The suite blocks the signals it waits for (BlockedSignals); its tasks start without that.
  posix_spawnattr_t attributes;
  posix_spawnattr_init(&attributes);
  posix_spawnattr_setsigmask(&attributes, &mask);
  posix_spawnattr_setflags(&attributes, POSIX_SPAWN_SETSIGMASK);
  pid_t pid = 0;
  const int error = posix_spawn(&pid, exe.c_str(), &actions, &attributes, argv.data(), environ);
  posix_spawnattr_destroy(&attributes);
  posix_spawn_file_actions_destroy(&actions);
  if (error != 0) {
    throw std::system_error(error, std::generic_category(),
                            "suite: cannot start " + exe.string() + " with its output in " +
                                stdout_log.parent_path().string());
  }
  return pid;
}

// Blocks SIGCHLD and the stop signals, SIGTERM and SIGINT (unless the suite was started with
// one of them ignored), for the life of the object, so that the suite takes them one at a time
// with sigwaitinfo: no signal can fall between a check and a wait.
class BlockedSignals {
 public:
  BlockedSignals() {
    sigemptyset(&set_);
    sigaddset(&set_, SIGCHLD);
    for (const int s : {SIGTERM, SIGINT}) {
      struct sigaction action {};
      if (sigaction(s, nullptr, &action) == 0 && action.sa_handler != SIG_IGN) sigaddset(&set_, s);
    }
    // An inherited SIG_IGN would reap the tasks unseen.
    struct sigaction child {};
    child.sa_handler = SIG_DFL;
    sigemptyset(&child.sa_mask);
    sigaction(SIGCHLD, &child, &previous_child_);
    pthread_sigmask(SIG_BLOCK, &set_, &previous_);
  }
  ~BlockedSignals() {
    // A stop signal still pending (a second one, after the first) is dropped, not delivered.
    const timespec zero{};
    sigset_t stops = set_;
    sigdelset(&stops, SIGCHLD);
    while (sigtimedwait(&stops, nullptr, &zero) > 0) {
    }
    pthread_sigmask(SIG_SETMASK, &previous_, nullptr);
    sigaction(SIGCHLD, &previous_child_, nullptr);
  }
  BlockedSignals(const BlockedSignals&) = delete;
  BlockedSignals& operator=(const BlockedSignals&) = delete;
  const sigset_t& set() const { return set_; }
  const sigset_t& previous() const { return previous_; }  // the mask the tasks start with

 private:
  sigset_t set_{}, previous_{};
  struct sigaction previous_child_ {};
};

struct FinishedTask {
  studies::SuiteTask task;
  int wait_status = 0;  // of waitpid
  double seconds = 0.0;
  int stop_signal = 0;  // the signal the suite was stopping for when the task ended, else 0
  // Not run here: the process that runs it (held_by, "process 1234"), or done by another suite
  // since this one looked (done_elsewhere).
  std::string held_by;
  bool done_elsewhere = false;
};

// Runs the tasks `jobs` at a time, each writing into `out`, and calls `finished` as each ends.
// Returns 0, or the SIGTERM/SIGINT that stopped the run: no task starts after it, the running
// ones get SIGTERM and are waited for (and reported) before this returns.
int RunTasks(const std::vector<studies::SuiteTask>& tasks, const fs::path& out, int jobs,
             const std::string& suite_name,
             const std::function<void(const FinishedTask&)>& finished) {
  // The tasks' stdout and stderr while they run; a failed or stopped task's stay. The folder
  // stays too, even empty: the suites of an array's tasks share it, and one removing it as it
  // ends would pull it from under a task another is starting.
  fs::create_directories(studies::LogFolder(out));
  // The running binary itself, so that every task runs the same build as the suite.
  const fs::path exe = fs::read_symlink("/proc/self/exe");
  struct Running {
    studies::SuiteTask task;
    Clock::time_point start;
  };
  const BlockedSignals signals;
  int stop_signal = 0;  // SIGTERM or SIGINT once one has come
  std::map<pid_t, Running> running;
  std::size_t next = 0;
  while (next < tasks.size() || !running.empty()) {
    while (stop_signal == 0 && running.size() < static_cast<std::size_t>(jobs) &&
           next < tasks.size()) {
      const studies::SuiteTask& task = tasks[next++];
      FinishedTask skipped{task, 0, 0.0, 0, "", false};
      const int lock =
          TryLockTask(studies::LogFolder(out) / (task.run_id + ".lock"), skipped.held_by);
      if (lock < 0) {
        finished(skipped);
        continue;
      }
      if (fs::exists(task.ResultFile(out))) {
        ::close(lock);
        skipped.done_elsewhere = true;
        finished(skipped);
        continue;
      }
      // What a killed earlier run of this task may have left: no process runs the task now (the
      // lock is ours), so none of them is being written.
      results::hdf5::File::RemoveTemporaries(task.ResultFile(out));
      const Clock::time_point start = Clock::now();
      pid_t pid = 0;
      try {
        pid = Spawn(exe, task, out, signals.previous(), lock);
      } catch (...) {
        ::close(lock);
        throw;
      }
      RecordLockHolder(lock, pid);
      ::close(lock);  // the task's process holds it now, until it ends
      running.emplace(pid, Running{task, start});
    }
    if (running.empty()) break;  // stopped before the next task
    const int signal = sigwaitinfo(&signals.set(), nullptr);
    if (signal < 0) {
      if (errno == EINTR) continue;
      throw std::system_error(errno, std::generic_category(), "suite: sigwaitinfo");
    }
    if (signal != SIGCHLD) {
      if (stop_signal == 0) {
        stop_signal = signal;
        std::cerr << "suite " << suite_name << ": " << strsignal(signal) << ": stopping the "
                  << running.size() << " running task" << (running.size() == 1 ? "" : "s")
                  << ", starting no more\n";
        for (const auto& entry : running) ::kill(entry.first, SIGTERM);
      }
      continue;
    }
    // One SIGCHLD may stand for several tasks that ended.
    int wait_status = 0;
    pid_t pid = 0;
    while ((pid = ::waitpid(-1, &wait_status, WNOHANG)) > 0) {
      const auto it = running.find(pid);
      if (it == running.end()) continue;  // not one of ours
      const double seconds = std::chrono::duration<double>(Clock::now() - it->second.start).count();
      const FinishedTask done{
          std::move(it->second.task), wait_status, seconds, stop_signal, "", false};
      running.erase(it);
      finished(done);
    }
  }
  return stop_signal;
}

// --- Reading: what a finished task recorded ---

// The run in a task's result file; nullopt when there is none or it cannot be read. The run's
// status is data: a run that ended in failure (exit status 1) is recorded like any other.
std::optional<results::RunRecord> ReadTaskRun(const fs::path& result) {
  if (!fs::exists(result)) return std::nullopt;
  try {
    std::vector<results::RunRecord> runs = results::ReadRuns(result, false);
    if (runs.size() == 1) return std::move(runs.front());
  } catch (const std::exception&) {
  }
  return std::nullopt;
}

// Why a process ended, for people: "" when it exited 0.
std::string ExitText(int wait_status) {
  if (WIFEXITED(wait_status)) {
    const int code = WEXITSTATUS(wait_status);
    return code == 0 ? "" : "exit status " + std::to_string(code);
  }
  if (WIFSIGNALED(wait_status)) {
    const int signal = WTERMSIG(wait_status);
    return "killed by signal " + std::to_string(signal) + " (" + strsignal(signal) + ")";
  }
  return "ended abnormally";
}

// The line on stderr for each finished task, and the closing line with the counts.
class SuiteProgress {
 public:
  explicit SuiteProgress(const SuitePlan& plan) : plan_(plan) {
    for (const auto& task : plan.pending) id_width_ = std::max(id_width_, task.run_id.size());
  }

  // "[3/8] <run id>  converged  f_best 1.234  evaluations 40  0.52 s" for a recorded run (its
  // logs removed), "stopped" for a task the suite stopped, else FAILED and the task's stderr (its
  // logs kept).
  void Finished(const FinishedTask& f) {
    if (f.done_elsewhere) {
      ++done_elsewhere_;
      return;
    }
    if (!f.held_by.empty()) {
      ++busy_;
      std::cerr << "[-] " << f.task.run_id << std::string(id_width_ - f.task.run_id.size(), ' ')
                << "  skipped: running in " << f.held_by << " (another suite on "
                << plan_.out.string() << ")\n";
      return;
    }
    ++finished_;
    const std::string line = "[" + std::to_string(finished_) + "/" +
                             std::to_string(plan_.pending.size()) + "] " + f.task.run_id +
                             std::string(id_width_ - f.task.run_id.size(), ' ');
    const fs::path stderr_log = f.task.StderrLog(plan_.out);
    if (const auto run = ReadTaskRun(f.task.ResultFile(plan_.out))) {
      const optimisers::Summary& s = run->summary;
      const std::string status(optimisers::ToString(s.status));
      ++statuses_[status];
      const std::string outcome = s.status == optimisers::Termination::kRefused
                                      ? ": " + s.message
                                      : "  f_best " + FormatNumber(s.f_best) + "  evaluations " +
                                            std::to_string(s.n_evaluations);
      std::cerr << line << "  " << status << outcome << "  " << FormatNumber(f.seconds) << " s\n";
      fs::remove(f.task.StdoutLog(plan_.out));
      fs::remove(stderr_log);
    } else if (f.stop_signal != 0 && WIFSIGNALED(f.wait_status) &&
               WTERMSIG(f.wait_status) == SIGTERM) {
      ++stopped_;
      std::cerr << line << "  stopped after " << FormatNumber(f.seconds)
                << " s (no run recorded)\n";
    } else {
      ++failed_;
      const std::string why = ExitText(f.wait_status);
      std::cerr << line << "  FAILED (" << (why.empty() ? "no result file written" : why)
                << ") after " << FormatNumber(f.seconds)
                << " s; its output: " << stderr_log.string() << '\n';
      std::istringstream err(ReadText(stderr_log));
      for (std::string text; std::getline(err, text);) std::cerr << "    | " << text << '\n';
    }
  }

  // The closing line; returns the suite's exit status.
  int Close(double wall_s, int stop_signal) const {
    std::string counts;
    for (const auto& [status, n] : statuses_) {
      counts += (counts.empty() ? "" : ", ") + std::to_string(n) + " " + status;
    }
    std::cerr << "suite " << plan_.suite.name << ": " << finished_ - failed_ - stopped_ << " of "
              << plan_.pending.size() << " tasks recorded"
              << (counts.empty() ? "" : " (" + counts + ")") << ", " << failed_ << " failed, "
              << plan_.tasks.size() - plan_.pending.size() + done_elsewhere_
              << " skipped (already done)";
    if (busy_ > 0) std::cerr << ", " << busy_ << " skipped (running in another process)";
    std::cerr << ", " << FormatNumber(wall_s) << " s";
    if (stop_signal != 0) {
      std::cerr << "; stopped by " << strsignal(stop_signal) << " (" << stopped_ << " stopped, "
                << plan_.pending.size() - finished_ - busy_ - done_elsewhere_ << " not started)";
    }
    std::cerr << '\n';
    if (stop_signal != 0) return 128 + stop_signal;  // as a shell reports a process it signalled
    // A task another process runs is not recorded yet: run the suite again once it has ended.
    return failed_ > 0 || busy_ > 0 ? 1 : 0;
  }

 private:
  const SuitePlan& plan_;
  std::size_t id_width_ = 0;
  std::size_t finished_ = 0, failed_ = 0, stopped_ = 0, busy_ = 0, done_elsewhere_ = 0;
  std::map<std::string, int> statuses_;
};

int RunSuite(const SuiteArgs& args) {
  const SuitePlan plan = PlanSuite(args);
  const bool sharded = plan.shard.count > 1;
  std::cerr << "suite " << plan.suite.name << ": " << plan.tasks.size() << " tasks"
            << (sharded
                    ? " in shard " + args.shard + " of " + std::to_string(plan.suite.tasks.size())
                    : "")
            << ", " << plan.tasks.size() - plan.pending.size() << " already done, running "
            << plan.pending.size() << " with " << args.jobs << " job" << (args.jobs > 1 ? "s" : "")
            << " into " << plan.out.string() << '\n';
  const auto t0 = Clock::now();
  SuiteProgress progress(plan);
  const int stop_signal = RunTasks(plan.pending, plan.out, args.jobs, plan.suite.name,
                                   [&progress](const FinishedTask& f) { progress.Finished(f); });
  return progress.Close(std::chrono::duration<double>(Clock::now() - t0).count(), stop_signal);
}

}  // namespace

void AddSuite(CLI::App& app, int& status) {
  auto args = std::make_shared<SuiteArgs>();
  CLI::App* sub = app.add_subcommand(
      "suite",
      "Run a benchmark suite (docs/interface.md §7): every study x optimiser x seed task, each in\n"
      "its own `vsopt optimise` process writing DIR/<run_id>.h5. Rerunning on the same DIR runs\n"
      "only the tasks without a result file. Pairs an optimiser cannot take are recorded as\n"
      "refused. Exit status 1 when a task failed (crashed or wrote no result), 2 for a bad suite\n"
      "file, 128+N when signal N (SIGTERM, SIGINT) stopped it: its running tasks are stopped\n"
      "first.");
  sub->add_option("--suite", args->suite, "suite file (TOML), e.g. bench/suites/ci.toml")
      ->required();
  sub->add_option("--out", args->out, "folder of the result files (created)")->required();
  sub->add_option("--jobs,-j", args->jobs, "tasks run at once")
      ->check(CLI::Range(1, 4096))
      ->capture_default_str();
  sub->add_option("--shard", args->shard,
                  "I/N: only every N-th task of the sorted list, from the I-th (1-based), e.g. "
                  "$SLURM_ARRAY_TASK_ID/$SLURM_ARRAY_TASK_COUNT")
      ->capture_default_str();
  sub->callback([args, &status] { status = RunSuite(*args); });
}

}  // namespace vsopt::cli
