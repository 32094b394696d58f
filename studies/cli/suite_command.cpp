// vsopt suite: every task of a benchmark suite (docs/interface.md §1, §7), each in its own
// `vsopt optimise` process (docs/development.md: Ipopt's MUMPS is not thread-safe, and a crash
// stays in its task), J at a time. A task whose result file exists is done, so a rerun on the same
// folder runs only what is missing; --shard I/N runs every N-th task for job arrays. SIGTERM or
// SIGINT (scancel, a Slurm time limit or pre-emption, kill, Ctrl-C) stops it: no new task starts,
// the running ones get SIGTERM, and the suite ends once they have, so that no task outlives it
// and writes its run later (Slurm's proctrack/linuxproc, or a plain kill of the suite, would miss
// a task started in the meantime).
#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <spawn.h>
#include <sys/file.h>
#include <sys/signalfd.h>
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

// Starts `exe optimise ...` with stdout to the task's log file, stderr to `stderr_fd` (the write
// end of a pipe the suite reads: TaskOutput), the signal mask and the task's lock as fd
// kTaskLockFd.
pid_t Spawn(const fs::path& exe, const studies::SuiteTask& task, const fs::path& out,
            const sigset_t& mask, int lock_fd, int stderr_fd) {
  std::vector<std::string> argv_text{exe.string()};
  for (std::string& a : task.OptimiseArguments(task.ResultFile(out))) argv_text.push_back(a);
  std::vector<char*> argv;
  for (std::string& a : argv_text) argv.push_back(a.data());
  argv.push_back(nullptr);

  const fs::path stdout_log = task.StdoutLog(out);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, STDIN_FILENO, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, stdout_log.c_str(),
                                   O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&actions, stderr_fd, STDERR_FILENO);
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

// A running task's stderr: read from a pipe as it comes, kept in memory (its last kMaxKept bytes)
// and copied into its log file <out>/.logs/<run_id>.stderr. So the reason of a failure survives
// a log that cannot be written (a full disk): the suite prints it from memory, says why the log
// is missing, and removes the log rather than leave it empty or torn.
class TaskOutput {
 public:
  static constexpr std::size_t kMaxKept = 256 * 1024;

  // The pipe (its write end for the task's stderr: write_end()) and the log file.
  explicit TaskOutput(const fs::path& log) : log_(log) {
    int fds[2];
    if (::pipe2(fds, O_CLOEXEC | O_NONBLOCK) != 0) {
      throw std::system_error(errno, std::generic_category(), "suite: pipe");
    }
    read_end_ = fds[0];
    write_end_ = fds[1];
    log_fd_ = ::open(log_.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
    if (log_fd_ < 0) log_error_ = errno;
  }
  TaskOutput(const TaskOutput&) = delete;
  TaskOutput& operator=(const TaskOutput&) = delete;
  ~TaskOutput() {
    for (const int fd : {read_end_, write_end_, log_fd_}) {
      if (fd >= 0) ::close(fd);
    }
  }

  int read_end() const { return read_end_; }
  int write_end() const { return write_end_; }
  // Once the task has its copy.
  void CloseWriteEnd() {
    ::close(write_end_);
    write_end_ = -1;
  }

  // Reads what is there (non-blocking); false at the end of the output (every writer gone).
  bool Read() {
    char buffer[65536];
    while (read_end_ >= 0) {
      const ssize_t n = ::read(read_end_, buffer, sizeof buffer);
      if (n > 0) {
        Keep(std::string_view(buffer, static_cast<std::size_t>(n)));
        continue;
      }
      if (n < 0 && errno == EINTR) continue;
      if (n < 0 && (errno == EAGAIN || errno == EWOULDBLOCK)) return true;
      ::close(read_end_);  // the end, or an error: nothing more to read either way
      read_end_ = -1;
    }
    return false;
  }

  // After the task has ended: what is left in the pipe, then the log closed. Does not wait for
  // a process the task left behind that still holds the pipe.
  void Finish() {
    Read();
    if (read_end_ >= 0) {
      ::close(read_end_);
      read_end_ = -1;
    }
    if (log_fd_ >= 0) {
      if (::close(log_fd_) != 0 && log_error_ == 0) log_error_ = errno;
      log_fd_ = -1;
    }
  }

  const std::string& text() const { return text_; }
  bool truncated() const { return truncated_; }
  const fs::path& log() const { return log_; }
  int log_error() const { return log_error_; }  // errno of the log's first failed write, or 0

 private:
  void Keep(std::string_view bytes) {
    text_.append(bytes);
    if (text_.size() > kMaxKept) {
      text_.erase(0, text_.size() - kMaxKept);
      truncated_ = true;
    }
    if (log_fd_ < 0 || log_error_ != 0) return;
    while (!bytes.empty()) {
      const ssize_t n = ::write(log_fd_, bytes.data(), bytes.size());
      if (n < 0 && errno == EINTR) continue;
      if (n < 0) {
        log_error_ = errno;
        return;
      }
      bytes.remove_prefix(static_cast<std::size_t>(n));
    }
  }

  fs::path log_;
  int read_end_ = -1, write_end_ = -1, log_fd_ = -1;
  int log_error_ = 0;
  std::string text_;
  bool truncated_ = false;
};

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
  std::shared_ptr<TaskOutput> output;  // its stderr (null when it did not run)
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
    std::shared_ptr<TaskOutput> output;
  };
  const BlockedSignals signals;
  // The signals, and the tasks' stderr pipes, in one poll.
  const int signal_fd = ::signalfd(-1, &signals.set(), SFD_CLOEXEC);
  if (signal_fd < 0) throw std::system_error(errno, std::generic_category(), "suite: signalfd");
  struct CloseOnExit {
    int fd;
    ~CloseOnExit() { ::close(fd); }
  } close_signal_fd{signal_fd};
  // A task whose suite is gone (killed alone) gets EPIPE for its stderr, not SIGPIPE: it runs on
  // and writes its result (a task inherits this SIG_IGN; its own failure message is then lost).
  struct sigaction ignore_pipe {
  }, previous_pipe{};
  ignore_pipe.sa_handler = SIG_IGN;
  sigemptyset(&ignore_pipe.sa_mask);
  sigaction(SIGPIPE, &ignore_pipe, &previous_pipe);
  struct RestorePipe {
    struct sigaction previous;
    ~RestorePipe() { sigaction(SIGPIPE, &previous, nullptr); }
  } restore_pipe{previous_pipe};
  int stop_signal = 0;  // SIGTERM or SIGINT once one has come
  std::map<pid_t, Running> running;
  std::size_t next = 0;
  while (next < tasks.size() || !running.empty()) {
    while (stop_signal == 0 && running.size() < static_cast<std::size_t>(jobs) &&
           next < tasks.size()) {
      const studies::SuiteTask& task = tasks[next++];
      FinishedTask skipped{task, 0, 0.0, 0, "", false, nullptr};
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
      std::shared_ptr<TaskOutput> output;
      try {
        output = std::make_shared<TaskOutput>(task.StderrLog(out));
        pid = Spawn(exe, task, out, signals.previous(), lock, output->write_end());
      } catch (...) {
        ::close(lock);
        throw;
      }
      output->CloseWriteEnd();
      RecordLockHolder(lock, pid);
      ::close(lock);  // the task's process holds it now, until it ends
      running.emplace(pid, Running{task, start, std::move(output)});
    }
    if (running.empty()) break;  // stopped before the next task
    std::vector<pollfd> fds{{signal_fd, POLLIN, 0}};
    for (const auto& entry : running) {
      if (entry.second.output->read_end() >= 0) {
        fds.push_back({entry.second.output->read_end(), POLLIN, 0});
      }
    }
    if (::poll(fds.data(), fds.size(), -1) < 0) {
      if (errno == EINTR) continue;
      throw std::system_error(errno, std::generic_category(), "suite: poll");
    }
    for (auto& entry : running) entry.second.output->Read();
    if ((fds[0].revents & POLLIN) == 0) continue;
    signalfd_siginfo info{};
    if (::read(signal_fd, &info, sizeof info) != static_cast<ssize_t>(sizeof info)) continue;
    const int signal = static_cast<int>(info.ssi_signo);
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
      it->second.output->Finish();
      const FinishedTask done{
          std::move(it->second.task),  wait_status, seconds, stop_signal, "", false,
          std::move(it->second.output)};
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
    const fs::path stdout_log = f.task.StdoutLog(plan_.out);
    if (const auto run = ReadTaskRun(f.task.ResultFile(plan_.out))) {
      const optimisers::Summary& s = run->summary;
      const std::string status(optimisers::ToString(s.status));
      ++statuses_[status];
      const std::string outcome = s.status == optimisers::Termination::kRefused
                                      ? ": " + s.message
                                      : "  f_best " + FormatNumber(s.f_best) + "  evaluations " +
                                            std::to_string(s.n_evaluations);
      std::cerr << line << "  " << status << outcome << "  " << FormatNumber(f.seconds) << " s\n";
      std::error_code ignored;
      fs::remove(stdout_log, ignored);
      fs::remove(stderr_log, ignored);
      return;
    }
    // Not recorded: the logs stay, except the stdout log when empty and a log that could not be
    // written whole (its text is the suite's own line below).
    std::error_code error;
    if (fs::is_regular_file(stdout_log, error) && fs::file_size(stdout_log, error) == 0) {
      fs::remove(stdout_log, error);
    }
    const TaskOutput* output = f.output.get();
    std::string kept = " s; its output: " + stderr_log.string();
    if (output != nullptr && output->log_error() != 0) {
      fs::remove(stderr_log, error);
      kept = " s; its output could not be kept in " + stderr_log.string() + " (" +
             std::strerror(output->log_error()) + "), it was:";
    }
    if (f.stop_signal != 0 && WIFSIGNALED(f.wait_status) && WTERMSIG(f.wait_status) == SIGTERM) {
      ++stopped_;
      std::cerr << line << "  stopped after " << FormatNumber(f.seconds)
                << " s (no run recorded)\n";
      return;
    }
    ++failed_;
    const std::string why = ExitText(f.wait_status);
    std::cerr << line << "  FAILED (" << (why.empty() ? "no result file written" : why)
              << ") after " << FormatNumber(f.seconds) << kept << '\n';
    if (output == nullptr) return;
    if (output->truncated())
      std::cerr << "    | ... (its last " << output->text().size() << " bytes)\n";
    std::istringstream err(output->text());
    for (std::string text; std::getline(err, text);) std::cerr << "    | " << text << '\n';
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
