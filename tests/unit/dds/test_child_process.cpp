#include <gtest/gtest.h>
#include <signal.h>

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
  ChildProcess c({"/bin/sh", {"-c", "trap '' TERM; sleep 30"}, {}, ""});
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  const int code = c.stop(std::chrono::milliseconds(300));
  EXPECT_EQ(code, 128 + SIGKILL);
  EXPECT_FALSE(c.running());
}

TEST(ChildProcess, WrongPathIsAnErrorAtStart) {
  EXPECT_THROW(ChildProcess({"/nonexistent/binary", {}, {}, ""}), std::runtime_error);
}

}  // namespace
}  // namespace agdds::process
