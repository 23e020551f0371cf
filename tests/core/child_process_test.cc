// The one child-process starter (lib/core/child_process.h), checked through /bin/sh
// children whose effects (exit codes, files, environment, process group) are observed
// from outside.
#include "lib/core/child_process.h"

#include <gtest/gtest.h>
#include <signal.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace ecodrive {
namespace {

namespace fs = std::filesystem;

std::string ReadText(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// The tests' files, in one directory removed when the test program ends.
struct TempDirectory {
  fs::path path = fs::temp_directory_path() / ("ecodrive_child_" + std::to_string(::getpid()));
  ~TempDirectory() { fs::remove_all(path); }
};

fs::path TempFile(const std::string& name) {
  static TempDirectory dir;
  fs::create_directories(dir.path);
  return dir.path / name;
}

ChildCommand Shell(const std::string& script) {
  ChildCommand c;
  c.argv = {"sh", "-c", script};  // found through PATH
  return c;
}

TEST(ChildProcess, ReportsTheExitCodeAndTheSignal) {
  const int ok = RunChild(Shell("exit 0"));
  EXPECT_TRUE(ExitedCleanly(ok));
  const int three = RunChild(Shell("exit 3"));
  EXPECT_FALSE(ExitedCleanly(three));
  EXPECT_EQ(DescribeWaitStatus(three), "exit code 3");
  const int killed = RunChild(Shell("kill -9 $$"));
  EXPECT_FALSE(ExitedCleanly(killed));
  EXPECT_EQ(DescribeWaitStatus(killed), "killed by signal 9");
}

TEST(ChildProcess, PassesArgumentsWithoutAShell) {
  const fs::path out = TempFile("args.txt");
  ChildCommand c;
  c.argv = {"/bin/sh", "-c", "printf '%s|' \"$@\"", "sh", "a b", "'quoted'", "$HOME;"};
  c.output_file = out.string();
  ASSERT_TRUE(ExitedCleanly(RunChild(c)));
  EXPECT_EQ(ReadText(out), "a b|'quoted'|$HOME;|");  // each argument arrives as given
}

TEST(ChildProcess, SendsStdoutAndStderrToTheFileTruncatingOrAppending) {
  const fs::path out = TempFile("log.txt");
  ChildCommand c = Shell("echo out; echo err >&2");
  c.output_file = out.string();
  ASSERT_TRUE(ExitedCleanly(RunChild(c)));
  ASSERT_TRUE(ExitedCleanly(RunChild(c)));
  EXPECT_EQ(ReadText(out), "out\nerr\n");  // truncated before the second run
  c.append_output = true;
  ASSERT_TRUE(ExitedCleanly(RunChild(c)));
  EXPECT_EQ(ReadText(out), "out\nerr\nout\nerr\n");
}

TEST(ChildProcess, GivesTheChildTheEnvironmentAsked) {
  const fs::path out = TempFile("env.txt");
  ChildCommand c;
  c.argv = {"/bin/sh", "-c", "echo \"$ECODRIVE_CHILD_TEST|$HOME\""};
  c.environment = std::vector<std::string>{"ECODRIVE_CHILD_TEST=42"};  // nothing else: no HOME
  c.output_file = out.string();
  ASSERT_TRUE(ExitedCleanly(RunChild(c)));
  EXPECT_EQ(ReadText(out), "42|\n");
}

TEST(ChildProcess, OwnProcessGroupMakesTheChildItsLeader) {
  const fs::path out = TempFile("pgid.txt");
  ChildCommand c = Shell("cut -d ' ' -f 5 /proc/$$/stat");
  c.output_file = out.string();
  c.own_process_group = true;
  const pid_t pid = StartChild(c);
  ASSERT_TRUE(ExitedCleanly(WaitForChild(pid)));
  EXPECT_EQ(ReadText(out), std::to_string(pid) + "\n");

  c.own_process_group = false;  // inherits this process's group
  const pid_t same = StartChild(c);
  ASSERT_TRUE(ExitedCleanly(WaitForChild(same)));
  EXPECT_EQ(ReadText(out), std::to_string(::getpgrp()) + "\n");
}

TEST(ChildProcess, AProgramThatCannotStartIsAnErrorNamingIt) {
  ChildCommand c;
  c.argv = {"/nonexistent/ecodrive-tool", "x"};
  try {
    StartChild(c);
    FAIL() << "no error";
  } catch (const ChildStartError& e) {
    EXPECT_EQ(std::string(e.what()).rfind("/nonexistent/ecodrive-tool: cannot start (", 0), 0u) << e.what();
  }
  c.argv = {"ecodrive-no-such-program-in-path"};
  EXPECT_THROW(StartChild(c), ChildStartError);
  EXPECT_THROW(StartChild(ChildCommand{}), std::invalid_argument);
}

}  // namespace
}  // namespace ecodrive
