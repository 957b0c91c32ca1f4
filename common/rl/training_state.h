// A run's whole state <-> proto::Checkpoint: the learner (weights, normaliser, optimizer,
// counters), the recent-episode window, the collector's RNG and the resolved config.
#pragma once

#include <string>

#include "checkpoint.pb.h"
#include "common/base/status.h"
#include "common/rl/a2c_learner.h"
#include "common/rl/training_progress.h"
#include "common/sim/env_options.h"

namespace dronerl {

struct TrainingCounters {
  int64_t iterations = 0;
  int64_t episodes = 0;
  double wall_s = 0.0;           // training wall time so far (continues across --resume)
  double best_eval_rate = -1.0;  // the periodic check's best so far (best.pb), -1 before any
};

proto::Checkpoint MakeCheckpoint(const A2CLearner& learner, const TrainingCounters& counters,
                                 const EpisodeWindow& window, const std::string& collector_rng,
                                 const std::string& config_yaml);

// Ok when `checkpoint` can be restored into `learner` (same architecture, sizes, finite), else
// why not (Mismatch or InvalidArgument). Used as the CheckpointStore::LoadNewest filter.
Status CheckCheckpointFits(const proto::Checkpoint& checkpoint, const A2CLearner& learner);

// Ok when the policy in `checkpoint` reads the observation that `configured` gives: the same
// env kind and, for the drone, the same range sensors (names and body directions, in order)
// and history, judged by the run's config saved in the checkpoint (ObservationLayoutKey,
// common/sim/observation_layout.h). Mismatch names both layouts; a saved config that does not
// load is InvalidArgument. A checkpoint without a saved config is not judged here (its sizes
// still are, by CheckCheckpointFits and the agents).
Status CheckCheckpointObservation(const proto::Checkpoint& checkpoint,
                                  const EnvOptions& configured);

// Restores everything; call only after CheckCheckpointFits returned Ok. Throws
// std::invalid_argument otherwise.
void RestoreCheckpoint(const proto::Checkpoint& checkpoint, A2CLearner* learner,
                       TrainingCounters* counters, EpisodeWindow* window);

}  // namespace dronerl
