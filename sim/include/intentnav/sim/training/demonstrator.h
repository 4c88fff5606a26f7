// A human-like demonstrator for the synthetic world, in the spirit of the Habitat-Web
// demonstrations (paper section 3.2): it searches first-person under partial observability
// with the SDK's own map, frontiers and detector (no map of unseen space, no object
// positions), and brings the common sense a person has about houses: it recognises the room
// type of the space it has seen (a person tells a kitchen from a bedroom at a glance; here the
// room under an observed frontier), heads for rooms where the goal is likely, glances into
// unlikely ones now and then (a softmax over scores, not an argmax), looks around when it first
// enters a promising room, commits to its current direction (hysteresis), and sometimes turns
// back. It emits Habitat's low-level actions only; the navigator's waypoints are its intent,
// which the labeling tool must recover from the actions alone.
#pragma once

#include <cstdint>
#include <memory>
#include <random>

#include "intentnav/core/status.h"
#include "intentnav/policy/selector.h"
#include "intentnav/sim/benchmark/benchmark.h"
#include "intentnav/sim/episodes/episode.h"
#include "intentnav/sim/world/house.h"

namespace intentnav::sim {

struct DemonstratorOptions {
  double prior_weight = 1.6;      // score per object-room prior level (0 never, 1, 2 likely)
  double distance_weight = 0.22;  // score lost per metre of path to the frontier
  double unvisited_bonus = 0.6;   // the frontier opens a room not entered yet
  double commitment_bonus = 1.0;  // the frontier is near the previously chosen one
  double commit_radius = 1.5;     // m
  // Softmax temperature over scores. 0.15 on 60 val episodes: 70.0 SR / 49.4 SPL, against
  // 68.3 / 45.1 at 0.35 and 66.7 / 45.7 at 0.08 (fewer glances, still not an argmax).
  double temperature = 0.15;
  double scan_probability = 0.6;  // look around on first entering a room with prior >= 1
  int32_t scan_turns = 12;        // 30 deg turns of a look-around (12: a full turn)
};

// Checks ranges (weights >= 0, temperature > 0, probability in [0, 1], turns in [0, 36]).
Status ValidateDemonstratorOptions(const DemonstratorOptions& options);

// The demonstrator's parts for one episode: its selector (to plug into the navigator) and its
// action filter (the look-arounds). `house` must outlive both. Deterministic in `seed`.
Status MakeDemonstrator(const House* house, const Episode& episode,
                        const DemonstratorOptions& options, uint32_t seed, EpisodeHooks* hooks);

// Navigator options for demonstrations: the configured ones (the start sweep included: the
// demonstrator looks around first, as many Habitat-Web demonstrators do; the labeling replay
// prepends its own 12-step sweep on top, as the paper does).
runtime::NavigatorOptions DemonstratorNavigatorOptions(const runtime::NavigatorOptions& base);

}  // namespace intentnav::sim
