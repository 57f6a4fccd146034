#pragma once
// A real single-node Slurm cluster (Debian's slurm-wlm and munge) run by the calling
// process, for the `slurm` tests and benchmarks: munged, slurmctld and slurmd as its own
// child processes, with their configuration, key, state and logs in one folder. No
// cgroups (proctrack/linuxproc, task/none), free ports, the machine's CPUs as one node.
// The daemons get SIGKILL when the caller dies (PR_SET_PDEATHSIG), and stop() (or the
// destructor) cancels every job and stops them by process id.

#include <sys/types.h>

#include <filesystem>
#include <memory>
#include <string>
#include <vector>

namespace singulate::slurm {

/// A finished shell command.
struct ShellResult {
  int exit_code = -1;
  std::string output;  ///< stdout and stderr together
};

class LocalCluster {
 public:
  struct Options {
    int controller_port = 0;        ///< slurmctld's port; 0: a free one
    int node_port = 0;              ///< slurmd's port; 0: a free one
    std::string munged = "munged";  ///< executables, found on the PATH or in /usr/sbin
    std::string slurmctld = "slurmctld";
    std::string slurmd = "slurmd";
    double start_timeout_s = 60.0;  ///< until the node is idle
  };

  /// Starts the cluster in `dir` (created; must be short enough for a socket path).
  /// nullptr when it cannot start, with `why` saying which daemon failed and its log.
  static std::unique_ptr<LocalCluster> start(const std::filesystem::path& dir, const Options& options,
                                             std::string* why);
  ~LocalCluster();
  LocalCluster(const LocalCluster&) = delete;
  LocalCluster& operator=(const LocalCluster&) = delete;

  /// Cancels all jobs, waits for them to end, then stops the daemons (SIGTERM, then
  /// SIGKILL after 10 s). Idempotent.
  void stop();

  /// Runs a shell command against this cluster (SLURM_CONF set), stdout and stderr together.
  ShellResult run(const std::string& command) const;
  /// "SLURM_CONF=<conf>": a prefix for commands run through other helpers.
  std::string environment() const;
  /// The last lines of every daemon's log, for failure messages.
  std::string logs() const;

  const std::filesystem::path& dir() const { return dir_; }
  std::string nodeName() const { return node_; }

 private:
  LocalCluster() = default;
  std::filesystem::path dir_;
  std::filesystem::path conf_;
  std::string node_;
  std::vector<std::pair<std::string, pid_t>> daemons_;  ///< name, pid; started in this order
};

/// A short, fresh folder for a cluster (unix socket paths are limited to 107 bytes).
std::filesystem::path freshClusterDir();

}  // namespace singulate::slurm
