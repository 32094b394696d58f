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
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <system_error>
#include <vector>

#include "model/input_error.hpp"
#include "model/toml_reader.hpp"
#include "optimisers/harness.hpp"
#include "optimisers/registry.hpp"
#include "studies/cli/commands.hpp"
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

struct Running {
  studies::SuiteTask task;
  fs::path result, stdout_log, stderr_log;
  Clock::time_point start;
};

std::string ReadText(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

// Starts `exe optimise ...` with stdout and stderr to the task's log files and the signal mask.
pid_t Spawn(const fs::path& exe, const std::vector<std::string>& arguments, const Running& r,
            const sigset_t& mask) {
  std::vector<std::string> argv_text{exe.string()};
  argv_text.insert(argv_text.end(), arguments.begin(), arguments.end());
  std::vector<char*> argv;
  for (std::string& a : argv_text) argv.push_back(a.data());
  argv.push_back(nullptr);

  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, STDIN_FILENO, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, r.stdout_log.c_str(),
                                   O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_addopen(&actions, STDERR_FILENO, r.stderr_log.c_str(),
                                   O_WRONLY | O_CREAT | O_TRUNC, 0644);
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
                                r.stdout_log.parent_path().string());
  }
  return pid;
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

int RunSuite(const SuiteArgs& args) {
  const studies::Suite suite = studies::LoadSuite(args.suite);
  // The harness./stop. values exactly as `optimise --set` takes them (LoadSuite checked the
  // optimisers' own), so that a bad one stops the suite before any task rather than failing each.
  for (std::size_t i = 0; i < suite.settings.size(); ++i) {
    const std::string& setting = suite.settings[i];
    const std::string prefix = setting.substr(0, setting.find('.'));
    if (prefix != "harness" && prefix != "stop") continue;
    auto optimiser = optimisers::MakeOptimiser(suite.optimisers.front());
    optimisers::HarnessOptions harness;
    try {
      ApplySetting(setting, Family(suite.optimisers.front()), *optimiser, harness);
    } catch (const std::exception& e) {
      throw InputError(args.suite, model::IndexedKey("settings", i), e.what());
    }
  }
  const studies::Shard shard = studies::ParseShard(args.shard);
  if (args.jobs < 1) throw std::invalid_argument("suite: --jobs must be at least 1");
  const std::vector<studies::SuiteTask> tasks = studies::TasksOfShard(suite.tasks, shard);

  const fs::path out = fs::absolute(args.out);
  // The tasks' stdout and stderr while they run; a failed or stopped task's stay. The folder
  // stays too, even empty: the suites of an array's tasks share it, and one removing it as it
  // ends would pull it from under a task another is starting.
  const fs::path logs = out / ".logs";
  fs::create_directories(logs);
  // The running binary itself, so that every task runs the same build as the suite.
  const fs::path exe = fs::read_symlink("/proc/self/exe");

  std::vector<studies::SuiteTask> pending;
  for (const studies::SuiteTask& task : tasks) {
    if (!fs::exists(out / (task.run_id + ".h5"))) pending.push_back(task);
  }
  // J processes share the cores: one thread each for finite-difference probes unless the suite
  // says otherwise (the results do not depend on the thread count).
  bool threads_given = false;
  for (const std::string& s : suite.settings) threads_given |= s.rfind("harness.threads=", 0) == 0;

  std::size_t id_width = 0;
  for (const auto& task : pending) id_width = std::max(id_width, task.run_id.size());
  std::cerr << "suite " << suite.name << ": " << tasks.size() << " tasks"
            << (shard.count > 1
                    ? " in shard " + args.shard + " of " + std::to_string(suite.tasks.size())
                    : "")
            << ", " << tasks.size() - pending.size() << " already done, running " << pending.size()
            << " with " << args.jobs << " job" << (args.jobs > 1 ? "s" : "") << " into "
            << out.string() << '\n';

  const auto t0 = Clock::now();
  const BlockedSignals signals;
  int stop_signal = 0;  // SIGTERM or SIGINT once one has come
  std::map<pid_t, Running> running;
  std::size_t next = 0, finished = 0, refused = 0, failed = 0, stopped = 0;
  std::map<std::string, int> statuses;
  while (next < pending.size() || !running.empty()) {
    while (stop_signal == 0 && running.size() < static_cast<std::size_t>(args.jobs) &&
           next < pending.size()) {
      Running r;
      r.task = pending[next++];
      r.result = out / (r.task.run_id + ".h5");
      r.stdout_log = logs / (r.task.run_id + ".json");
      r.stderr_log = logs / (r.task.run_id + ".stderr");
      // A temporary left by a killed run of this task (results/hdf5.cpp: "<file>.tmp<pid>").
      const std::string stale = r.result.filename().string() + ".tmp";
      for (const auto& entry : fs::directory_iterator(out)) {
        if (entry.path().filename().string().rfind(stale, 0) == 0) fs::remove(entry.path());
      }
      if (args.jobs > 1 && !threads_given) r.task.settings.push_back("harness.threads=1");
      r.start = Clock::now();
      const pid_t pid = Spawn(exe, r.task.OptimiseArguments(r.result), r, signals.previous());
      running.emplace(pid, std::move(r));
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
        std::cerr << "suite " << suite.name << ": " << strsignal(signal) << ": stopping the "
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
      const Running r = std::move(it->second);
      running.erase(it);
      ++finished;
      const double seconds = std::chrono::duration<double>(Clock::now() - r.start).count();
      const std::string why = ExitText(wait_status);
      std::string line = "[" + std::to_string(finished) + "/" + std::to_string(pending.size()) +
                         "] " + r.task.run_id + std::string(id_width - r.task.run_id.size(), ' ');

      // A task is done when its result file exists: its status is data (a run that ended in
      // failure, exit status 1, is recorded like any other). Anything else is a failed task.
      nlohmann::json j;
      bool parsed = false;
      if (fs::exists(r.result)) {
        try {
          j = nlohmann::json::parse(ReadText(r.stdout_log));
          parsed = j.is_object();
        } catch (const nlohmann::json::exception&) {
        }
      }
      if (parsed) {
        const std::string status = j.value("status", "?");
        ++statuses[status];
        line += "  " + status;
        if (status == "refused") {
          ++refused;
          line += ": " + j.value("message", std::string());
        } else {
          const auto& f = j["f_best"];
          line += "  f_best " +
                  (f.is_number() ? FormatNumber(f.get<double>()) : std::string("nan")) +
                  "  evaluations " + std::to_string(j.value("n_evaluations", -1L));
        }
        line += "  " + FormatNumber(seconds) + " s";
        std::cerr << line << '\n';
        fs::remove(r.stdout_log);
        fs::remove(r.stderr_log);
      } else if (stop_signal != 0 && WIFSIGNALED(wait_status) && WTERMSIG(wait_status) == SIGTERM) {
        ++stopped;
        line += "  stopped after " + FormatNumber(seconds) + " s (no run recorded)";
        std::cerr << line << '\n';
      } else {
        ++failed;
        line += "  FAILED (" + (why.empty() ? std::string("no result file written") : why) +
                ") after " + FormatNumber(seconds) + " s; its output: " + r.stderr_log.string();
        std::cerr << line << '\n';
        std::istringstream err(ReadText(r.stderr_log));
        for (std::string text; std::getline(err, text);) std::cerr << "    | " << text << '\n';
      }
    }
  }

  const double wall = std::chrono::duration<double>(Clock::now() - t0).count();
  std::string counts;
  for (const auto& [status, n] : statuses) {
    counts += (counts.empty() ? "" : ", ") + std::to_string(n) + " " + status;
  }
  std::cerr << "suite " << suite.name << ": " << finished - failed - stopped << " of "
            << pending.size() << " tasks recorded" << (counts.empty() ? "" : " (" + counts + ")")
            << ", " << failed << " failed, " << tasks.size() - pending.size()
            << " skipped (already done), " << FormatNumber(wall) << " s";
  if (stop_signal != 0) {
    std::cerr << "; stopped by " << strsignal(stop_signal) << " (" << stopped << " stopped, "
              << pending.size() - finished << " not started)";
  }
  std::cerr << '\n';
  if (stop_signal != 0) return 128 + stop_signal;  // as a shell reports a process it signalled
  return failed > 0 ? 1 : 0;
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
