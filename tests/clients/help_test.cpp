// --help of canyon-ctl and canyon-record is complete: it exits 0 and names every command and
// option a user needs, with the exit codes.
#include <gtest/gtest.h>

#include "child_process.h"

namespace canyon {
namespace {

TEST(ClientHelp, CtlHelpNamesEveryCommandOptionAndExitCode) {
  const auto r = test::run(CANYON_CTL_EXE, {"--help"}, test::freshDirectory("help_ctl") + "/help");
  EXPECT_EQ(r.status, 0);
  for (const char* word : {"get-window", "set-window", "enable", "disable", "reset", "status", "--vehicle",
                           "--estimator", "--domain", "--timeout", "--json", "Exit status"})
    EXPECT_NE(r.out.find(word), std::string::npos) << word << "\n" << r.out;
}

TEST(ClientHelp, RecordHelpNamesEveryOptionAndExitCode) {
  const auto r = test::run(CANYON_RECORD_EXE, {"--help"}, test::freshDirectory("help_record") + "/help");
  EXPECT_EQ(r.status, 0);
  for (const char* word : {"--output", "--append", "--replace", "--sqlite", "--smoothed-window", "--diagnostics",
                           "--vehicle", "--epochs", "--count-by", "--duration", "--domain", "SIGTERM", "Exit status"})
    EXPECT_NE(r.out.find(word), std::string::npos) << word << "\n" << r.out;
}

TEST(ClientHelp, RecordWithoutOutputExitsTwo) {
  const auto r = test::run(CANYON_RECORD_EXE, {"--epochs", "3"}, test::freshDirectory("help_record_bad") + "/run");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("--output"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace canyon
