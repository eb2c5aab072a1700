// The rlnav binary end to end: exit codes and outputs (docs/cli.md#exit-status).
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cstdio>
#include <cstdlib>
#include <nlohmann/json.hpp>
#include <fcntl.h>
#include <signal.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <set>
#include <thread>

#include "core/fs.hpp"
#include "test_util.hpp"

namespace {

struct Result {
  int status;
  std::string out;
};

Result rlnav(const std::string& args) {
  const std::string cmd = std::string(RLNAV_BINARY_DIR) + "/bin/rlnav " + args + " 2>&1";
  FILE* p = popen(cmd.c_str(), "r");
  std::string out;
  std::array<char, 4096> buf;
  while (std::size_t n = fread(buf.data(), 1, buf.size(), p)) out.append(buf.data(), n);
  const int st = pclose(p);
  return {WIFEXITED(st) ? WEXITSTATUS(st) : -1, out};
}

const std::string src = RLNAV_SOURCE_DIR;

TEST(Cli, HelpForEveryCommand) {
  EXPECT_EQ(rlnav("--help").status, 0);
  const auto v = rlnav("--version");
  EXPECT_NE(v.out.find("rlnav 0.1.0 (git "), std::string::npos) << v.out;  // the revision it was built from
  for (const char* c : {"check", "plan", "run", "eval", "reproduce", "drive", "sense", "robot-info", "render", "plot"}) {
    const auto r = rlnav(std::string(c) + " --help");
    EXPECT_EQ(r.status, 0) << c;
    EXPECT_NE(r.out.find("Usage"), std::string::npos) << c;
  }
}

TEST(Cli, BadArgumentsExitTwo) {
  EXPECT_EQ(rlnav("").status, 2);
  EXPECT_EQ(rlnav("frobnicate").status, 2);
  EXPECT_EQ(rlnav("plan --map " + src + "/worlds/paper30.txt --start 2,2").status, 2);
  EXPECT_EQ(rlnav("plan --map " + src + "/worlds/paper30.txt --start a,2 --goal 26,2").status, 2);
  const auto r = rlnav("plan --map " + src + "/worlds/paper30.txt --start 13,5 --goal 26,2");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.out.find("not a free cell"), std::string::npos);
  EXPECT_EQ(rlnav("plan --map " + src + "/worlds/paper30.txt --start 99,2 --goal 26,2").status, 2);
  EXPECT_EQ(rlnav("run " + src + "/experiments/paper/grid_q_learning.yaml --set agent.alpha=x --quiet").status, 2);
  EXPECT_EQ(rlnav("run /nonexistent.yaml").status, 2);
  EXPECT_EQ(rlnav("check /nonexistent.txt").status, 2);
  EXPECT_EQ(rlnav("reproduce paper --seeds 0").status, 2);
}

TEST(Cli, DriveJson) {
  const auto r = rlnav("drive --world " + src + "/worlds/paper30.yaml --cmd 0.2,0 --seconds 2 --json");
  ASSERT_EQ(r.status, 0) << r.out;
  const auto j = nlohmann::json::parse(r.out);
  for (const char* k : {"x", "y", "yaw", "contact"}) EXPECT_TRUE(j.contains(k)) << k;
  EXPECT_NEAR(j["x"].get<double>(), 0.625 + 0.38, 0.02);  // 2 s at 0.2 m/s less the 0.09 s ramp
  EXPECT_TRUE(j["contact"].is_null());
  // Into the south wall: a wall contact.
  const auto w = rlnav("drive --world " + src + "/worlds/paper30.yaml --cmd 0,1.5708 --seconds 1 --json");
  ASSERT_EQ(w.status, 0);
  const double yaw = nlohmann::json::parse(w.out)["yaw"].get<double>();
  // The ramp loses 0.09 rad; the servos' integral term wins part of it back.
  EXPECT_NEAR(yaw, 1.5708 - 0.5 * 1.5708 * 1.5708 / 14.2, 0.1);
  EXPECT_EQ(rlnav("drive --world " + src + "/worlds/paper30.yaml --cmd 0.2 --seconds 1").status, 2);
  EXPECT_EQ(rlnav("drive --world " + src + "/worlds/paper30.yaml --cmd 0.2,x --seconds 1").status, 2);
  EXPECT_EQ(rlnav("drive --world " + src + "/worlds/paper30.yaml --cmd 0.2,0 --seconds -1").status, 2);
  // A denormal is a number (it drives as 0); a number beyond double's range is named as such.
  EXPECT_EQ(rlnav("drive --world " + src + "/worlds/paper30.yaml --cmd 1e-310,0 --seconds 0.1").status, 0);
  const auto big = rlnav("drive --world " + src + "/worlds/paper30.yaml --cmd 1e999,0 --seconds 1");
  EXPECT_EQ(big.status, 2);
  EXPECT_NE(big.out.find("'1e999' is out of range"), std::string::npos) << big.out;
  const auto d = rlnav::test::temp_dir();
  rlnav::test::write(d / "w.yaml", "map: " + src + "/worlds/paper30.txt\ncell_size: 0.25\nstart: {cell: [2, 2]}\n"
                                   "goal: {cell: [26, 2]}\n");
  const auto nr = rlnav("drive --world " + (d / "w.yaml").string() + " --cmd 0.2,0 --seconds 1");
  EXPECT_EQ(nr.status, 2);
  EXPECT_NE(nr.out.find("robot"), std::string::npos) << nr.out;
}

TEST(Cli, SenseJson) {
  const auto r = rlnav("sense --world " + src + "/worlds/paper30.yaml --noise off --json");
  ASSERT_EQ(r.status, 0) << r.out;
  const auto j = nlohmann::json::parse(r.out);
  for (const char* k : {"lidar", "ultrasonic", "imu", "encoders", "state"}) EXPECT_TRUE(j.contains(k)) << k;
  for (const char* k : {"angle_min", "angle_increment", "range_min", "range_max", "ranges", "origin"})
    EXPECT_TRUE(j["lidar"].contains(k)) << k;
  EXPECT_EQ(j["lidar"]["ranges"].size(), 360u);
  EXPECT_NEAR(j["lidar"]["origin"]["z"].get<double>(), 0.172, 1e-9);
  // Looking north from the start the room is 6.6 m deep: beyond 3.5 m, printed as null.
  EXPECT_TRUE(j["lidar"]["ranges"][90].is_null());
  EXPECT_NEAR(j["imu"]["linear_acceleration"][2].get<double>(), 9.80665, 1e-9);
  EXPECT_EQ(j["ultrasonic"].size(), 3u);
  EXPECT_EQ(j["state"]["names"].size(), j["state"]["values"].size());
  // Noise on: seeded, repeatable, and different from noise off.
  const auto a = rlnav("sense --world " + src + "/worlds/paper30.yaml --pose 2.0,1.0,0.5 --seed 3 --json");
  const auto b = rlnav("sense --world " + src + "/worlds/paper30.yaml --pose 2.0,1.0,0.5 --seed 3 --json");
  ASSERT_EQ(a.status, 0) << a.out;
  EXPECT_EQ(a.out, b.out);
  EXPECT_NEAR(nlohmann::json::parse(a.out)["pose"]["yaw"].get<double>(), 0.5, 1e-9);
  EXPECT_EQ(rlnav("sense --world " + src + "/worlds/paper30.yaml --pose 0.1,0.1,0 --json").status, 2);
  EXPECT_EQ(rlnav("sense --world " + src + "/worlds/paper30.yaml --pose 1,2 --json").status, 2);
  EXPECT_EQ(rlnav("sense --world " + src + "/worlds/paper30.yaml --noise maybe --json").status, 2);
}

TEST(Cli, CheckValidatesTheSensorsSection) {
  const auto d = rlnav::test::temp_dir();
  const std::string w = rlnav::test::write(d / "w.yaml", "map: " + src + "/worlds/paper30.txt\ncell_size: 0.25\n"
                                           "start: {cell: [2, 2]}\ngoal: {cell: [26, 2]}\nsensors: {lidar: {beams: -3}}\n");
  const auto r = rlnav("check " + w);
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.out.find("sensors.lidar.beams"), std::string::npos) << r.out;
  const auto ok = rlnav("check " + src + "/worlds/paper30.yaml");
  EXPECT_EQ(ok.status, 0);
  EXPECT_NE(ok.out.find("robot turtlebot3_burger"), std::string::npos) << ok.out;
  // What `sense` refuses, `check` refuses: a lidar frame the robot lacks, an IMU rate that does not
  // divide the physics rate (named with its file and line).
  const std::string base = "map: " + src + "/worlds/paper30.txt\ncell_size: 0.25\nstart: {cell: [2, 2]}\n"
                           "goal: {cell: [26, 2]}\nrobot: " + src + "/robots/turtlebot3_burger/turtlebot3_burger.urdf\n";
  const auto frame = rlnav("check " + rlnav::test::write(d / "f.yaml", base + "sensors: {lidar: {frame: no_such_link}}\n"));
  EXPECT_EQ(frame.status, 2);
  EXPECT_NE(frame.out.find("no link 'no_such_link'"), std::string::npos) << frame.out;
  const std::string imu = rlnav::test::write(d / "i.yaml", base + "sensors:\n  imu: {rate_hz: 70}\n");
  const auto rate = rlnav("check " + imu);
  EXPECT_EQ(rate.status, 2);
  EXPECT_NE(rate.out.find(imu + ":7: key 'sensors.imu.rate_hz': 70 Hz must divide the physics rate"), std::string::npos)
      << rate.out;
  EXPECT_EQ(rlnav("sense --world " + imu).status, 2);
}

TEST(Cli, DriveIntoAWall) {
  const auto r = rlnav("drive --world " + src + "/worlds/paper30.yaml --cmd -0.2,0 --seconds 4 --json");
  ASSERT_EQ(r.status, 0) << r.out;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["contact"], "wall");
  EXPECT_GT(j["x"].get<double>(), 0.25);  // the west wall's face at x = 0.25 m
}

// --seconds bounds the work, not only simulated time: 1000 s at a 10 kHz physics rate is refused at
// once (it used to run for 13 minutes), naming the limit.
TEST(Cli, DriveSecondsAreBoundedInPhysicsSteps) {
  const auto d = rlnav::test::temp_dir();
  const std::string w = rlnav::test::write(d / "fast.yaml", "map: " + src + "/worlds/paper30.txt\ncell_size: 0.25\n"
                                           "start: {cell: [2, 2]}\ngoal: {cell: [26, 2]}\nrobot: " + src +
                                           "/robots/turtlebot3_burger/turtlebot3_burger.urdf\nphysics: {rate_hz: 10000}\n");
  const auto t0 = std::chrono::steady_clock::now();
  const auto r = rlnav("drive --world " + w + " --cmd 0.1,0 --seconds 1000");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.out.find("10000000 physics steps at the world's 10000 Hz; the limit is 2000000"), std::string::npos) << r.out;
  EXPECT_EQ(rlnav("render --world " + w + " --cmd 0.1,0 --seconds 1000 --out " + (d / "x.mp4").string()).status, 2);
  EXPECT_EQ(rlnav("drive --world " + w + " --cmd 0.1,0 --seconds -1").status, 2);
  (void)t0;
}

TEST(Cli, CheckSummarisesAndRejects) {
  const auto r = rlnav("check " + src + "/worlds/paper30.yaml " + src + "/worlds/paper30.txt " + src +
                       "/experiments/paper/grid_improved_ddpg.yaml");
  EXPECT_EQ(r.status, 0) << r.out;
  EXPECT_NE(r.out.find("30x30"), std::string::npos);
  EXPECT_NE(r.out.find("start (2, 2)"), std::string::npos);
  const auto d = rlnav::test::temp_dir();
  rlnav::test::write(d / "bad.txt", "..\n...\n");
  const auto b = rlnav("check " + (d / "bad.txt").string());
  EXPECT_EQ(b.status, 2);
  EXPECT_NE(b.out.find("bad.txt:2"), std::string::npos) << b.out;
}

TEST(Cli, PlanJsonAndNoPath) {
  const auto r = rlnav("plan --map " + src + "/worlds/paper30.yaml --start 2,2 --goal 26,2 --json");
  ASSERT_EQ(r.status, 0) << r.out;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_NEAR(j["length_cells"].get<double>(), 47.6985, 1e-4);
  EXPECT_NEAR(j["length_m"].get<double>(), 47.6985 * 0.25, 1e-4);
  EXPECT_EQ(j["path"][0], nlohmann::json::array({2, 2}));
  const auto d = rlnav::test::temp_dir();
  rlnav::test::write(d / "split.txt", "..#..\n..#..\n");
  const auto n = rlnav("plan --map " + (d / "split.txt").string() + " --start 0,0 --goal 4,0");
  EXPECT_EQ(n.status, 3);
  EXPECT_NE(n.out.find("no path"), std::string::npos);
  // A YAML file that is a scalar is bad input (exit 2 naming it), not a yaml-cpp failure.
  const auto sc = rlnav("plan --map " + rlnav::test::write(d / "scalar.yaml", "hello\n") + " --start 0,0 --goal 1,0");
  EXPECT_EQ(sc.status, 2) << sc.out;
  EXPECT_NE(sc.out.find("scalar.yaml: expected a mapping"), std::string::npos) << sc.out;
}

TEST(Cli, PlanOnTheRosMap) {
  const std::string f = rlnav::test::testdata_dir() + "/turtlebot3/map/map.yaml";
  if (!std::filesystem::exists(f)) GTEST_SKIP() << "shared testdata absent";
  // Two free cells of the TurtleBot3 world, far apart.
  const auto r = rlnav("plan --map " + f + " --start 160,200 --goal 210,170 --json");
  ASSERT_EQ(r.status, 0) << r.out;
  EXPECT_NEAR(nlohmann::json::parse(r.out)["length_cells"].get<double>(), 62.426407, 1e-5);
}

TEST(Cli, RobotInfo) {
  const auto r = rlnav("robot-info " + src + "/robots/turtlebot3_burger/turtlebot3_burger.urdf --json");
  ASSERT_EQ(r.status, 0) << r.out;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_DOUBLE_EQ(j["wheel_radius"].get<double>(), 0.033);
  EXPECT_NEAR(j["wheel_separation"].get<double>(), 0.16, 1e-9);
  EXPECT_NEAR(j["mass"].get<double>(), 1.0, 0.01);
  EXPECT_TRUE(j["links"].is_array());
  EXPECT_TRUE(j["joints"].is_array());
  EXPECT_TRUE(j["sensor_frames"].contains("base_scan"));
  EXPECT_EQ(rlnav("check " + src + "/robots/turtlebot3_burger/turtlebot3_burger.urdf").status, 0);
  const auto d = rlnav::test::temp_dir();
  rlnav::test::write(d / "bad.urdf", "<robot name=\"r\"><link name=\"a\"><inertial><mass value=\"-1\"/>"
                                     "<inertia ixx=\"1\" ixy=\"0\" ixz=\"0\" iyy=\"1\" iyz=\"0\" izz=\"1\"/></inertial></link></robot>");
  const auto b = rlnav("robot-info " + (d / "bad.urdf").string());
  EXPECT_EQ(b.status, 2);
  EXPECT_NE(b.out.find("bad.urdf"), std::string::npos);
  const std::string tb3 = rlnav::test::testdata_dir() + "/turtlebot3";
  if (std::filesystem::exists(tb3)) {
    const auto ok = rlnav("robot-info " + tb3 + "/turtlebot3_description/urdf/turtlebot3_burger.urdf --package-path " + tb3);
    EXPECT_EQ(ok.status, 0) << ok.out;
    EXPECT_NE(ok.out.find("warning"), std::string::npos);  // the absent base mesh
    EXPECT_EQ(rlnav("robot-info " + tb3 + "/turtlebot3_description/urdf/turtlebot3_burger.urdf").status, 2);
  }
}

// A world without time_limit_s gets max_steps x control_dt (40 s), shorter than paper30's route
// at the Burger's top speed (about 46 s): check says so and run refuses it before training.
static std::string slurp(const std::filesystem::path& f) {
  std::ifstream in(f);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

// rlnav worlds generate: K worlds and worlds.csv, each world passing check; a second run is the
// same bytes; other parameters into the same folder, bad keys and values are exit 2 naming them.
TEST(Cli, WorldsGenerateWritesCheckedWorldsAndTheirDifficulty) {
  const auto d = rlnav::test::temp_dir();
  const std::string out = (d / "w").string();
  const auto g = rlnav("worlds generate rooms --seed 7 --count 3 moving=1 --out " + out);
  ASSERT_EQ(g.status, 0) << g.out;
  for (int s = 7; s < 10; ++s) {
    const std::string w = out + "/rooms_" + std::to_string(s) + ".yaml";
    const auto c = rlnav("check " + w);
    EXPECT_EQ(c.status, 0) << c.out;
    EXPECT_NE(c.out.find("robot turtlebot3_burger"), std::string::npos) << c.out;
    EXPECT_NE(c.out.find("dynamic obstacles: 1"), std::string::npos) << c.out;
  }
  const std::string csv = slurp(out + "/worlds.csv");
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 4) << csv;
  EXPECT_EQ(csv.rfind("file,kind,seed,width,height,cell_m,start_x,start_y,goal_x,goal_y,route_m,spl_reference_m,moving,", 0), 0u);
  EXPECT_NE(csv.find("\nrooms_8.yaml,rooms,8,30,30,0.25,"), std::string::npos) << csv;
  const std::string before = slurp(out + "/rooms_8.yaml");
  // The same seed alone, again: the same world; other kinds join the same worlds.csv.
  ASSERT_EQ(rlnav("worlds generate rooms --seed 8 moving=1 --out " + out).status, 0);
  EXPECT_EQ(slurp(out + "/rooms_8.yaml"), before);
  ASSERT_EQ(rlnav("worlds generate cave --seed 8 --out " + out).status, 0);
  const std::string csv2 = slurp(out + "/worlds.csv");
  EXPECT_EQ(std::count(csv2.begin(), csv2.end(), '\n'), 5) << csv2;
  const auto clash = rlnav("worlds generate rooms --seed 8 --out " + out);
  EXPECT_EQ(clash.status, 2);
  EXPECT_NE(clash.out.find("rooms_8.yaml: exists with other content"), std::string::npos) << clash.out;
  for (const auto& [args, msg] : std::vector<std::pair<std::string, std::string>>{
           {"mazes", "no world generator 'mazes' (did you mean 'maze'?)"},
           {"maze corridr=3", "maze: unknown parameter 'corridr' (did you mean 'corridor'?)"},
           {"maze corridor=0x3", "'corridor=0x3': the value is"},
           {"cave fill=0.7", "cave: fill = 0.7 is outside [0, 0.6]"},
           {"cave fill", "'fill': expected key=value"},
           {"cave --size 30", "--size '30': expected WxH"},
           {"cave --cell nan", "--cell 'nan'"},
           {"cave --seed 18446744073709551615 --count 2", "seeds must stay below 2^63"},
           {"cave --seed 9223372036854775807 --count 2", "seeds must stay below 2^63"},
           {"pillars density=0.45 gap=0 min_route=3", "no navigable layout in 200 tries"}}) {
    const auto r = rlnav("worlds generate " + args + " --out " + (d / "bad").string());
    EXPECT_EQ(r.status, 2) << args << ": " << r.out;
    EXPECT_NE(r.out.find(msg), std::string::npos) << args << ": " << r.out;
  }
  const auto k = rlnav("worlds kinds");
  EXPECT_EQ(k.status, 0);
  EXPECT_NE(k.out.find("corridor\n  folds"), std::string::npos) << k.out;
}

// rlnav import barn: 300 checked worlds in BARN's frame, worlds.csv and the splits; a second import
// is the same bytes; a malformed file is exit 2 naming it and the byte. Skips without the testdata.
TEST(Cli, ImportBarnWritesEveryWorldItsDifficultyAndTheSplits) {
  const std::string barn = rlnav::test::testdata_dir() + "/barn";
  if (!std::filesystem::exists(barn + "/worlds")) GTEST_SKIP() << "shared testdata absent: " << barn;
  const auto d = rlnav::test::temp_dir();
  const std::string out = (d / "b").string();
  // Three imports of 300 worlds take minutes under ASan: there only the errors (the readers are
  // unit-tested and fuzzed under it).
  if (!rlnav::test::under_sanitizer()) {
    const auto r = rlnav("import barn " + barn + " --out " + out);
    ASSERT_EQ(r.status, 0) << r.out;
    EXPECT_NE(r.out.find("300 BARN worlds (arena layout)"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("307 cells the BARN writer left out filled in 166 worlds; BARN's path 11.42 m on average"),
              std::string::npos) << r.out;
    for (int i : {0, 299}) {
      const auto c = rlnav("check " + out + "/world_" + std::to_string(i) + ".yaml");
      EXPECT_EQ(c.status, 0) << c.out;
      EXPECT_NE(c.out.find("size 50x100 cells, resolution 0.15 m, origin (-6, 0) m"), std::string::npos) << c.out;
      EXPECT_NE(c.out.find("start (25, 20) yaw 1.5708, goal (25, 86)"), std::string::npos) << c.out;
    }
    const std::string csv = slurp(out + "/worlds.csv");
    EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 301);
    EXPECT_NE(csv.find("\nworld_0.yaml,barn,0,50,100,0.15,25,20,25,86,"), std::string::npos) << csv.substr(0, 400);
    const std::string ch = slurp(out + "/splits/challenge_50.txt");
    EXPECT_EQ(ch.rfind("../world_0.yaml\n../world_6.yaml\n", 0), 0u) << ch;
    EXPECT_EQ(std::count(ch.begin(), ch.end(), '\n'), 50);
    const std::string tr = slurp(out + "/splits/ros_jackal_train_250.txt");
    EXPECT_EQ(std::count(tr.begin(), tr.end(), '\n'), 250);
    EXPECT_EQ(slurp(out + "/splits/ros_jackal_test_50.txt").rfind("../world_250.yaml\n../world_292.yaml\n", 0), 0u);
    const std::string w7 = slurp(out + "/world_7.yaml"), m7 = slurp(out + "/maps/world_7.pgm");
    const auto f = rlnav("import barn " + barn + " --out " + out + " --layout field");
    ASSERT_EQ(f.status, 0) << f.out;
    EXPECT_NE(slurp(out + "/world_7.yaml"), w7);
    ASSERT_EQ(rlnav("import barn " + barn + " --out " + out).status, 0);
    EXPECT_EQ(slurp(out + "/world_7.yaml"), w7);
    EXPECT_EQ(slurp(out + "/maps/world_7.pgm"), m7);
  }
  // BARN with one path file cut short (the rest linked, never copied into the tree).
  const auto bad = d / "barn_bad";
  std::filesystem::create_directories(bad / "path_files");
  std::filesystem::create_directory_symlink(barn + "/worlds", bad / "worlds");
  for (int i = 0; i < 300; ++i) {
    const std::string n = "path_" + std::to_string(i) + ".npy";
    if (i == 12) rlnav::test::write(bad / "path_files" / n, slurp(barn + "/path_files/" + n).substr(0, 100));
    else std::filesystem::create_symlink(barn + "/path_files/" + n, bad / "path_files" / n);
  }
  const auto e = rlnav("import barn " + bad.string() + " --out " + (d / "o").string());
  EXPECT_EQ(e.status, 2) << e.out;
  EXPECT_NE(e.out.find("path_12.npy: byte 100: the shape needs"), std::string::npos) << e.out;
  const auto none = rlnav("import barn " + d.string() + " --out " + (d / "o").string());
  EXPECT_EQ(none.status, 2);
  EXPECT_NE(none.out.find("not a BARN folder"), std::string::npos) << none.out;
  EXPECT_EQ(rlnav("import barn " + barn + " --out " + (d / "o").string() + " --layout ring").status, 2);
  EXPECT_NE(rlnav("import barn " + barn + " --out " + (d / "o").string() + " --time-factor 0.5").out.find("--time-factor '0.5'"),
            std::string::npos);
}

TEST(Cli, CheckAndRunRefuseAWorldNoEpisodeCanSolve) {
  const auto d = rlnav::test::temp_dir();
  const std::string w = rlnav::test::write(d / "w.yaml", "map: " + src + "/worlds/paper30.txt\ncell_size: 0.25\n"
                                           "start: {cell: [2, 2]}\ngoal: {cell: [26, 2]}\nrobot: " + src +
                                           "/robots/turtlebot3_burger/turtlebot3_burger.urdf\n");
  const auto c = rlnav("check " + w);
  EXPECT_EQ(c.status, 3) << c.out;
  EXPECT_NE(c.out.find("physics time limit 40.0 s (no time_limit_s: max_steps x control step)"), std::string::npos) << c.out;
  EXPECT_NE(c.out.find("more than the time limit of 40.0 s (set time_limit_s)"), std::string::npos) << c.out;
  // SPL's reference is printed beside the 8-connected length: shorter, the barrier still in the way.
  EXPECT_NE(c.out.find("shortest path 47.6985 cells (11.925 m)"), std::string::npos) << c.out;
  EXPECT_NE(c.out.find("physics SPL reference 10.799 m (a point's shortest path, 10.999 m, less the goal radius)"),
            std::string::npos) << c.out;
  const auto r = rlnav("run " + src + "/experiments/paper/physics_improved_ddpg.yaml --quiet --set world=" + w +
                       " --set train.episodes=2 --out " + (d / "r").string());
  EXPECT_EQ(r.status, 3) << r.out;
  EXPECT_NE(r.out.find("no episode can succeed"), std::string::npos) << r.out;
  const auto ok = rlnav("check " + src + "/worlds/paper30.yaml");
  EXPECT_EQ(ok.status, 0) << ok.out;
  EXPECT_NE(ok.out.find("route for the robot's 0.178 m width"), std::string::npos) << ok.out;
}

TEST(Cli, RunPrintsTheFolder) {
  const auto d = rlnav::test::temp_dir();
  const auto r = rlnav("run " + src + "/experiments/paper/grid_q_learning.yaml --quiet --set train.episodes=5 --seed 4 --out " +
                       (d / "r").string());
  EXPECT_EQ(r.status, 0) << r.out;
  EXPECT_NE(r.out.find("run folder"), std::string::npos);
  EXPECT_TRUE(std::filesystem::exists(d / "r" / "summary.json"));
  // The last lines say which policy the checkpoint holds and what final_success averages.
  EXPECT_NE(r.out.find("checkpoint: the policy after the last episode\ntraining: final_success "), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("(greedy, 5 one-episode evaluations in the last 5 episodes)"), std::string::npos) << r.out;
  const auto k = rlnav("run " + src + "/experiments/paper/grid_q_learning.yaml --quiet --set train.episodes=20 --set train.test_every=10 "
                       "--set train.test_episodes=2 --set train.keep_best=true --out " + (d / "k").string());
  EXPECT_EQ(k.status, 0) << k.out;
  EXPECT_NE(k.out.find("checkpoint: the kept policy (train.keep_best) of episode "), std::string::npos) << k.out;
  const auto e = rlnav("eval " + (d / "k" / "checkpoint.bin").string() + " --episodes 2");
  EXPECT_NE(e.out.find("checkpoint.bin: the kept policy (train.keep_best) of episode "), std::string::npos) << e.out;
}

// --seed takes 0..2^64-1 exactly: the largest seeds stay distinct; out of range is exit 2.
TEST(Cli, SeedsAboveTwoToTheSixtyThirdStayDistinct) {
  const auto d = rlnav::test::temp_dir();
  const std::string cfg = src + "/experiments/paper/grid_q_learning.yaml --quiet --set train.episodes=2";
  for (const char* s : {"9223372036854775808", "18446744073709551615"}) {
    const auto r = rlnav("run " + cfg + " --seed " + s + " --out " + (d / s).string());
    ASSERT_EQ(r.status, 0) << r.out;
    EXPECT_NE(rlnav::read_text_file(d / s / "config.resolved.yaml").find(std::string("seed: ") + s), std::string::npos) << s;
  }
  for (const char* s : {"18446744073709551616", "-1", "abc"}) {
    const auto r = rlnav("run " + cfg + " --seed " + s + " --out " + (d / "bad").string());
    EXPECT_EQ(r.status, 2) << s << r.out;
    EXPECT_NE(r.out.find("--seed"), std::string::npos) << r.out;
  }
  EXPECT_EQ(rlnav("sense --world " + src + "/worlds/paper30.yaml --seed 18446744073709551616").status, 2);
}

// Default run folders: three runs of one config and seed started together get three folders;
// another --set value gets another digest in its name.
TEST(Cli, DefaultRunFoldersNeverCollide) {
  const auto d = rlnav::test::temp_dir();
  const std::string run = std::string(RLNAV_BINARY_DIR) + "/bin/rlnav run " + src +
                          "/experiments/paper/grid_q_learning.yaml --quiet --set train.episodes=3";
  const std::string cmd = "cd '" + d.string() + "' && (" + run + " & " + run + " & " + run + " & " + run +
                          " --set agent.alpha=0.5 & wait) > /dev/null 2>&1";
  ASSERT_EQ(std::system(cmd.c_str()), 0);
  std::set<std::string> names, digests;
  for (const auto& e : std::filesystem::directory_iterator(d / "runs")) {
    names.insert(e.path().filename().string());
    EXPECT_TRUE(std::filesystem::exists(e.path() / "summary.json")) << e.path();
    const std::string n = e.path().filename().string();  // grid_q_learning__seed0__<digest>__<time>[-k]
    digests.insert(n.substr(std::string("grid_q_learning__seed0__").size(), 8));
  }
  EXPECT_EQ(names.size(), 4u);
  EXPECT_EQ(digests.size(), 2u);
}

TEST(Cli, EvalAGridAndAPhysicsCheckpoint) {
  const auto d = rlnav::test::temp_dir();
  ASSERT_EQ(rlnav("run " + src + "/experiments/paper/grid_improved_ddpg.yaml --quiet --set train.episodes=3 --out " +
                  (d / "g").string()).status, 0);
  const std::string ck = (d / "g" / "checkpoint.bin").string();
  const auto r = rlnav("eval " + ck + " --episodes 4 --json --record 1");
  ASSERT_EQ(r.status, 0) << r.out;
  const auto j = nlohmann::json::parse(r.out);
  for (const char* k : {"episodes", "success_rate", "success_ci95", "wall_rate", "obstacle_rate", "time_limit_rate",
                        "diverged_rate", "spl", "mean_path_m", "mean_time_to_goal_s", "steps", "tier", "worlds"})
    EXPECT_TRUE(j.contains(k)) << k;
  EXPECT_EQ(j["episodes"], 4);
  EXPECT_EQ(j["tier"], "grid");
  EXPECT_TRUE(std::filesystem::exists(d / "g" / "eval_recordings" / "test_000000.json"));
  // The same test set twice: the same numbers.
  EXPECT_EQ(nlohmann::json::parse(rlnav("eval " + ck + " --episodes 4 --json").out)["steps"], j["steps"]);
  EXPECT_EQ(rlnav("eval " + ck + " --random-pairs").status, 2);  // no pairs on the grid
  EXPECT_EQ(rlnav("eval " + (d / "nothing.bin").string()).status, 2);
  EXPECT_EQ(rlnav("eval " + ck + " --world " + (d / "no.yaml").string()).status, 2);
  // A physics run of one short episode, evaluated on random pairs.
  ASSERT_EQ(rlnav("run " + src + "/experiments/paper/physics_improved_ddpg.yaml --quiet --set train.episodes=1 "
                  "--set prior.demonstrations=0 --set record.last=false --out " + (d / "p").string()).status, 0);
  const auto p = rlnav("eval " + (d / "p" / "checkpoint.bin").string() + " --episodes 2 --random-pairs --json");
  ASSERT_EQ(p.status, 0) << p.out;
  EXPECT_EQ(nlohmann::json::parse(p.out)["tier"], "physics");
  // A physics checkpoint on the grid's config-less world: its sensors give another size, exit 2.
  rlnav::test::write(d / "nosonar.yaml", "map: " + src + "/worlds/paper30.txt\ncell_size: 0.25\nrobot: " + src +
                                            "/robots/turtlebot3_burger/turtlebot3_burger.urdf\ntime_limit_s: 150\nsensors: {ultrasonic: {frames: []}}\n");
  const auto m = rlnav("eval " + (d / "p" / "checkpoint.bin").string() + " --episodes 1 --world " + (d / "nosonar.yaml").string());
  EXPECT_EQ(m.status, 2);
  EXPECT_NE(m.out.find("observation size"), std::string::npos) << m.out;
}

// rlnav eval --planner: the keys of a checkpoint's evaluation, the same numbers twice, a world
// list expanded, recordings in ./eval_recordings/NAME; a planner and a checkpoint at once, an
// unknown planner and --config without one are exit 2.
TEST(Cli, EvalAPlannerAsACheckpointIsEvaluated) {
  const auto d = rlnav::test::temp_dir();
  rlnav::test::InFolder here(d);
  rlnav::test::write(d / "two.txt", src + "/worlds/paper30.yaml\n" + src + "/worlds/heldout_rooms.yaml\n");
  const auto r = rlnav("eval --planner pure_pursuit --world " + (d / "two.txt").string() + " --episodes 2 --json --record 1");
  ASSERT_EQ(r.status, 0) << r.out;
  auto j = nlohmann::json::parse(r.out);
  for (const char* k : {"episodes", "success_rate", "success_ci95", "wall_rate", "obstacle_rate", "time_limit_rate",
                        "diverged_rate", "spl", "mean_path_m", "mean_time_to_goal_s", "mean_time_ratio", "steps", "tier", "worlds", "policy",
                        "policy_episode", "per_world", "checkpoint", "random_pairs", "seed"})
    EXPECT_TRUE(j.contains(k)) << k;
  EXPECT_EQ(j["checkpoint"], "planner pure_pursuit");
  EXPECT_EQ(j["tier"], "physics");
  EXPECT_EQ(j["per_world"].size(), 2u);
  EXPECT_EQ(j["episodes"], 4);
  EXPECT_TRUE(std::filesystem::exists(d / "eval_recordings" / "pure_pursuit" / "0_heldout_rooms" / "test_000000.json"));
  auto again = nlohmann::json::parse(rlnav("eval --planner pure_pursuit --world " + (d / "two.txt").string() + " --episodes 2 --json").out);
  j.erase("wall_time_s");
  again.erase("wall_time_s");
  EXPECT_EQ(j, again);
  const auto ck = rlnav("eval " + (d / "x.bin").string() + " --planner dwa");
  EXPECT_EQ(ck.status, 2);
  EXPECT_NE(ck.out.find("give a checkpoint or --planner, not both"), std::string::npos) << ck.out;
  const auto un = rlnav("eval --planner dwb");
  EXPECT_EQ(un.status, 2);
  EXPECT_NE(un.out.find("--planner 'dwb': no such planner (dwa or pure_pursuit; did you mean 'dwa'?)"), std::string::npos) << un.out;
  EXPECT_EQ(rlnav("eval " + (d / "x.bin").string() + " --config c.yaml").status, 2);
  EXPECT_EQ(rlnav("eval").status, 2);
}

// One episode of the paper's physics config, no demonstrations: a checkpoint in seconds.
static Result tiny_physics_run(const std::filesystem::path& out) {
  return rlnav("run " + src + "/experiments/paper/physics_improved_ddpg.yaml --quiet --set train.episodes=1 "
               "--set prior.demonstrations=0 --set agent.warmup=50 --out " + out.string());
}

// rlnav export: the ONNX actor, the observation spec and an episode's MCAP of a physics run; a
// tabular checkpoint, a missing one, an episode not recorded and nothing asked are exit 2.
TEST(Cli, ExportWritesTheOnnxActorAndTheObservationSpec) {
  const auto d = rlnav::test::temp_dir();
  const auto r = tiny_physics_run(d / "p");
  ASSERT_EQ(r.status, 0) << r.out;
  const std::string ck = (d / "p" / "checkpoint.bin").string();
  const auto e = rlnav("export " + ck + " --onnx " + (d / "a.onnx").string() + " --observation-spec " + (d / "s.json").string());
  ASSERT_EQ(e.status, 0) << e.out;
  EXPECT_NE(e.out.find("ONNX IR 8, opset 13"), std::string::npos) << e.out;
  EXPECT_GT(std::filesystem::file_size(d / "a.onnx"), 10000u);
  const auto spec = nlohmann::json::parse(rlnav::read_text_file(d / "s.json"));
  EXPECT_EQ(spec["format"], "rlnav-observation-spec");
  EXPECT_EQ(spec["elements"].size(), spec["size"].get<std::size_t>());
  // The run's last episode, recorded (record.last), as MCAP; and eval --record 1 --mcap beside its recording.
  const auto m = rlnav("export " + (d / "p").string() + " --episode 1 --mcap " + (d / "e.mcap").string());
  ASSERT_EQ(m.status, 0) << m.out;
  EXPECT_EQ(rlnav::read_text_file(d / "e.mcap").substr(0, 5), "\x89MCAP");
  const auto ev = rlnav("eval " + ck + " --episodes 1 --record 1 --mcap");
  ASSERT_EQ(ev.status, 0) << ev.out;
  EXPECT_TRUE(std::filesystem::exists(d / "p" / "eval_recordings" / "test_000000.mcap"));
  EXPECT_EQ(rlnav("eval " + ck + " --episodes 1 --mcap").status, 2);
  EXPECT_NE(rlnav("export " + (d / "p").string() + " --episode 5 --mcap x.mcap").out.find("was not recorded"), std::string::npos);
  EXPECT_NE(rlnav("export " + (d / "p").string() + " --mcap x.mcap").out.find("needs --episode N"), std::string::npos);
  const auto g = rlnav("run " + src + "/experiments/paper/grid_q_learning.yaml --quiet --set train.episodes=2 --out " + (d / "g").string());
  ASSERT_EQ(g.status, 0) << g.out;
  for (const auto& [args, msg] : std::vector<std::pair<std::string, std::string>>{
           {(d / "g" / "checkpoint.bin").string() + " --onnx x.onnx", "has no actor network"},
           {(d / "none.bin").string() + " --onnx x.onnx", "checkpoint not found"},
           {ck, "nothing to write"}}) {
    const auto x = rlnav("export " + args);
    EXPECT_EQ(x.status, 2) << args << ": " << x.out;
    EXPECT_NE(x.out.find(msg), std::string::npos) << args << ": " << x.out;
  }
}

// --perturb evaluates under a fixed perturbation: reported, applied (a late robot drives another
// episode), and refused when malformed or on the grid tier.
TEST(Cli, EvalPerturbEvaluatesUnderAPerturbation) {
  const auto d = rlnav::test::temp_dir();
  const auto r = tiny_physics_run(d / "p");
  ASSERT_EQ(r.status, 0) << r.out;
  const std::string ck = (d / "p" / "checkpoint.bin").string();
  const auto nominal = rlnav("eval " + ck + " --episodes 2 --json");
  const auto late = rlnav("eval " + ck + " --episodes 2 --json --perturb action_delay_steps=3 --perturb lidar_models=720x270");
  ASSERT_EQ(nominal.status, 0) << nominal.out;
  ASSERT_EQ(late.status, 0) << late.out;
  const auto jn = nlohmann::json::parse(nominal.out), jl = nlohmann::json::parse(late.out);
  EXPECT_TRUE(jn["perturb"].empty());
  EXPECT_EQ(jl["perturb"]["action_delay_steps"], 3);
  EXPECT_EQ(jl["perturb"]["lidar_models"][0], "720x270");
  // Recorded: three steps late, the robot stands for three steps where the nominal one drives off.
  for (int delay : {0, 3}) {
    const auto x = rlnav("eval " + ck + " --episodes 1 --record 1 --perturb action_delay_steps=" + std::to_string(delay));
    ASSERT_EQ(x.status, 0) << x.out;
    const auto rec = nlohmann::json::parse(rlnav::read_text_file(d / "p" / "eval_recordings" / "test_000000.json"));
    const auto& p = rec["robot_poses"];
    EXPECT_EQ(p[1] == p[0], delay == 3);
    EXPECT_EQ(p[3] == p[0], delay == 3);
    EXPECT_NE(p[4], p[0]);
  }
  const auto planner = rlnav("eval --planner dwa --episodes 1 --perturb latency_s=0.1");
  ASSERT_EQ(planner.status, 0) << planner.out;
  EXPECT_NE(planner.out.find("perturbed: latency_s=0.1"), std::string::npos) << planner.out;
  const auto g = rlnav("run " + src + "/experiments/paper/grid_q_learning.yaml --quiet --set train.episodes=2 --out " + (d / "g").string());
  ASSERT_EQ(g.status, 0) << g.out;
  for (const auto& [args, msg] : std::vector<std::pair<std::string, std::string>>{
           {ck + " --perturb latency_s", "expected key=value"},
           {ck + " --perturb latency=0.1", "unknown randomization 'latency'"},
           {ck + " --perturb latency_s=[0.2,0.1]", "lo must not exceed hi"},
           {(d / "g" / "checkpoint.bin").string() + " --perturb latency_s=0.1", "only for physics-tier runs"}}) {
    const auto x = rlnav("eval " + args + " --episodes 1");
    EXPECT_EQ(x.status, 2) << args << ": " << x.out;
    EXPECT_NE(x.out.find(msg), std::string::npos) << args << ": " << x.out;
  }
}

bool have_ffmpeg() { return std::system("command -v ffmpeg > /dev/null 2>&1 && command -v ffprobe > /dev/null 2>&1") == 0; }

TEST(Cli, RenderADriveToMp4AndFrames) {
  if (!have_ffmpeg()) GTEST_SKIP() << "no ffmpeg/ffprobe";
  const auto d = rlnav::test::temp_dir();
  const std::string mp4 = (d / "drive.mp4").string();
  const auto r = rlnav("render --world " + src + "/worlds/paper30.yaml --cmd 0.2,0.2 --seconds 1.5 --out " + mp4 +
                       " --width 320 --height 240 --frames " + (d / "f").string() + " --lidar");
  ASSERT_EQ(r.status, 0) << r.out;
  EXPECT_NE(r.out.find("16 frames 320x240"), std::string::npos) << r.out;
  EXPECT_EQ(rlnav::test::probe_video(mp4), "h264,320,240,yuv420p,16\n");
  EXPECT_TRUE(std::filesystem::exists(d / "f" / "frame_000015.png"));
  EXPECT_FALSE(std::filesystem::exists(d / "f" / "frame_000016.png"));
  // A wrong output name is refused before anything is drawn.
  const auto png = rlnav("render --world " + src + "/worlds/paper30.yaml --cmd 0.2,0.2 --seconds 1 --out " +
                         (d / "plot.png").string());
  EXPECT_EQ(png.status, 2);
  EXPECT_NE(png.out.find("plot.png: the file name must end in .mp4"), std::string::npos) << png.out;
  EXPECT_FALSE(std::filesystem::exists(d / "plot.png"));
}

TEST(Cli, RenderARecordedEpisodeAndACheckpoint) {
  if (!have_ffmpeg()) GTEST_SKIP() << "no ffmpeg/ffprobe";
  const auto d = rlnav::test::temp_dir();
  const std::string run = (d / "r").string();
  ASSERT_EQ(rlnav("run " + src + "/experiments/paper/grid_q_learning.yaml --quiet --set train.episodes=6 "
                  "--set record.every=2 --out " + run).status, 0);
  const auto r = rlnav("render " + run + " --episode 4 --out " + (d / "e4.mp4").string() + " --camera chase");
  ASSERT_EQ(r.status, 0) << r.out;
  const auto rec = nlohmann::json::parse(rlnav::read_text_file(run + "/recordings/train_000004.json"));
  const int steps = rec["steps"];
  EXPECT_EQ(rlnav::test::probe_video((d / "e4.mp4").string()), "h264,640,480,yuv420p," + std::to_string(steps + 1) + "\n");
  EXPECT_EQ(rlnav("render " + run + " --episode 6 --eval --out " + (d / "e6.mp4").string()).status, 0);
  const auto c = rlnav("render --checkpoint " + run + "/checkpoint.bin --out " + (d / "g.mp4").string() +
                       " --width 160 --height 120 --fps 12");
  EXPECT_EQ(c.status, 0) << c.out;
  EXPECT_NE(c.out.find("at 12 fps (grid policy of episode "), std::string::npos) << c.out;
  // An episode that was not recorded names those that were.
  // Stray files in recordings/ (a user's notes, a copy) are not recordings and break nothing.
  rlnav::test::write(std::filesystem::path(run) / "recordings" / "train_abc.json", "{}");
  rlnav::test::write(std::filesystem::path(run) / "recordings" / "train_000010.json.bak", "{}");
  rlnav::test::write(std::filesystem::path(run) / "recordings" / "notes.txt", "mine");
  const auto u = rlnav("render " + run + " --episode 3 --out " + (d / "x.mp4").string());
  EXPECT_EQ(u.status, 2);
  EXPECT_NE(u.out.find("recorded: 2, 4, 6"), std::string::npos) << u.out;
}

// A run folder copied from elsewhere, its world no longer where it was: --world rescues both the
// checkpoint (eval, render --checkpoint) and the recorded episodes (render RUN).
TEST(Cli, WorldRescuesARunFolderWhoseWorldMoved) {
  const auto d = rlnav::test::temp_dir();
  std::string world = rlnav::read_text_file(src + "/worlds/paper30.yaml");
  world.erase(world.find("robot: "), world.find('\n', world.find("robot: ")) - world.find("robot: ") + 1);
  rlnav::test::write(d / "w" / "paper30.yaml", world);
  rlnav::test::write(d / "w" / "paper30.txt", rlnav::read_text_file(src + "/worlds/paper30.txt"));
  std::string cfg = rlnav::read_text_file(src + "/experiments/paper/grid_q_learning.yaml");
  cfg.replace(cfg.find("../../worlds/paper30.yaml"), 25, "w/paper30.yaml");
  const std::string c = rlnav::test::write(d / "c.yaml", cfg);
  const std::string run = (d / "r").string();
  ASSERT_EQ(rlnav("run " + c + " --quiet --set train.episodes=4 --set record.every=2 --out " + run).status, 0);
  std::filesystem::rename(d / "w", d / "moved");
  const std::string moved = (d / "moved" / "paper30.yaml").string();
  EXPECT_EQ(rlnav("eval " + run + "/checkpoint.bin --episodes 2").status, 2);
  const auto e = rlnav("eval " + run + "/checkpoint.bin --episodes 2 --world " + moved + " --json");
  ASSERT_EQ(e.status, 0) << e.out;
  EXPECT_EQ(nlohmann::json::parse(e.out)["episodes"], 2);
  if (!have_ffmpeg()) return;
  const auto gone = rlnav("render " + run + " --episode 2 --frames " + (d / "f0").string());
  EXPECT_EQ(gone.status, 2);
  EXPECT_NE(gone.out.find("is not there any more"), std::string::npos) << gone.out;
  EXPECT_EQ(rlnav("render " + run + " --episode 2 --world " + moved + " --frames " + (d / "f1").string()).status, 0);
  EXPECT_EQ(rlnav("render --checkpoint " + run + "/checkpoint.bin --world " + moved + " --frames " + (d / "f2").string()).status, 0);
}

TEST(Cli, RenderBadInputExitsTwo) {
  const auto d = rlnav::test::temp_dir();
  const std::string w = src + "/worlds/paper30.yaml", out = " --out " + (d / "x.mp4").string();
  EXPECT_EQ(rlnav("render --world " + w + " --cmd 0.2,0 --seconds 1 --width 321" + out).status, 2);
  EXPECT_EQ(rlnav("render --world " + w + " --cmd 0.2,0 --seconds 1 --height 0" + out).status, 2);
  EXPECT_EQ(rlnav("render --world " + w + " --cmd 0.2,0 --seconds 1 --camera side" + out).status, 2);
  EXPECT_EQ(rlnav("render --world " + w + " --cmd 0.2 --seconds 1" + out).status, 2);
  EXPECT_EQ(rlnav("render --world " + w + " --cmd 0.2,0" + out).status, 2);            // no --seconds
  EXPECT_EQ(rlnav("render --world " + w + " --cmd 0.2,0 --seconds 1").status, 2);      // nothing to write
  EXPECT_EQ(rlnav("render" + out).status, 2);                                          // no mode
  EXPECT_EQ(rlnav("render /nonexistent --episode 1" + out).status, 2);
  EXPECT_EQ(rlnav("render --checkpoint /nonexistent/checkpoint.bin" + out).status, 2);
  ::setenv("RLNAV_FFMPEG", "/nonexistent/ffmpeg", 1);
  const auto m = rlnav("render --world " + w + " --cmd 0.2,0 --seconds 1" + out);
  ::unsetenv("RLNAV_FFMPEG");
  EXPECT_EQ(m.status, 2);
  EXPECT_NE(m.out.find("ffmpeg not found"), std::string::npos) << m.out;
  // Another mode's options are refused, not ignored.
  const auto rb = rlnav("render /nonexistent --episode 1 --robot x.urdf" + out);
  EXPECT_EQ(rb.status, 2);
  EXPECT_NE(rb.out.find("--robot is for --cmd"), std::string::npos) << rb.out;
  const auto ev = rlnav("render --world " + w + " --cmd 0.2,0 --seconds 1 --eval" + out);
  EXPECT_EQ(ev.status, 2);
  EXPECT_NE(ev.out.find("--eval is for a run folder"), std::string::npos) << ev.out;
  EXPECT_EQ(rlnav("render --checkpoint /nonexistent/checkpoint.bin --robot x.urdf" + out).status, 2);
  // --frames into a folder holding an earlier render's frames: refused, nothing deleted.
  rlnav::test::write(d / "frames" / "frame_000000.png", "old");
  const auto fr = rlnav("render --world " + w + " --cmd 0.2,0 --seconds 1 --frames " + (d / "frames").string());
  EXPECT_EQ(fr.status, 2);
  EXPECT_NE(fr.out.find("already holds frames"), std::string::npos) << fr.out;
  EXPECT_EQ(rlnav::read_text_file(d / "frames" / "frame_000000.png"), "old");
}

// ---- Signals and resume through the binary.

// A background rlnav process with its output in a file.
struct Child {
  pid_t pid = -1;
  std::string log;
};

Child spawn(const std::vector<std::string>& args, const std::string& log) {
  Child c;
  c.log = log;
  c.pid = ::fork();
  if (c.pid == 0) {
    const int fd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    ::dup2(fd, 1);
    ::dup2(fd, 2);
    std::vector<std::string> a = args;
    a.insert(a.begin(), std::string(RLNAV_BINARY_DIR) + "/bin/rlnav");
    std::vector<char*> av;
    for (auto& s : a) av.push_back(s.data());
    av.push_back(nullptr);
    ::execv(av[0], av.data());
    ::_exit(127);
  }
  return c;
}

int wait_exit(const Child& c) {
  int st = 0;
  ::waitpid(c.pid, &st, 0);
  return WIFEXITED(st) ? WEXITSTATUS(st) : 1000 + WTERMSIG(st);
}

long lines(const std::string& file) {
  std::ifstream in(file);
  return std::count(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>(), '\n');
}

// Waits (bounded) until a file has at least n lines.
bool wait_lines(const std::string& file, long n) {
  const auto t0 = std::chrono::steady_clock::now();
  while (lines(file) < n) {
    if (std::chrono::steady_clock::now() - t0 > std::chrono::seconds(120)) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return true;
}

TEST(Cli, SigintAndSigtermCheckpointAndTheRunResumesExactly) {
  if (rlnav::test::under_sanitizer()) GTEST_SKIP() << "four whole runs: in the Release pass only";
  const auto d = rlnav::test::temp_dir();
  const std::string cfg = src + "/experiments/paper/grid_improved_ddpg.yaml", ref = (d / "ref").string(),
                    run = (d / "run").string();
  const std::vector<std::string> common = {"--set", "train.episodes=150", "--set", "train.checkpoint_every=50", "--set", "train.checkpoint_interval_s=0", "--quiet"};
  auto args = [&](std::vector<std::string> a) {
    a.insert(a.end(), common.begin(), common.end());
    return a;
  };
  ASSERT_EQ(rlnav("run " + cfg + " --out " + ref + " --set train.episodes=150 --set train.checkpoint_every=50 --set train.checkpoint_interval_s=0 --quiet").status, 0);

  Child c = spawn(args({"run", cfg, "--out", run}), (d / "1.log").string());
  ASSERT_TRUE(wait_lines(run + "/episodes.csv", 12));
  ::kill(c.pid, SIGINT);
  EXPECT_EQ(wait_exit(c), 130);
  const std::string log1 = rlnav::read_text_file(d / "1.log");
  EXPECT_NE(log1.find("interrupted (SIGINT)"), std::string::npos) << log1;
  EXPECT_NE(log1.find("rlnav run --resume " + run), std::string::npos) << log1;

  const long before = lines(run + "/episodes.csv");
  c = spawn({"run", "--resume", run, "--quiet"}, (d / "2.log").string());
  ASSERT_TRUE(wait_lines(run + "/episodes.csv", before + 20));
  ::kill(c.pid, SIGTERM);
  EXPECT_EQ(wait_exit(c), 143);
  EXPECT_NE(rlnav::read_text_file(d / "2.log").find("terminated (SIGTERM)"), std::string::npos);
  // The resume said where it continued and what it redoes.
  const std::string log2 = rlnav::read_text_file(d / "2.log");
  EXPECT_NE(log2.find("rlnav: resuming " + run + " from its checkpoint"), std::string::npos) << log2;
  EXPECT_NE(log2.find("episodes kept"), std::string::npos) << log2;

  // Two SIGINTs: the second exits at once; the run still resumes from its last checkpoint.
  const long before2 = lines(run + "/episodes.csv");
  c = spawn({"run", "--resume", run, "--quiet"}, (d / "3.log").string());
  ASSERT_TRUE(wait_lines(run + "/episodes.csv", before2 + 5));
  ::kill(c.pid, SIGINT);
  ::kill(c.pid, SIGINT);
  EXPECT_EQ(wait_exit(c), 130);

  const auto r = rlnav("run --resume " + run + " --quiet");
  ASSERT_EQ(r.status, 0) << r.out;
  EXPECT_EQ(rlnav::test::untimed(run + "/episodes.csv"), rlnav::test::untimed(ref + "/episodes.csv"));
  EXPECT_EQ(rlnav::read_text_file(run + "/train.csv"), rlnav::read_text_file(ref + "/train.csv"));
  const auto again = rlnav("run --resume " + run);
  EXPECT_EQ(again.status, 0);
  EXPECT_NE(again.out.find("nothing to do"), std::string::npos) << again.out;
}

// Devices and FIFOs as inputs: exit 2 at once, never a read until memory runs out or a hang.
TEST(Cli, DevicesAndFifosAreRefused) {
  const auto d = rlnav::test::temp_dir();
  ASSERT_EQ(::mkfifo((d / "config.yaml").c_str(), 0644), 0);
  for (const std::string& f : {std::string("/dev/zero"), (d / "config.yaml").string()}) {
    const auto r = rlnav("run " + f + " --quiet");
    EXPECT_EQ(r.status, 2) << f << ": " << r.out;
    EXPECT_NE(r.out.find("expected a regular file"), std::string::npos) << r.out;
    EXPECT_EQ(rlnav("check " + f).status, 2) << f;
  }
  EXPECT_EQ(rlnav("plan --map /dev/zero --start 1,1 --goal 2,2").status, 2);
}

TEST(Cli, ResumeRefusesCorruptedCheckpointsAndBadArguments) {
  const auto d = rlnav::test::temp_dir();
  const std::string run = (d / "run").string();
  ASSERT_EQ(rlnav("run " + src + "/experiments/paper/grid_q_learning.yaml --set train.episodes=5 --out " + run + " --quiet").status, 0);
  EXPECT_EQ(rlnav("run").status, 2);
  EXPECT_EQ(rlnav("run " + src + "/experiments/paper/grid_q_learning.yaml --resume " + run).status, 2);
  EXPECT_EQ(rlnav("run " + src + "/experiments/paper/grid_q_learning.yaml --allow-config-change").status, 2);
  EXPECT_EQ(rlnav("run --resume " + (d / "nowhere").string()).status, 2);
  // A fresh run into a folder that holds a run.
  const auto again = rlnav("run " + src + "/experiments/paper/grid_q_learning.yaml --out " + run + " --quiet");
  EXPECT_EQ(again.status, 2);
  EXPECT_NE(again.out.find("already holds run files"), std::string::npos) << again.out;
  const auto changed = rlnav("run --resume " + run + " --set agent.alpha=0.5");
  EXPECT_EQ(changed.status, 2);
  EXPECT_NE(changed.out.find("agent.alpha: 0.85 -> 0.5"), std::string::npos) << changed.out;
  std::string ck = rlnav::read_text_file(run + "/checkpoint.bin");
  ck[ck.size() / 2] = static_cast<char>(ck[ck.size() / 2] ^ 1);
  rlnav::test::write(run + "/checkpoint.bin", ck);
  const auto bad = rlnav("run --resume " + run);
  EXPECT_EQ(bad.status, 2);
  EXPECT_NE(bad.out.find("checkpoint corrupted"), std::string::npos) << bad.out;
}

// An installed rlnav finds what it ships beside itself (<prefix>/share/rlnav): `cmake --install`
// into a temp prefix, then `reproduce paper` (a shipped sweep, its configs and worlds, the plot
// script) run from / with no source tree named anywhere.
TEST(Cli, AnInstalledRlnavWorksFromAnyFolder) {
  if (std::system("/usr/bin/python3 -c 'import matplotlib' > /dev/null 2>&1") != 0 &&
      std::system("python3 -c 'import matplotlib' > /dev/null 2>&1") != 0)
    GTEST_SKIP() << "python3-matplotlib not installed";
  const auto d = rlnav::test::temp_dir();
  const std::string prefix = (d / "prefix").string();
  const std::string install = "cmake --install " + std::string(RLNAV_BINARY_DIR) + " --prefix " + prefix + " > " +
                              (d / "install.log").string() + " 2>&1";
  ASSERT_EQ(std::system(install.c_str()), 0) << rlnav::test::read(d / "install.log");
  for (const char* f : {"bin/rlnav", "share/rlnav/experiments/sweeps/paper_grid.yaml", "share/rlnav/experiments/paper/grid_q_learning.yaml",
                        "share/rlnav/worlds/paper30.yaml", "share/rlnav/tools/plot_sweep.py",
                        "share/rlnav/robots/turtlebot3_burger/turtlebot3_burger.urdf"})
    EXPECT_TRUE(std::filesystem::exists(std::filesystem::path(prefix) / f)) << f;
  const std::string out = (d / "rep").string();
  const std::string cmd = "cd / && env -u RLNAV_DATA_DIR " + prefix + "/bin/rlnav reproduce paper --only q_learning --seeds 1 "
                          "--episodes 5 --jobs 1 --out " + out + " > " + (d / "rep.log").string() + " 2>&1";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << rlnav::test::read(d / "rep.log");
  EXPECT_TRUE(std::filesystem::exists(out + "/report.md"));
  EXPECT_TRUE(std::filesystem::exists(out + "/curves.png"));  // the installed plot script ran
  const std::string report = rlnav::test::read(out + "/report.md");
  EXPECT_NE(report.find(prefix + "/share/rlnav/"), std::string::npos) << "the report names the installed spec";
}

// Without --json, sense prints a short summary (it printed the whole JSON, 499 lines).
TEST(Cli, SenseSummarisesWithoutJson) {
  const auto r = rlnav("sense --world " + src + "/worlds/paper30.yaml --noise off");
  ASSERT_EQ(r.status, 0) << r.out;
  EXPECT_LT(std::count(r.out.begin(), r.out.end(), '\n'), 10) << r.out;
  EXPECT_NE(r.out.find("lidar: 360 beams"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("state: "), std::string::npos) << r.out;
}

// --fps 1e-300 drew every frame, then failed in ffmpeg with exit 1: refused first.
TEST(Cli, RenderFpsIsRangedBeforeAnyFrame) {
  for (const char* fps : {"1e-300", "0.05", "1001", "-1"}) {
    const auto r = rlnav("render --world " + src + "/worlds/paper30.yaml --cmd 0.1,0 --seconds 1 --out /tmp/never.mp4 --fps " + fps);
    EXPECT_EQ(r.status, 2) << fps << ": " << r.out;
    EXPECT_NE(r.out.find("--fps"), std::string::npos) << r.out;
  }
}

TEST(Cli, RenderEpisodeNumbersAreReadWhole) {
  const auto r = rlnav("render " + src + " --episode 18446744073709551617 --out /tmp/never.mp4");
  EXPECT_EQ(r.status, 2) << r.out;
  EXPECT_NE(r.out.find("--episode 18446744073709551617: expected an integer"), std::string::npos) << r.out;
  EXPECT_EQ(r.out.find("9223372036854775807"), std::string::npos) << r.out;
  EXPECT_EQ(rlnav("render " + src + " --episode -3 --out /tmp/never.mp4").status, 2);
}

// A checkpoint on two worlds: one result per world and their pool, the same whichever order the
// worlds are given in; and a recorded test episode filmed with one command.
TEST(Cli, EvalGivesEachWorldAndThePoolAndRecordingsFilmDirectly) {
  const auto d = rlnav::test::temp_dir();
  const auto run = rlnav("run " + src + "/experiments/paper/grid_ddpg.yaml --set train.episodes=3 --out " + (d / "run").string() + " --quiet");
  ASSERT_EQ(run.status, 0) << run.out;
  const std::string ck = (d / "run" / "checkpoint.bin").string();
  const std::string a = src + "/worlds/paper30.yaml", b = src + "/worlds/heldout_rooms.yaml";
  const auto ab = rlnav("eval " + ck + " --episodes 3 --world " + a + " --world " + b + " --json");
  const auto ba = rlnav("eval " + ck + " --episodes 3 --world " + b + " --world " + a + " --json");
  ASSERT_EQ(ab.status, 0) << ab.out;
  auto j = nlohmann::json::parse(ab.out), k = nlohmann::json::parse(ba.out);
  j.erase("wall_time_s");
  k.erase("wall_time_s");
  EXPECT_EQ(j, k);  // the order of the flags changes nothing
  ASSERT_EQ(j.at("per_world").size(), 2u);
  EXPECT_EQ(j.at("episodes"), 6);
  EXPECT_EQ(j.at("per_world")[0].at("episodes"), 3);
  EXPECT_EQ(j.at("successes").get<int>(), j.at("per_world")[0].at("successes").get<int>() + j.at("per_world")[1].at("successes").get<int>());
  const auto text = rlnav("eval " + ck + " --episodes 2 --world " + a + " --world " + b);
  EXPECT_NE(text.out.find("paper30.yaml: 2 episodes"), std::string::npos) << text.out;
  EXPECT_NE(text.out.find("all worlds: 4 episodes"), std::string::npos) << text.out;
  // eval --record K, then render the file.
  ASSERT_EQ(rlnav("eval " + ck + " --episodes 2 --record 1").status, 0);
  const std::string rec = (d / "run" / "eval_recordings" / "test_000000.json").string();
  ASSERT_TRUE(std::filesystem::exists(rec));
  const auto film = rlnav("render " + rec + " --frames " + (d / "frames").string() + " --width 64 --height 48");
  EXPECT_EQ(film.status, 0) << film.out;
  EXPECT_TRUE(std::filesystem::exists(d / "frames" / "frame_000000.png"));
  EXPECT_EQ(rlnav("render " + rec + " --episode 3 --frames " + (d / "f2").string()).status, 2);
}

}  // namespace
