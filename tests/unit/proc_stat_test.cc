// runtime/proc_stat.h: a process's own CPU and its waited-for children's,
// from /proc/PID/stat (the launcher's resources.txt).
#include "runtime/proc_stat.h"

#include <gtest/gtest.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <ctime>
#include <string>

namespace swarm::runtime {
namespace {

TEST(ProcStatTest, ParseTakesUtimeStimeCutimeCstimeAfterTheCommand) {
  // A command with spaces and parentheses in it; utime 250, stime 50,
  // cutime 100, cstime 20 ticks at 100 a second.
  const std::string line =
      "4242 (swarm (mon) x) S 1 4242 4242 0 -1 4194560 1200 3 0 0 250 50 100 20 20 0 9 0 123 456 789";
  const std::optional<ProcessCpu> cpu = ParseProcStat(line, 100);
  ASSERT_TRUE(cpu.has_value());
  EXPECT_DOUBLE_EQ(cpu->own_s, 3.0);
  EXPECT_DOUBLE_EQ(cpu->children_s, 1.2);
}

TEST(ProcStatTest, ParseRefusesCutLinesAndNonNumbers) {
  EXPECT_FALSE(ParseProcStat("", 100).has_value());
  EXPECT_FALSE(ParseProcStat("4242 (swarm) S 1 4242", 100).has_value());
  EXPECT_FALSE(ParseProcStat("4242 swarm S 1 4242 4242 0 -1 4194560 1200 3 0 0 250 50 100 20", 100).has_value());
  EXPECT_FALSE(ParseProcStat("4242 (swarm) S 1 4242 4242 0 -1 4194560 1200 3 0 0 25x 50 100 20", 100).has_value());
  EXPECT_FALSE(ParseProcStat("4242 (swarm) S 1 4242 4242 0 -1 4194560 1200 3 0 0 250 50 100 20", 0).has_value());
}

// GIVEN a child that spins 0.3 s of CPU itself and waits for a grandchild
// that spins 0.3 s
// WHEN it has exited and is read before it is reaped (as the launcher does)
// THEN its own time and its children's are told apart, and their sum is
// what wait4 then reports.
TEST(ProcStatTest, AZombieTellsItsOwnCpuFromItsChildrens) {
  // Spins until the process has used `s` of CPU (not of wall time: a busy
  // host would give it less).
  const auto spin = [](double s) {
    volatile unsigned long x = 0;
    for (;;) {
      timespec t{};
      clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
      if (t.tv_sec + 1e-9 * t.tv_nsec >= s) break;
      x = x + 1;
    }
  };
  const pid_t pid = fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    const pid_t grandchild = fork();
    if (grandchild == 0) {
      spin(0.3);
      _exit(0);
    }
    spin(0.3);
    int status = 0;
    waitpid(grandchild, &status, 0);
    _exit(0);
  }
  siginfo_t info{};
  ASSERT_EQ(waitid(P_PID, pid, &info, WEXITED | WNOWAIT), 0);
  const std::optional<ProcessCpu> cpu = ReadProcessCpu(pid);
  struct rusage ru {};
  int status = 0;
  ASSERT_EQ(wait4(pid, &status, 0, &ru), pid);
  ASSERT_TRUE(cpu.has_value());
  // /proc counts in clock ticks (10 ms), and fork, exit and the kernel's
  // share add a little.
  EXPECT_GT(cpu->own_s, 0.27);
  EXPECT_LT(cpu->own_s, 0.45);
  EXPECT_GT(cpu->children_s, 0.27);
  EXPECT_LT(cpu->children_s, 0.45);
  const double both = ru.ru_utime.tv_sec + ru.ru_stime.tv_sec + 1e-6 * (ru.ru_utime.tv_usec + ru.ru_stime.tv_usec);
  EXPECT_NEAR(cpu->own_s + cpu->children_s, both, 0.05);
}

}  // namespace
}  // namespace swarm::runtime
