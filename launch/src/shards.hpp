// A run flown by M sharded sims (kairos run --sims M; kairos-sim --shard S/M):
// each shard writes <run>/shards/S/{trajectory.csv, metrics.json,
// positions.bin} for its vehicles i = S (mod M); the merge writes
// <run>/trajectory.csv and <run>/metrics.json exactly as one sim would have
// (docs/distributed.md, "Sharded sim").
#pragma once

#include <cstddef>
#include <string>

namespace kairos::launch {

/// <run>/shards/S: shard S's run directory.
std::string shard_dir(const std::string& run_dir, std::size_t s);

struct MergeResult {
  std::string error;  ///< "" when merged; else one line naming the problem
  bool success = false;  ///< the merged run met its criteria
  bool any_lost = false;
};

/// Merges the M shards under run_dir into run_dir's trajectory.csv and
/// metrics.json (M read from shard 0's metrics.json).
/// trajectory.csv: every shard's rows in (step, id) order, the header once:
/// the bytes one sim writes. metrics.json: the vehicles of every shard in id
/// order; the min separation over every pair and step from the shards'
/// positions.bin (record::min_pairwise_distance, as one sim computes it);
/// success and failure as one sim decides them; wall and transport figures
/// are each the largest shard's (the command age histogram is summed).
MergeResult merge_shards(const std::string& run_dir);

/// `kairos merge-shards RUN_DIR`: the merge after a multi-host run (the
/// shards' directories copied under RUN_DIR/shards/). Returns the exit code.
int merge_shards_main(int argc, char** argv);

}  // namespace kairos::launch
