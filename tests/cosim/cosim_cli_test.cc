// `ecodrive cosim` user errors exit 2 and write nothing.
#include <gtest/gtest.h>

#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <string>

namespace {

const std::string kBinary = std::string(ECODRIVE_BINARY_DIR) + "/bin/ecodrive";
const std::string kConfig = std::string(ECODRIVE_SOURCE_DIR) + "/configs/sumo_cut_in.yaml";

int ExitCode(const std::string& args) {
  const int status = std::system((kBinary + " " + args + " >/dev/null 2>&1").c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

TEST(CosimCli, BadInputExitsTwoAndWritesNothing) {
  const std::string out = ::testing::TempDir() + "cosim_cli_never";
  std::filesystem::remove_all(out);
  EXPECT_EQ(ExitCode("cosim " + kConfig + " --set cosim.cav_penetration=1.5 --out " + out), 2);
  EXPECT_EQ(ExitCode("cosim " + kConfig + " --set cosim.scenario=nope --out " + out), 2);
  EXPECT_EQ(ExitCode("cosim " + kConfig + " --set cosim.controllers=[rl] --out " + out), 2);  // no policy
  EXPECT_EQ(ExitCode("cosim " + kConfig + " --policy nolabel=x.pt --out " + out), 2);
  EXPECT_FALSE(std::filesystem::exists(out));
}

TEST(CosimCli, RunsTheScriptedCutIn) {
  const std::string out = ::testing::TempDir() + "cosim_cli_run";
  std::filesystem::remove_all(out);
  ASSERT_EQ(ExitCode("cosim " + kConfig + " --set cosim.controllers=[rmpc] --out " + out), 0);
  for (const char* f : {"cases.csv", "events.csv", "cut_in_traces.csv", "traffic.csv", "summary.md", "timing.csv",
                        "config.yaml"})
    EXPECT_TRUE(std::filesystem::exists(out + "/" + f)) << f;
}

}  // namespace
