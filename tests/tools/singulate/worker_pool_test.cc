// Tests for tools/singulate/worker_pool: how a finished worker's episode is recorded.
#include "tools/singulate/worker_pool.h"

#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <fstream>

#include "support/batch_folder.h"

namespace singulate::cli {
namespace {

namespace fs = std::filesystem;

// The wait status of a child that exits with `code`, or is killed by `signal` when it is not 0.
int waitStatus(int code, int signal = 0) {
  const pid_t pid = ::fork();
  if (pid == 0) {
    if (signal != 0) ::raise(signal);
    ::_exit(code);
  }
  int status = 0;
  ::waitpid(pid, &status, 0);
  return status;
}

class WorkerPool : public ::testing::Test {
 protected:
  void SetUp() override {
    worker_.job.key = {"paper_b", "adaptive", 3};
    worker_.job.seed = 42;
    worker_.job.dir = testing::freshDir("worker_pool");
    worker_.start = std::chrono::steady_clock::now();
  }
  void TearDown() override { fs::remove_all(worker_.job.dir); }
  void write(const std::string& name, const std::string& text) { std::ofstream(worker_.job.dir / name) << text; }
  Worker worker_;
};

TEST_F(WorkerPool, AWorkerThatExitsWithASummaryIsDone) {
  write("summary.json", R"({"status": "complete"})");
  const metrics::EpisodeResultLine line = finishedLine(worker_, waitStatus(0), 60);
  EXPECT_FALSE(line.failed) << line.failure;
  EXPECT_EQ(line.key.episode, 3);
  EXPECT_EQ(line.seed, 42u);
  EXPECT_EQ(line.summary["status"], "complete");
}

TEST_F(WorkerPool, AFailedWorkerIsRecordedWithTheLastErrorItPrinted) {
  write("worker.log", "starting\nerror: first\nsimulation error: the box left the table\nbye\n");
  EXPECT_EQ(failureFromLog(worker_.job.dir / "worker.log"), "simulation error: the box left the table");
  const metrics::EpisodeResultLine line = finishedLine(worker_, waitStatus(3), 60);
  EXPECT_TRUE(line.failed);
  EXPECT_EQ(line.failure, "exit code 3: simulation error: the box left the table");

  write("summary.json", "{not json");
  EXPECT_EQ(finishedLine(worker_, waitStatus(0), 60).failure, "worker exited 0 without a valid summary.json");
  worker_.timed_out = true;
  EXPECT_NE(finishedLine(worker_, waitStatus(0, SIGKILL), 60).failure.find("time limit 60 s exceeded"),
            std::string::npos);
}

TEST_F(WorkerPool, OnlyATerminateOrInterruptTheBatchDidNotSendComesFromOutside) {
  EXPECT_TRUE(terminatedFromOutside(worker_, waitStatus(0, SIGTERM)));
  EXPECT_TRUE(terminatedFromOutside(worker_, waitStatus(0, SIGINT)));
  EXPECT_FALSE(terminatedFromOutside(worker_, waitStatus(0, SIGKILL)));
  EXPECT_FALSE(terminatedFromOutside(worker_, waitStatus(1)));
  worker_.hung = true;  // killed by the batch itself
  EXPECT_FALSE(terminatedFromOutside(worker_, waitStatus(0, SIGTERM)));
}

TEST_F(WorkerPool, ARunningProcessHasACpuTime) {
  EXPECT_GE(cpuSeconds(::getpid()), 0.0);
  EXPECT_EQ(cpuSeconds(-5), -1.0);
}

}  // namespace
}  // namespace singulate::cli
