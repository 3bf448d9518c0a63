#include <gtest/gtest.h>

#include <fstream>
#include <string>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <thread>

#include "agdds/process/child_process.hpp"

namespace agdds::process {
namespace {

TEST(ChildProcess, ReportsExitCodeAndCapturesOutput) {
  const std::string log = ::testing::TempDir() + "/child.log";
  ChildProcess c({"/bin/sh", {"-c", "echo hello $AGDDS_X; exit 3"}, {{"AGDDS_X", "world"}}, log});
  auto code = c.wait(std::chrono::milliseconds(5000));
  ASSERT_TRUE(code);
  EXPECT_EQ(*code, 3);
  EXPECT_NE(c.log_tail().find("hello world"), std::string::npos);
}

TEST(ChildProcess, StopEscalatesToSigkillWhenSigtermIsIgnored) {
  ChildProcess c({"/bin/sh", {"-c", "trap '' TERM; sleep 30"}, {}, ::testing::TempDir() + "/ignore_term.log"});
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  const auto t0 = std::chrono::steady_clock::now();
  const int code = c.stop(std::chrono::milliseconds(300));
  EXPECT_EQ(code, 128 + SIGKILL);
  EXPECT_FALSE(c.running());
  EXPECT_LT(std::chrono::steady_clock::now() - t0, std::chrono::seconds(3));
}

TEST(ChildProcess, StopAlsoEndsTheChildsOwnChildren) {
  const std::string pidfile = ::testing::TempDir() + "/grandchild.pid";
  ChildProcess c({"/bin/sh", {"-c", "sleep 30 & echo $! > " + pidfile + "; wait"}, {}, ""});
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  FILE* f = std::fopen(pidfile.c_str(), "r");
  ASSERT_NE(f, nullptr);
  int grandchild = 0;
  ASSERT_EQ(std::fscanf(f, "%d", &grandchild), 1);
  std::fclose(f);
  EXPECT_EQ(::kill(grandchild, 0), 0) << "grandchild should be running before stop";
  c.stop(std::chrono::milliseconds(2000));
  // Gone: no such process, or a zombie waiting for its new parent - kill(pid, 0) still succeeds on
  // a zombie, process_running does not.
  bool gone = false;
  for (int i = 0; i < 100 && !gone; ++i) {
    gone = !process_running(grandchild);
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  EXPECT_TRUE(gone) << "the grandchild (a sleep) outlived stop()";
}

// A parent killed with SIGKILL runs no destructor: without die_with_parent its child (in a process
// group of its own) ran on as an orphan, as dds_bench's responder did after a test killed its run.
TEST(ChildProcess, DieWithParentEndsTheChildWhenTheParentIsKilled) {
  const std::string pidfile = ::testing::TempDir() + "/orphan.pid";
  std::remove(pidfile.c_str());
  const pid_t parent = fork();
  ASSERT_GE(parent, 0);
  if (parent == 0) {  // the parent to be killed: starts a long child, says its pid, waits
    ChildSpec spec{"/bin/sleep", {"30"}, {}, ""};
    spec.die_with_parent = true;
    ChildProcess c(spec);
    if (FILE* f = std::fopen(pidfile.c_str(), "w")) {
      std::fprintf(f, "%d\n", static_cast<int>(c.pid()));
      std::fclose(f);
    }
    for (;;) pause();
  }
  int child = 0;
  for (int i = 0; i < 250 && child == 0; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    if (FILE* f = std::fopen(pidfile.c_str(), "r")) {
      if (std::fscanf(f, "%d", &child) != 1) child = 0;
      std::fclose(f);
    }
  }
  ASSERT_GT(child, 0) << "the parent never started its child";
  EXPECT_TRUE(process_running(child)) << "the child should run while its parent lives";
  ::kill(parent, SIGKILL);
  ::waitpid(parent, nullptr, 0);
  bool gone = false;
  for (int i = 0; i < 250 && !gone; ++i) {
    gone = !process_running(child);
    if (!gone) std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  EXPECT_TRUE(gone) << "the child (a sleep) outlived its SIGKILLed parent";
  if (!gone) ::kill(child, SIGKILL);
}

TEST(ChildProcess, WrongPathIsAnErrorAtStart) {
  EXPECT_THROW(ChildProcess({"/nonexistent/binary", {}, {}, ""}), std::runtime_error);
}

}  // namespace
}  // namespace agdds::process
