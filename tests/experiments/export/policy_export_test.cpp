#include "experiments/export/policy_export.hpp"

#include <gtest/gtest.h>
#include <onnx/checker.h>
#include <onnx/onnx_pb.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>

#include "agent/ddpg_learner.hpp"
#include "core/error.hpp"
#include "core/fs.hpp"
#include "experiments/run/run.hpp"
#include "sim/env/robot_env.hpp"
#include "test_util.hpp"

namespace rlnav::exp {
namespace {

namespace fs = std::filesystem;

// A short physics run in a room with a block: a real checkpoint of a real (barely trained) actor.
class ExportTest : public ::testing::Test {
 protected:
  fs::path d;
  std::string ckpt;
  void SetUp() override {
    d = test::temp_dir();
    std::string rows;
    for (int y = 0; y < 10; ++y) {
      std::string row = (y == 0 || y == 9) ? std::string(14, '#') : "#" + std::string(12, '.') + "#";
      if (y >= 4 && y <= 5) row[6] = row[7] = '#';
      rows += row + "\n";
    }
    test::write(d / "room.txt", rows);
    test::write(d / "room.yaml", "map: room.txt\ncell_size: 0.25\nstart: {cell: [2, 4], yaw: 0}\ngoal: {cell: [11, 5]}\n"
                                 "time_limit_s: 15\nrobot: " + test::source_dir() +
                                     "/robots/turtlebot3_burger/turtlebot3_burger.urdf\n");
    const std::string cfg =
        test::write(d / "p.yaml", "world: room.yaml\nseed: 4\nenv: {tier: physics}\nagent:\n  type: ddpg\n  hidden: 24\n"
                                  "  warmup: 100\n  batch: 16\n  noise: {kind: ou, sigma: 0.3}\n"
                                  "reward: {progress: 0, shaping: true}\nprior: {filter_illegal: true}\ntrain: {episodes: 3}\n");
    RunOptions o;
    o.quiet = true;
    o.out_dir = (d / "run").string();
    run_training(load_run_config(cfg), o);
    ckpt = (d / "run" / "checkpoint.bin").string();
  }
};

TEST_F(ExportTest, TheModelPassesTheCheckerAndCarriesItsMetadata) {
  const LoadedRun r = load_checkpoint(ckpt);
  onnx::ModelProto m;
  ASSERT_TRUE(m.ParseFromString(onnx_model(r, ckpt)));
  EXPECT_NO_THROW(onnx::checker::check_model(m));
  EXPECT_EQ(m.ir_version(), kOnnxIrVersion);
  ASSERT_EQ(m.opset_import_size(), 1);
  EXPECT_EQ(m.opset_import(0).version(), kOnnxOpset);
  const auto& g = m.graph();
  ASSERT_EQ(g.input_size(), 1);
  EXPECT_EQ(g.input(0).name(), "observation");
  EXPECT_EQ(g.input(0).type().tensor_type().shape().dim(1).dim_value(), static_cast<long long>(r.env->spec().observation.size()));
  EXPECT_EQ(g.output(0).name(), "action");
  // Gemm, Relu, Gemm, Relu, Gemm, Tanh: the actor's two hidden layers and its tanh head.
  std::vector<std::string> ops;
  for (const auto& n : g.node()) ops.push_back(n.op_type());
  EXPECT_EQ(ops, (std::vector<std::string>{"Gemm", "Relu", "Gemm", "Relu", "Gemm", "Tanh"}));
  nlohmann::json meta;
  for (const auto& p : m.metadata_props())
    if (p.key() == "rlnav") meta = nlohmann::json::parse(p.value());
  ASSERT_TRUE(meta.is_object());
  EXPECT_EQ(meta["observation"]["names"].get<std::vector<std::string>>(), r.env->spec().observation.names);
  EXPECT_EQ(meta["observation"]["low"].size(), r.env->spec().observation.size());
  EXPECT_DOUBLE_EQ(meta["control_dt_s"].get<double>(), 0.1);
  EXPECT_DOUBLE_EQ(meta["action"]["v_max_mps"].get<double>(), 0.22);
  EXPECT_EQ(meta["action"]["v"], "v = v_max * (clamp(a0, -1, 1) + 1) / 2");
  EXPECT_EQ(meta["robot"]["name"], "turtlebot3_burger");
  EXPECT_TRUE(meta["filter"]["enabled"].get<bool>());
  EXPECT_GT(meta["filter"]["horizon_s"].get<double>(), 0);
  EXPECT_EQ(meta["localization"]["pose"], "odometry");  // the shipped configs but the randomized
  // What is not a physics DDPG policy is refused by name.
  const std::string grid = test::write(d / "g.yaml", "world: room.yaml\nagent: {type: q_learning, alpha: 0.5, gamma: 0.9, epsilon: {schedule: fixed, value: 0.1}}\n"
                                            "train: {episodes: 2}\n");
  RunOptions o;
  o.quiet = true;
  o.out_dir = (d / "grid").string();
  run_training(load_run_config(grid), o);
  const std::string gck = (d / "grid" / "checkpoint.bin").string();
  try {
    onnx_model(load_checkpoint(gck), gck);
    ADD_FAILURE() << "a tabular checkpoint was exported";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("a q_learning checkpoint has no actor network"), std::string::npos) << e.what();
  }
}

// Every element of the observation is described: where it comes from, its frame, unit and bounds.
TEST_F(ExportTest, TheObservationSpecDescribesEveryElement) {
  const LoadedRun r = load_checkpoint(ckpt);
  const nlohmann::json s = observation_spec(r);
  const auto& names = r.env->spec().observation.names;
  ASSERT_EQ(s["elements"].size(), names.size());
  for (std::size_t i = 0; i < names.size(); ++i) {
    const auto& e = s["elements"][i];
    EXPECT_EQ(e["index"], i);
    EXPECT_EQ(e["name"], names[i]);
    for (const char* k : {"source", "frame", "unit", "compute", "low", "high"}) EXPECT_TRUE(e.contains(k)) << names[i] << " " << k;
  }
  EXPECT_EQ(s["elements"][0]["frame"], "base_scan");
  EXPECT_EQ(s["elements"][0]["sector_rad"][0], 0.0);
  EXPECT_EQ(s["lidar"]["beams"], 360);
}

// ONNX Runtime (the npm package onnxruntime-node, tools/node) runs the exported model on 1,000
// observations of real episodes: its actions are the C++ actor's within 1e-5.
TEST_F(ExportTest, OnnxRuntimeGivesTheActorsActions) {
  const test::NodeReaders nr = test::node_readers("onnxruntime-node");
  if (nr.skip) GTEST_SKIP() << nr.missing;
  ASSERT_EQ(nr.missing, "");
  const fs::path node_dir = nr.dir;
  LoadedRun r = load_checkpoint(ckpt);
  const std::string model = (d / "actor.onnx").string();
  write_file_atomic(model, onnx_model(r, ckpt));
  // Observations of exploring episodes (varied states), each with the greedy action of the actor.
  const int D = static_cast<int>(r.env->spec().observation.size());
  std::vector<float> obs, actions;
  std::uint64_t seed = 100;
  while (obs.size() < 1000u * D) {
    std::vector<float> o = *r.env->reset(seed++).obs;
    while (!r.env->done() && obs.size() < 1000u * D) {
      const agent::Observation ob{-1, o.data(), D};
      const agent::Action g = r.learner->act(ob, false);
      obs.insert(obs.end(), o.begin(), o.end());
      actions.insert(actions.end(), g.value.data(), g.value.data() + 2);
      const agent::Action a = r.learner->act(ob, true);
      o = *r.env->step(EnvAction{-1, {a.value[0], a.value[1]}}).obs;
    }
  }
  {
    std::ofstream f(d / "obs.bin", std::ios::binary);
    f.write(reinterpret_cast<const char*>(obs.data()), static_cast<std::streamsize>(obs.size() * sizeof(float)));
  }
  const std::string cmd = "node " + (node_dir / "onnx_actions.js").string() + " " + model + " " + (d / "obs.bin").string() +
                          " 1000 " + std::to_string(D) + " " + (d / "act.bin").string() + " > " + (d / "node.log").string() + " 2>&1";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << read_text_file(d / "node.log");
  const std::string out = read_text_file(d / "act.bin");
  ASSERT_EQ(out.size(), 2000 * sizeof(float));
  std::vector<float> ort(2000);
  std::memcpy(ort.data(), out.data(), out.size());
  double worst = 0;
  int saturated = 0;
  for (int i = 0; i < 2000; ++i) {
    worst = std::max(worst, static_cast<double>(std::abs(ort[i] - actions[i])));
    saturated += std::abs(actions[i]) > 0.999f;
  }
  EXPECT_LE(worst, 1e-5);
  EXPECT_LT(saturated, 1900);  // not a tanh pinned at +-1, where any two models agree
}

}  // namespace
}  // namespace rlnav::exp
