#include <gtest/gtest.h>

#include <algorithm>

#include "lib/experiment/controller_factory.h"

namespace ecodrive {
namespace {

TEST(ControllerFactory, BuildsIdmAndRejectsUnknownNames) {
  ExperimentConfig config;
  EXPECT_EQ(MakeController("idm", config)->Name(), "idm");
  const auto names = ControllerNames();
  EXPECT_NE(std::find(names.begin(), names.end(), "idm"), names.end());
  try {
    MakeController("no_such_controller", config);
    ADD_FAILURE() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("idm"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace ecodrive
