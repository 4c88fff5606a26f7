# CI smoke run of the whole learning pipeline, every stage on a tiny slice, each checked:
#   demos (human-like demonstrator, reference_replay) -> label (Frontier-based Human-Intent
#   Labeling, corpus shard + chat JSONL) -> train (Intent-Aligned Objective, 1 epoch) ->
#   export (TorchScript pair) -> closed-loop bench with the learned selector on that model ->
#   an ensemble of that model with itself, which the SDK must load and follow identically.
# cmake -DSIM=<intentnav-sim> -DPYTHON3=<python3> -DTRAINING_DIR=<training/> -DWORK_DIR=<dir>
#       -DCONFIG=<configs/habitat_sim.yaml> -P smoke_pipeline.cmake
foreach(v SIM PYTHON3 TRAINING_DIR WORK_DIR CONFIG)
  if(NOT DEFINED ${v})
    message(FATAL_ERROR "smoke_pipeline: -D${v}= is required")
  endif()
endforeach()
file(REMOVE_RECURSE "${WORK_DIR}")
file(MAKE_DIRECTORY "${WORK_DIR}")

function(stage name)
  message(STATUS "stage ${name}: ${ARGN}")
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  message(STATUS "${out}")
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "stage ${name} failed (${rc}):\n${err}")
  endif()
endfunction()

function(require path)
  if(NOT EXISTS "${path}")
    message(FATAL_ERROR "expected ${path}")
  endif()
endfunction()

stage(demos "${SIM}" demos --split train --houses 2 --per-house 3 --jobs 1 --video-episodes 0
      --config "${CONFIG}" --out "${WORK_DIR}/demos")
require("${WORK_DIR}/demos/episodes.json")
require("${WORK_DIR}/demos/reference_replay.json")

stage(label "${SIM}" label --episodes "${WORK_DIR}/demos/episodes.json"
      --demos "${WORK_DIR}/demos/reference_replay.json" --out "${WORK_DIR}/corpus" --every 4
      --chat --config "${CONFIG}")
set(shard "${WORK_DIR}/corpus/shard-00000-of-00001")
foreach(f shard.json samples.jsonl bev.u8 ego.u8 chat.jsonl stats.json)
  require("${shard}/${f}")
endforeach()
file(READ "${shard}/shard.json" shard_json)
string(JSON samples GET "${shard_json}" samples)
if(samples LESS 10)
  message(FATAL_ERROR "the smoke corpus has only ${samples} samples")
endif()

set(ENV{PYTHONPATH} "${TRAINING_DIR}")
set(ENV{PYTHONDONTWRITEBYTECODE} 1)
stage(train "${PYTHON3}" -m intentnav_training.train --corpus "${WORK_DIR}/corpus"
      --out "${WORK_DIR}/run" --epochs 1 --batch-size 16 --threads 2 --val-fraction 0.34
      --path-distance --visit-distance --room-aux 0.5 --decision-weight 4 --select-by balanced)
foreach(f ego_encoder.pt selector_head.pt model.json)
  require("${WORK_DIR}/run/model/${f}")
endforeach()
require("${WORK_DIR}/run/metrics.json")
# The labeller wrote each candidate's path length, distance from the trajectory and room type
# (the shipped model's configuration: 5 geometry features, the room-type loss).
file(STRINGS "${shard}/samples.jsonl" first_sample LIMIT_COUNT 1)
foreach(field geodesic trajectory_distance room)
  string(JSON value ERROR_VARIABLE missing GET "${first_sample}" candidates 0 ${field})
  if(missing)
    message(FATAL_ERROR "the corpus has no candidate ${field}: ${missing}")
  endif()
endforeach()
file(READ "${WORK_DIR}/run/model/model.json" model_json)
string(JSON geometry_features GET "${model_json}" geometry_features)
if(NOT geometry_features EQUAL 5)
  message(FATAL_ERROR "model.json geometry_features = ${geometry_features}, expected 5")
endif()
string(JSON room_aux GET "${model_json}" training room_aux)
if(NOT room_aux STREQUAL "0.5")
  message(FATAL_ERROR "model.json training.room_aux = ${room_aux}, expected 0.5")
endif()

stage(bench "${SIM}" bench --split val --houses 1 --episodes-per-house 2 --selector learned
      --model "${WORK_DIR}/run/model" --jobs 1 --video-episodes 0 --config "${CONFIG}"
      --out "${WORK_DIR}/bench")
file(READ "${WORK_DIR}/bench/results.json" results)
string(JSON selector GET "${results}" selector)
string(JSON episodes LENGTH "${results}" episodes)
if(NOT selector STREQUAL "learned" OR NOT episodes EQUAL 2)
  message(FATAL_ERROR "bench ran '${selector}' on ${episodes} episodes, expected learned on 2")
endif()

# Two copies of one member average to that member's log-softmax: the same choices, so the
# same actions in every episode, through the SDK's own loading and embedding cache.
stage(ensemble "${PYTHON3}" -m intentnav_training.ensemble --out "${WORK_DIR}/ensemble"
      "${WORK_DIR}/run/model" "${WORK_DIR}/run/model")
file(READ "${WORK_DIR}/ensemble/model.json" ensemble_json)
string(JSON ensemble_dim GET "${ensemble_json}" embed_dim)
string(JSON member_dim GET "${model_json}" embed_dim)
math(EXPR want_dim "2 * ${member_dim}")
if(NOT ensemble_dim EQUAL want_dim)
  message(FATAL_ERROR "ensemble embed_dim = ${ensemble_dim}, expected ${want_dim}")
endif()
stage(bench_ensemble "${SIM}" bench --split val --houses 1 --episodes-per-house 2
      --selector learned --model "${WORK_DIR}/ensemble" --jobs 1 --video-episodes 0
      --config "${CONFIG}" --out "${WORK_DIR}/bench_ensemble")
file(READ "${WORK_DIR}/bench_ensemble/results.json" ensemble_results)
foreach(i 0 1)
  foreach(field actions decisions success)
    string(JSON single GET "${results}" episodes ${i} ${field})
    string(JSON joined GET "${ensemble_results}" episodes ${i} ${field})
    if(NOT single STREQUAL joined)
      message(FATAL_ERROR "episode ${i}: ${field} ${joined} with the ensemble of the model with "
                          "itself, ${single} with the model alone")
    endif()
  endforeach()
endforeach()
message(STATUS "smoke pipeline: ${samples} samples, learned selector and its ensemble ran 2 "
               "episodes alike")
