// InterruptScope's signal rule, each case in a forked child: the first SIGINT only sets the flag; a
// repeat within a second is the same request (`timeout -s INT` sends it to the process and again
// to its process group); a second signal later than that ends the process (the default action).
#include "common/interrupt.h"

#include <gtest/gtest.h>

#include <chrono>
#include <csignal>
#include <thread>
#include <sys/wait.h>
#include <unistd.h>

namespace burrow {
namespace {

// runs `body` in a child holding an InterruptScope; the child exits 0 if the flag is set
// afterwards, 1 if not; returns waitpid's status
template <class Body>
int InChild(Body body) {
  pid_t pid = fork();
  if (pid == 0) {
    InterruptScope scope;
    body();
    _exit(scope.requested() && scope.signal_number() == SIGINT ? 0 : 1);
  }
  int status = 0;
  waitpid(pid, &status, 0);
  return status;
}

TEST(InterruptScope, OneSignalSetsTheFlag) {
  int st = InChild([] { kill(getpid(), SIGINT); });
  ASSERT_TRUE(WIFEXITED(st));
  EXPECT_EQ(WEXITSTATUS(st), 0);
}

TEST(InterruptScope, ARepeatWithinASecondIsTheSameRequest) {
  int st = InChild([] {
    kill(getpid(), SIGINT);
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    kill(getpid(), SIGINT);
  });
  ASSERT_TRUE(WIFEXITED(st)) << "the repeat ended the process";
  EXPECT_EQ(WEXITSTATUS(st), 0);
}

TEST(InterruptScope, ASecondSignalLaterEndsTheProcess) {
  int st = InChild([] {
    kill(getpid(), SIGINT);
    std::this_thread::sleep_for(std::chrono::milliseconds(1200));
    kill(getpid(), SIGINT);
  });
  ASSERT_TRUE(WIFSIGNALED(st)) << "the process carried on after the second request";
  EXPECT_EQ(WTERMSIG(st), SIGINT);
}

TEST(InterruptScope, NoSignalNoFlag) {
  int st = InChild([] {});
  ASSERT_TRUE(WIFEXITED(st));
  EXPECT_EQ(WEXITSTATUS(st), 1);
}

}  // namespace
}  // namespace burrow
