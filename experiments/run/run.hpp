#pragma once
// The run library's face (docs/run-folders.md): one run, one folder. Umbrella over the episode,
// the things a config makes, the trainer and the run folder.
#include "experiments/run/episode.hpp"
#include "experiments/run/make.hpp"
#include "experiments/run/run_dir.hpp"
#include "experiments/run/trainer.hpp"
