// Every user error of the `ecodrive` command line exits 2 (the README's promise), whether
// CLI11 or a config check finds it; --help exits 0.
#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <fstream>
#include <iterator>
#include <string>

namespace {

const std::string kBinary = std::string(ECODRIVE_BINARY_DIR) + "/bin/ecodrive";

/// A path in the test temp dir that no other test process uses: ctest runs these tests as
/// parallel processes sharing TempDir(), and a shared stderr file mixed their outputs.
std::string ProcessTempPath(const std::string& name) {
  return ::testing::TempDir() + "cli_exit_" + std::to_string(::getpid()) + "_" + name;
}

int ExitCode(const std::string& args) {
  const int status = std::system((kBinary + " " + args + " >/dev/null 2>&1").c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

/// The exit code of the shell command `command`, with its stderr in `*err`.
int ShellExitCode(const std::string& command, std::string* err) {
  const std::string file = ProcessTempPath("stderr.txt");
  const int status = std::system(("(" + command + ") >/dev/null 2>" + file).c_str());
  std::ifstream in(file);
  err->assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

/// The exit code of `ecodrive ARGS`, with its stderr in `*err`.
int ExitCode(const std::string& args, std::string* err) { return ShellExitCode(kBinary + " " + args, err); }

TEST(CliExitCode, CommandLineMistakesExitTwo) {
  EXPECT_EQ(ExitCode("config --no-such-option"), 2);            // CLI11: 109
  EXPECT_EQ(ExitCode("config /no/such/config.yaml"), 2);        // CLI11 ExistingFile: 105
  EXPECT_EQ(ExitCode("train --resume /no/such/run_dir"), 2);    // CLI11 ExistingDirectory: 105
  EXPECT_EQ(ExitCode("no-such-command"), 2);
  EXPECT_EQ(ExitCode(""), 2);  // a subcommand is required
}

TEST(CliExitCode, ConfigErrorsExitTwo) {
  EXPECT_EQ(ExitCode("config --set train.episodes=4294967296"), 2);
  EXPECT_EQ(ExitCode("config --set seed="), 2);
  EXPECT_EQ(ExitCode("config --set mpc.q1=.inf"), 2);
}

// D18: numeric flags are checked like config keys (finite, in range), naming the flag.
TEST(CliExitCode, NumericFlagsAreCheckedLikeConfigKeys) {
  const std::string out = ProcessTempPath("never_written.csv");
  for (const char* t : {"-1", "0", "inf", "nan", "1e999", "x"}) {
    std::string err;
    EXPECT_EQ(ExitCode(std::string("simulate --hdv-T ") + t + " --out " + out, &err), 2) << t;
    EXPECT_NE(err.find("--hdv-T"), std::string::npos) << t << ": " << err;
  }
  std::string err;
  EXPECT_EQ(ExitCode("evaluate --threads 0 --out " + out, &err), 2);
  EXPECT_NE(err.find("--threads"), std::string::npos) << err;
  EXPECT_EQ(ExitCode("calibrate --grid -5 --out " + out, &err), 2);
  EXPECT_NE(err.find("--grid"), std::string::npos) << err;
  EXPECT_EQ(ExitCode("calibrate --t-max inf --out " + out, &err), 2);
}

// D11: running out of memory names what was allocated and the keys that size it, exits 4,
// and shows no LibTorch stack trace. The address-space limit is the smallest (to 64 MiB) at
// which a tiny run trains; a 10⁷-transition replay buffer (~0.5 GiB more) cannot fit in it.
TEST(CliExitCode, OutOfMemoryNamesTheReplayBufferAndExitsFour) {
  const std::string dir = ProcessTempPath("oom_run");
  const std::string run = "train " + std::string(ECODRIVE_SOURCE_DIR) +
                          "/configs/quick_train.yaml --set train.episodes=1 --set train.validation.every_episodes=0 ";
  auto under_limit = [&](long mib, const std::string& sets, std::string* err) {
    std::system(("rm -rf " + dir).c_str());
    // A run starved of memory may also hang (seen at ~700 MiB): give up on it after 30 s.
    return ShellExitCode("ulimit -v " + std::to_string(mib * 1024) + "; timeout -s KILL 30 " + kBinary + " " + run +
                             sets + " --out " + dir,
                         err);
  };
  std::string err;
  long lo = 256, hi = 8192;  // MiB: lo fails, hi trains
  ASSERT_EQ(under_limit(hi, "", &err), 0) << err;
  while (hi - lo > 64) {
    const long mid = (lo + hi) / 2;
    (under_limit(mid, "", &err) == 0 ? hi : lo) = mid;
  }
  EXPECT_EQ(under_limit(hi, "--set td3.replay_capacity=10000000", &err), 4) << err;
  // Where it runs out depends on what the tiny run's peak was: the agent or its checkpoint.
  EXPECT_NE(err.find("ecodrive: error: out of memory while allocating "), std::string::npos) << err;
  EXPECT_NE(err.find("td3.replay_capacity = 10000000, ~0.48 GiB"), std::string::npos) << err;
  EXPECT_EQ(err.find("frame #"), std::string::npos) << err;  // no LibTorch stack trace
  std::system(("rm -rf " + dir).c_str());
}

TEST(CliExitCode, HelpAndAValidConfigExitZero) {
  EXPECT_EQ(ExitCode("--help"), 0);
  EXPECT_EQ(ExitCode("config --set train.episodes=2147483647"), 0);
}

}  // namespace
