#include "experiments/study/slurm.hpp"

#include <gtest/gtest.h>

#include "core/error.hpp"

namespace rlnav::exp {

// The batch script: an array over the tasks, the parallelism, the time-limit signal, every value
// quoted for the shell. (The backend itself runs on a real cluster in tests/slurm/test_slurm.sh.)
TEST(Slurm, TheBatchScriptRunsEachTaskThroughRunTask) {
  SlurmConfig c;
  c.time = "00:10:00";
  c.partition = "short";
  c.signal_s = 90;
  c.extra = {"--exclusive"};
  SweepOptions o;
  o.jobs = 3;
  const std::string s = sbatch_script("/tmp/my sweep", c, o, "/tmp/my sweep/slurm/submit_0.tasks", 7, "/tmp/rlnav-'x'");
  EXPECT_NE(s.find("#SBATCH --array=0-6%3\n"), std::string::npos) << s;
  EXPECT_NE(s.find("#SBATCH --time=00:10:00\n"), std::string::npos);
  EXPECT_NE(s.find("#SBATCH --partition=short\n"), std::string::npos);
  EXPECT_NE(s.find("#SBATCH --signal=B:USR1@90\n"), std::string::npos);
  EXPECT_NE(s.find("#SBATCH --exclusive\n"), std::string::npos);
  EXPECT_NE(s.find("exec '/tmp/rlnav-'\\''x'\\''' sweep run-task '/tmp/my sweep' --tasks '/tmp/my sweep/slurm/submit_0.tasks'"
                   " --index \"$SLURM_ARRAY_TASK_ID\""),
            std::string::npos)
      << s;
}

// A newline in --out split the `#SBATCH --output=` line and ran the rest as a command.
TEST(Slurm, ControlCharactersNeverReachTheScript) {
  SlurmConfig c;
  EXPECT_NO_THROW(check_script_values("/tmp/a b's sweep", c));
  try {
    check_script_values("/tmp/x\ntouch /tmp/pwned", c);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("--out"), std::string::npos) << e.what();
  }
  c.partition = "p\tx";
  EXPECT_THROW(check_script_values("/tmp/ok", c), InputError);
  c.partition.clear();
  c.extra = {"--constraint=a\r"};
  EXPECT_THROW(check_script_values("/tmp/ok", c), InputError);
}

TEST(Slurm, CaptureReturnsStdoutAndReportsFailures) {
  EXPECT_EQ(capture({"/bin/sh", "-c", "echo 123"}), "123\n");
  EXPECT_THROW(capture({"/bin/sh", "-c", "echo oops; exit 3"}), std::runtime_error);
  EXPECT_THROW(capture({"/nonexistent/sbatch"}), InputError);
}

}  // namespace rlnav::exp
