#pragma once
// A trained policy outside the simulator (docs/export.md): the actor network as an ONNX model with
// what a robot needs beside it in its metadata, and the observation's specification, element by
// element, so a node on the robot can build the observation from its own sensors.
#include <nlohmann/json.hpp>
#include <string>

#include "experiments/run/make.hpp"

namespace rlnav::exp {

// The ONNX model's versions: IR 8 (ONNX 1.10+) and the default domain's opset 13 (Gemm, Relu, Tanh),
// which every ONNX Runtime since 1.7 reads.
inline constexpr int kOnnxIrVersion = 8;
inline constexpr int kOnnxOpset = 13;

// Everything the model's metadata holds (`rlnav` key, JSON): the observation's names, bounds and
// order, the action's mapping to v and omega, the control period, the robot, the a priori
// filter's parameters, and where the policy came from.
nlohmann::json policy_metadata(const LoadedRun& r, const std::string& checkpoint);

// The actor of a DDPG/TD3 checkpoint as a serialized ONNX ModelProto: input `observation` [N, obs],
// output `action` [N, 2] in [-1, 1]; checked with onnx::checker before it is returned.
// InputError for a checkpoint without an actor (tabular) or of the grid tier.
std::string onnx_model(const LoadedRun& r, const std::string& checkpoint);

// Each observation element: index, name, sensor, frame, unit, how it is computed and clamped.
nlohmann::json observation_spec(const LoadedRun& r);

}  // namespace rlnav::exp
