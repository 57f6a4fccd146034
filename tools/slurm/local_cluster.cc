#include "tools/slurm/local_cluster.h"

#include <arpa/inet.h>
#include <fcntl.h>
#include <fmt/format.h>
#include <netinet/in.h>
#include <pwd.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cstdlib>
#include <fstream>
#include <random>
#include <sstream>
#include <thread>

namespace singulate::slurm {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

/// `name` if it holds a '/', else its path on the PATH, /usr/sbin or /sbin; "" when absent.
std::string findExecutable(const std::string& name) {
  if (name.find('/') != std::string::npos) return ::access(name.c_str(), X_OK) == 0 ? name : "";
  std::string dirs = std::getenv("PATH") ? std::getenv("PATH") : "";
  dirs += ":/usr/sbin:/sbin";
  std::stringstream in(dirs);
  std::string dir;
  while (std::getline(in, dir, ':')) {
    const fs::path p = fs::path(dir) / name;
    if (!dir.empty() && ::access(p.c_str(), X_OK) == 0) return p.string();
  }
  return "";
}

/// A TCP port nobody listens on now (the kernel's choice for port 0).
int freePort() {
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  if (fd < 0) return 0;
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = htonl(INADDR_ANY);
  a.sin_port = 0;
  socklen_t length = sizeof(a);
  int port = 0;
  if (::bind(fd, reinterpret_cast<sockaddr*>(&a), sizeof(a)) == 0 &&
      ::getsockname(fd, reinterpret_cast<sockaddr*>(&a), &length) == 0)
    port = ntohs(a.sin_port);
  ::close(fd);
  return port;
}

/// Forks and execs argv[0] with stdout and stderr in `log`; the child gets SIGKILL when
/// this process dies, so no daemon outlives a crashed test.
pid_t spawn(const std::vector<std::string>& argv, const fs::path& log) {
  const pid_t parent = ::getpid();
  const pid_t pid = ::fork();
  if (pid != 0) return pid;
  ::prctl(PR_SET_PDEATHSIG, SIGKILL);
  if (::getppid() != parent) ::_exit(127);
  const int fd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0600);
  if (fd >= 0) {
    ::dup2(fd, STDOUT_FILENO);
    ::dup2(fd, STDERR_FILENO);
  }
  std::vector<char*> args;
  for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  ::execv(args[0], args.data());
  ::_exit(127);
}

/// Whether our child `pid` has exited (reaping it) or was reaped before.
bool exited(pid_t pid) {
  int status = 0;
  return ::waitpid(pid, &status, WNOHANG) != 0;
}

std::string tail(const fs::path& file, std::size_t lines) {
  std::ifstream in(file);
  std::vector<std::string> all;
  for (std::string line; std::getline(in, line);) all.push_back(line);
  std::string out;
  for (std::size_t i = all.size() > lines ? all.size() - lines : 0; i < all.size(); ++i) out += all[i] + "\n";
  return out;
}

std::string shortHostName() {
  char name[256] = {};
  ::gethostname(name, sizeof(name) - 1);
  std::string s = name;
  return s.substr(0, s.find('.'));
}

std::string userName() {
  const passwd* p = ::getpwuid(::getuid());
  return p ? p->pw_name : std::to_string(::getuid());
}

/// Half the machine's memory in MB, at most 16 GB: what the node offers to jobs.
long nodeMemoryMb() {
  std::ifstream in("/proc/meminfo");
  std::string key;
  long kb = 0;
  while (in >> key >> kb)
    if (key == "MemTotal:") break;
  return std::max(1000L, std::min(16000L, kb / 1024 / 2));
}

}  // namespace

fs::path freshClusterDir() {
  std::string pattern = "/tmp/slurm-test-XXXXXX";
  if (!::mkdtemp(pattern.data())) return {};
  return pattern;
}

std::unique_ptr<LocalCluster> LocalCluster::start(const fs::path& dir, const Options& options, std::string* why) {
  std::unique_ptr<LocalCluster> c(new LocalCluster());
  c->dir_ = dir;
  c->conf_ = dir / "slurm.conf";
  c->node_ = shortHostName();
  const auto fail = [&](const std::string& reason) -> std::unique_ptr<LocalCluster> {
    *why = reason + "\n" + c->logs();
    c->stop();
    return nullptr;
  };
  const std::string munged = findExecutable(options.munged);
  const std::string slurmctld = findExecutable(options.slurmctld);
  const std::string slurmd = findExecutable(options.slurmd);
  for (const auto& [name, path] :
       {std::pair{options.munged, munged}, {options.slurmctld, slurmctld}, {options.slurmd, slurmd}})
    if (path.empty())
      return fail(
          fmt::format("Slurm cannot start: {} not found (Debian: apt-get install slurm-wlm munge, "
                      "or bash tools/install_deps.sh)",
                      name));
  std::error_code ec;
  for (const char* sub : {"state", "spool", "log"}) fs::create_directories(dir / sub, ec);
  ::chmod(dir.c_str(), 0700);

  // munge: a fresh key only this user reads, a socket in the folder.
  const fs::path key = dir / "munge.key";
  {
    std::ofstream out(key, std::ios::binary);
    std::random_device rd;
    for (int i = 0; i < 1024; ++i) out.put(static_cast<char>(rd() & 0xff));
  }
  ::chmod(key.c_str(), 0400);
  const fs::path socket = dir / "munge.socket";
  c->daemons_.emplace_back(
      "munged", spawn({munged, "--foreground", "--force", "--key-file=" + key.string(), "--socket=" + socket.string(),
                       "--pid-file=" + (dir / "munged.pid").string(), "--seed-file=" + (dir / "munged.seed").string(),
                       "--log-file=" + (dir / "log/munged.log").string()},
                      dir / "log/munged.out"));
  const auto deadline = Clock::now() + std::chrono::duration<double>(options.start_timeout_s);
  while (!fs::exists(socket)) {
    if (exited(c->daemons_.back().second)) return fail("Slurm cannot start: munged exited");
    if (Clock::now() > deadline) return fail("Slurm cannot start: munged made no socket in time");
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }

  // slurm.conf: one node with this machine's CPUs, no cgroups, no accounting.
  const int controller_port = options.controller_port > 0 ? options.controller_port : freePort();
  int node_port = options.node_port > 0 ? options.node_port : freePort();
  while (node_port == controller_port) node_port = freePort();
  const unsigned cpus = std::max(1u, std::thread::hardware_concurrency());
  const std::string user = userName();
  {
    std::ofstream conf(c->conf_);
    conf << fmt::format(R"(ClusterName=singulate-test
SlurmctldHost={node}(127.0.0.1)
SlurmctldPort={cport}
SlurmdPort={nport}
SlurmUser={user}
SlurmdUser={user}
AuthType=auth/munge
AuthInfo=socket={socket}
CredType=cred/munge
StateSaveLocation={dir}/state
SlurmdSpoolDir={dir}/spool
SlurmctldPidFile={dir}/slurmctld.pid
SlurmdPidFile={dir}/slurmd.pid
SlurmctldLogFile={dir}/log/slurmctld.log
SlurmdLogFile={dir}/log/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
SchedulerType=sched/backfill
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU_Memory
DefMemPerCPU=500
ReturnToService=2
MpiDefault=none
SwitchType=switch/none
MailProg=/bin/true
SlurmctldTimeout=30
SlurmdTimeout=30
InactiveLimit=0
KillWait=10
MinJobAge=600
NodeName={node} NodeAddr=127.0.0.1 CPUs={cpus} RealMemory={mem} State=UNKNOWN
PartitionName=test Nodes={node} Default=YES MaxTime=INFINITE State=UP
)",
                        fmt::arg("node", c->node_), fmt::arg("cport", controller_port), fmt::arg("nport", node_port),
                        fmt::arg("user", user), fmt::arg("socket", socket.string()), fmt::arg("dir", dir.string()),
                        fmt::arg("cpus", cpus), fmt::arg("mem", nodeMemoryMb()));
  }
  c->daemons_.emplace_back("slurmctld",
                           spawn({slurmctld, "-D", "-i", "-f", c->conf_.string()}, dir / "log/slurmctld.out"));
  c->daemons_.emplace_back("slurmd",
                           spawn({slurmd, "-D", "-N", c->node_, "-f", c->conf_.string()}, dir / "log/slurmd.out"));

  // Up when the node is idle; a daemon that exits first failed (a port taken, a bad key).
  while (true) {
    for (const auto& [name, pid] : c->daemons_)
      if (exited(pid))
        return fail(fmt::format("Slurm cannot start: {} exited (controller port {}, node port {})", name,
                                controller_port, node_port));
    const ShellResult state = c->run(fmt::format("sinfo -h -N -n {} -o %T", c->node_));
    if (state.exit_code == 0 && state.output.rfind("idle", 0) == 0) break;
    if (Clock::now() > deadline)
      return fail(fmt::format("Slurm cannot start: node {} not idle after {} s (sinfo: {})", c->node_,
                              options.start_timeout_s, state.output));
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
  }
  return c;
}

LocalCluster::~LocalCluster() { stop(); }

void LocalCluster::stop() {
  if (daemons_.empty()) return;
  // Jobs first, while the daemons can still end them (slurmstepd outlives slurmd).
  bool controller_up = false;
  for (const auto& [name, pid] : daemons_) controller_up |= name == "slurmctld" && !exited(pid);
  if (controller_up) {
    run("scancel --user=" + userName());
    const auto deadline = Clock::now() + std::chrono::seconds(30);
    while (Clock::now() < deadline) {
      const ShellResult q = run("squeue -h -o %i");
      if (q.exit_code != 0 || q.output.empty()) break;
      std::this_thread::sleep_for(std::chrono::milliseconds(200));
    }
  }
  // Then the daemons, last started first.
  for (auto it = daemons_.rbegin(); it != daemons_.rend(); ++it) {
    const pid_t pid = it->second;
    if (exited(pid)) continue;
    ::kill(pid, SIGTERM);
    const auto deadline = Clock::now() + std::chrono::seconds(10);
    bool gone = false;
    while (!(gone = exited(pid)) && Clock::now() < deadline) std::this_thread::sleep_for(std::chrono::milliseconds(20));
    if (!gone) {
      ::kill(pid, SIGKILL);
      ::waitpid(pid, nullptr, 0);
    }
  }
  daemons_.clear();
}

ShellResult LocalCluster::run(const std::string& command) const {
  const std::string full = environment() + " " + command + " 2>&1";
  ShellResult r;
  FILE* pipe = ::popen(full.c_str(), "r");
  if (!pipe) return r;
  std::array<char, 4096> buffer{};
  while (::fgets(buffer.data(), buffer.size(), pipe)) r.output += buffer.data();
  const int status = ::pclose(pipe);
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

std::string LocalCluster::environment() const { return "SLURM_CONF=" + conf_.string(); }

std::string LocalCluster::logs() const {
  std::string out;
  for (const char* log : {"munged.out", "munged.log", "slurmctld.out", "slurmctld.log", "slurmd.out", "slurmd.log"}) {
    const fs::path p = dir_ / "log" / log;
    if (fs::exists(p)) out += fmt::format("--- {} ---\n{}", p.string(), tail(p, 15));
  }
  return out;
}

}  // namespace singulate::slurm
