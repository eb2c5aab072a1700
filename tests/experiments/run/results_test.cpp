#include "experiments/run/results.hpp"

#include <gtest/gtest.h>

#include <sys/stat.h>

#include <algorithm>
#include <cmath>
#include <sstream>

#include "core/error.hpp"
#include "test_util.hpp"

namespace rlnav::exp {
namespace {

EpisodeRow sample_row(bool evaluated) {
  EpisodeRow r;
  r.episode = 7;
  r.steps = 42;
  r.ret = -1.25;
  r.success = true;
  r.collision = "none";
  r.illegal_actions = 3;
  r.filtered_actions = 2;
  r.path_length = 12.5;
  r.outcome = "goal";
  r.path_m = 3.125;
  r.time_s = 4.2;
  r.spl = 0.875;
  r.epsilon = 0.1;
  r.evaluated = evaluated;
  r.eval_success = true;
  r.eval_path_length = 11.0;
  r.eval_return = 9.5;
  r.eval_steps = 40;
  r.eval_collision = "none";
  r.eval_outcome = "goal";
  r.eval_path_m = 2.75;
  r.eval_time_s = 4.0;
  r.eval_spl = 0.9;
  r.eval_reference_m = 2.5;
  r.wall_time_s = 1.5;
  r.cpu_time_s = 1.25;
  return r;
}

}  // namespace

TEST(Results, EpisodeColumnsComeFromTheFieldTable) {
  const auto& c = episode_columns();
  ASSERT_EQ(c.size(), 26u);  // 25 fields of the row (evaluated is derived) and schema_version
  EXPECT_EQ(c.front(), "episode");
  EXPECT_EQ(c.back(), "schema_version");
  EXPECT_EQ(std::count(c.begin(), c.end(), "evaluated"), 0);
  const std::string h = csv_header();
  const std::string line = csv_row(EpisodeRow{});
  EXPECT_EQ(std::count(line.begin(), line.end(), ','), std::count(h.begin(), h.end(), ','));
  EXPECT_TRUE(is_timing_column("wall_time_s"));
  EXPECT_TRUE(is_timing_column("cpu_time_s"));
  EXPECT_FALSE(is_timing_column("return"));
  EXPECT_EQ(train_csv_header(), "episode,updates,critic_loss,actor_loss,mean_q,epsilon,noise_scale,schema_version\n");
  EXPECT_EQ(eval_csv_header(),
            "episode,test_episodes,success_rate,success_ci_low,success_ci_high,wall_rate,obstacle_rate,time_limit_rate,"
            "diverged_rate,spl,mean_path_m,mean_time_to_goal_s,schema_version\n");
}

TEST(Results, ARowWithoutAnEvaluationLeavesItsColumnsEmpty) {
  const std::string line = csv_row(sample_row(false));
  EXPECT_EQ(line, "7,42,-1.25,1,none,3,2,12.5,0.1,,,,,,goal,3.125,4.2,0.875,,,,,,1.5,1.25," +
                      std::to_string(kResultsSchema) + "\n");
  const nlohmann::json j = to_json(sample_row(false));
  EXPECT_TRUE(j.at("eval_return").is_null());
  EXPECT_EQ(j.at("steps"), 42);
  EXPECT_EQ(j.size(), episode_columns().size());  // JSON has the CSV's keys
}

TEST(Results, CsvAndCheckpointFormsRoundTrip) {
  const auto d = test::temp_dir();
  for (bool ev : {true, false}) {
    const EpisodeRow r = sample_row(ev);
    const std::string f = test::write(d / "e.csv", csv_header() + csv_row(r) + csv_row(r));
    const auto rows = read_episodes(f);
    ASSERT_EQ(rows.size(), 2u);
    EXPECT_EQ(csv_row(rows[1]), csv_row(r));
    EXPECT_EQ(rows[0].evaluated, ev);
    std::stringstream bin;
    put_row(bin, r);
    const EpisodeRow b = get_row(bin);
    EXPECT_EQ(b.wall_time_s, 0.0);  // timings live outside the checkpoint's deterministic state
    EpisodeRow t = b;
    t.wall_time_s = r.wall_time_s;
    t.cpu_time_s = r.cpu_time_s;
    EXPECT_EQ(csv_row(t), csv_row(r));
    EXPECT_EQ(b.evaluated, ev);
  }
}

TEST(Results, ReadingNamesTheFileLineAndColumn) {
  const auto d = test::temp_dir();
  std::string line = csv_row(sample_row(true));
  line.replace(line.find("-1.25"), 5, "x1.25");
  const std::string f = test::write(d / "bad.csv", csv_header() + line);
  try {
    read_episodes(f);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("line 2: column return"), std::string::npos) << e.what();
  }
  // Schema 1 had no schema_version column and is still read.
  std::string h1 = csv_header();
  h1 = h1.substr(0, h1.rfind(",schema_version")) + "\n";
  std::string l1 = csv_row(sample_row(true));
  l1 = l1.substr(0, l1.rfind(',')) + "\n";
  EXPECT_EQ(read_episodes(test::write(d / "v1.csv", h1 + l1)).at(0).episode, 7);
  EXPECT_THROW(read_episodes(test::write(d / "other.csv", "a,b\n1,2\n")), InputError);
  // A FIFO in its place is refused at once (reading it would block).
  ASSERT_EQ(::mkfifo((d / "fifo.csv").c_str(), 0644), 0);
  EXPECT_THROW(read_episodes((d / "fifo.csv").string()), InputError);
}

TEST(Results, TheEvalSummaryHasOneSchema) {
  EvalSummary s;
  s.episodes = 4;
  s.successes = 3;
  s.success_rate = 0.75;
  s.success_lo = 0.3;
  s.success_hi = 0.95;
  s.mean_path_m = NAN;
  const nlohmann::json j = to_json(s);
  for (const char* k : {"episodes", "successes", "success_rate", "success_ci95", "wall_rate", "obstacle_rate",
                        "time_limit_rate", "diverged_rate", "spl", "mean_path_m", "mean_time_to_goal_s", "mean_time_ratio", "steps"})
    EXPECT_TRUE(j.contains(k)) << k;
  EXPECT_EQ(j.size(), 13u);
  EXPECT_EQ(j.at("success_ci95"), nlohmann::json({0.3, 0.95}));
  EXPECT_TRUE(j.at("mean_path_m").is_null());
  const std::string row = csv_row(EvalRow{5, s});
  EXPECT_EQ(row.substr(0, 18), "5,4,0.75,0.3,0.95,");
}

TEST(Results, JsonInputIsBoundedInDepthAndNamesItsFile) {
  // 100,000 brackets would overflow the stack in nlohmann's recursive dump and comparisons.
  const std::string deep = "{\"version\":" + std::string(100000, '[') + std::string(100000, ']') + "}";
  try {
    parse_json_input(deep, "r.json", "a recording");
    FAIL() << "accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("r.json: not a recording (JSON nested deeper than 64"), std::string::npos) << e.what();
  }
  // Brackets inside strings do not count, escaped quotes do not end a string.
  const std::string in_string = "{\"a\":\"\\\"" + std::string(1000, '[') + "\"}";
  EXPECT_EQ(parse_json_input(in_string, "s.json", "x").at("a").get<std::string>().size(), 1001u);
  EXPECT_EQ(parse_json_input(std::string(64, '[') + std::string(64, ']'), "ok.json", "x").size(), 1u);
  EXPECT_THROW(parse_json_input(std::string(65, '[') + std::string(65, ']'), "k.json", "x"), InputError);
  EXPECT_THROW(parse_json_input("{", "cut.json", "x"), InputError);
}

}  // namespace rlnav::exp
