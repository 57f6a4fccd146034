#include "tools/singulate/worker_pool.h"

#include <fcntl.h>
#include <fmt/format.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <sstream>
#include <stdexcept>

#include "common/file_io.h"

namespace singulate::cli {

namespace fs = std::filesystem;
using nlohmann::ordered_json;
using Clock = std::chrono::steady_clock;

namespace {

volatile std::sig_atomic_t g_interrupted = 0;
extern "C" void onInterrupt(int) { g_interrupted = 1; }

}  // namespace

InterruptGuard::InterruptGuard() {
  g_interrupted = 0;
  struct sigaction sa {};
  sa.sa_handler = onInterrupt;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, &old_int_);
  sigaction(SIGTERM, &sa, &old_term_);
}

InterruptGuard::~InterruptGuard() {
  sigaction(SIGINT, &old_int_, nullptr);
  sigaction(SIGTERM, &old_term_, nullptr);
}

bool InterruptGuard::interrupted() { return g_interrupted != 0; }
void InterruptGuard::markInterrupted() { g_interrupted = 1; }

pid_t spawnWorker(const std::vector<std::string>& args, const fs::path& log_path) {
  // Everything the child needs is prepared before fork (no allocation after it).
  std::vector<char*> argv;
  for (const std::string& s : args) argv.push_back(const_cast<char*>(s.c_str()));
  argv.push_back(nullptr);
  const std::string log = log_path.string();
  const pid_t parent = ::getpid();

  // SIGINT and SIGTERM wait until the child has its default handlers back: one that came
  // between fork and exec would otherwise run the parent's handler in the child and be lost.
  sigset_t interrupts, before;
  sigemptyset(&interrupts);
  sigaddset(&interrupts, SIGINT);
  sigaddset(&interrupts, SIGTERM);
  ::sigprocmask(SIG_BLOCK, &interrupts, &before);
  const pid_t pid = ::fork();
  if (pid < 0) {
    ::sigprocmask(SIG_SETMASK, &before, nullptr);
    throw std::runtime_error(fmt::format("fork failed: {}", std::strerror(errno)));
  }
  if (pid == 0) {
    ::signal(SIGINT, SIG_DFL);
    ::signal(SIGTERM, SIG_DFL);
    ::sigprocmask(SIG_SETMASK, &before, nullptr);
    // Child: own process group (Ctrl-C goes to the parent only), die with the parent.
    ::setpgid(0, 0);
    ::prctl(PR_SET_PDEATHSIG, SIGKILL);
    if (::getppid() != parent) ::_exit(126);
    const int fd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    const int null_fd = ::open("/dev/null", O_RDONLY);
    if (fd < 0 || null_fd < 0) ::_exit(126);
    ::dup2(null_fd, STDIN_FILENO);
    ::dup2(fd, STDOUT_FILENO);
    ::dup2(fd, STDERR_FILENO);
    ::execv("/proc/self/exe", argv.data());
    ::_exit(127);
  }
  ::setpgid(pid, pid);  // also from the parent, so a kill right after fork finds the group
  ::sigprocmask(SIG_SETMASK, &before, nullptr);
  return pid;
}

double cpuSeconds(pid_t pid) {
  std::istringstream in(readFileOrEmpty(fmt::format("/proc/{}/stat", pid)));
  std::string text = in.str();
  const std::size_t paren = text.rfind(')');
  if (paren == std::string::npos) return -1.0;
  std::istringstream fields(text.substr(paren + 1));
  std::string field;
  double utime = 0, stime = 0;
  // Fields after "(comm)": state (3), ppid (4), ... utime (14), stime (15).
  for (int i = 3; i <= 15 && fields >> field; ++i) {
    if (i == 14) utime = std::stod(field);
    if (i == 15) stime = std::stod(field);
  }
  return (utime + stime) / static_cast<double>(::sysconf(_SC_CLK_TCK));
}

std::string failureFromLog(const fs::path& log) {
  std::istringstream in(readFileOrEmpty(log));
  std::string line, found;
  while (std::getline(in, line)) {
    for (const char* prefix : {"error: ", "simulation error: ", "internal error: "}) {
      if (line.rfind(prefix, 0) == 0) found = line;
    }
  }
  return found;
}

bool terminatedFromOutside(const Worker& w, int status) {
  if (w.timed_out || w.hung || !WIFSIGNALED(status)) return false;
  return WTERMSIG(status) == SIGTERM || WTERMSIG(status) == SIGINT;
}

metrics::EpisodeResultLine finishedLine(const Worker& w, int status, double time_limit_s) {
  metrics::EpisodeResultLine r;
  r.key = w.job.key;
  r.seed = w.job.seed;
  r.wall_s = std::chrono::duration<double>(Clock::now() - w.start).count();
  auto fail = [&](std::string reason) {
    r.failed = true;
    r.failure = std::move(reason);
    r.summary = nullptr;
  };
  const fs::path log = w.job.dir / "worker.log";
  if (w.timed_out) {
    fail(fmt::format("time limit {} s exceeded (CPU time of the episode)", time_limit_s));
  } else if (w.hung) {
    fail(fmt::format("hung: no end after {} s of wall-clock time (10x the CPU time limit)", 10 * time_limit_s));
  } else if (WIFSIGNALED(status)) {
    fail(fmt::format("exit signal {} ({})", WTERMSIG(status), strsignal(WTERMSIG(status))));
  } else if (WIFEXITED(status) && WEXITSTATUS(status) != 0) {
    const std::string reason = failureFromLog(log);
    fail(reason.empty() ? fmt::format("exit code {} (see {})", WEXITSTATUS(status), log.string())
                        : fmt::format("exit code {}: {}", WEXITSTATUS(status), reason));
  } else {
    const std::string text = readFileOrEmpty(w.job.dir / "summary.json");
    r.summary = ordered_json::parse(text, nullptr, /*allow_exceptions=*/false);
    if (text.empty() || r.summary.is_discarded() || !r.summary.is_object()) {
      fail("worker exited 0 without a valid summary.json");
    }
  }
  return r;
}

void killAll(std::vector<Worker>* running) {
  for (const Worker& w : *running) ::kill(-w.pid, SIGKILL);
  for (const Worker& w : *running) {
    int status = 0;
    ::waitpid(w.pid, &status, 0);
  }
  running->clear();
}

}  // namespace singulate::cli
