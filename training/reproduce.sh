#!/usr/bin/env bash
# The whole learning pipeline of the README, end to end, with the sizes used for the shipped
# model and the tables: demonstrations -> intent labels -> training -> export -> closed-loop
# evaluation on held-out test houses, then the ablations and the plot. Run from the
# repository root after the README's build command. About 3.5 h on 2 cores; every stage prints
# progress. Sizes can be reduced for a quick look, e.g. HOUSES=20 EVAL_HOUSES=10 ABLATION_HOUSES=10 EPOCHS=1.
set -euo pipefail
SIM=${SIM:-./build/sim/intentnav-sim}
WORK=${WORK:-pipeline}
HOUSES=${HOUSES:-160}          # train houses for demonstrations (5 episodes each)
EVERY=${EVERY:-2}              # label every N replay steps
EPOCHS=${EPOCHS:-3}
EVAL_HOUSES=${EVAL_HOUSES:-120}        # test houses of the main comparison (x 5: 600 episodes)
ABLATION_HOUSES=${ABLATION_HOUSES:-60}  # test houses of the ablations (x 5: 300 episodes)
JOBS=${JOBS:-$(nproc)}
export PYTHONPATH=training PYTHONDONTWRITEBYTECODE=1
PY=/usr/bin/python3

echo "== demonstrations ($HOUSES train houses x 5)"
"$SIM" demos --split train --houses "$HOUSES" --per-house 5 --jobs "$JOBS" --video-episodes 1 \
  --out "$WORK/demos"

echo "== Frontier-based Human-Intent Labeling ($JOBS shards in parallel)"
for ((i = 0; i < JOBS; ++i)); do
  "$SIM" label --episodes "$WORK/demos/episodes.json" --demos "$WORK/demos/reference_replay.json" \
    --out "$WORK/corpus" --shard "$i/$JOBS" --every "$EVERY" --jobs 1 &
done
wait

train() {  # name, extra training flags...
  local name=$1; shift
  echo "== training $name"
  "$PY" -m intentnav_training.train --corpus "$WORK/corpus" --out "$WORK/runs/$name" \
    --epochs "$EPOCHS" --threads "$JOBS" "$@"
}
evaluate() {  # name, houses, bench flags...
  local name=$1 houses=$2; shift 2
  echo "== closed-loop evaluation: $name ($houses test houses x 5)"
  "$SIM" bench --split test --houses "$houses" --episodes-per-house 5 --jobs "$JOBS" \
    --video-episodes 1 --out "$WORK/eval/$name" "$@"
}

# The shipped model: the paper's strategy 2 labels, the path length and the distance from the
# trajectory as 4th and 5th geometry features, the room-type auxiliary loss.
MAIN=(--path-distance --visit-distance --room-aux 0.5)
train main "${MAIN[@]}"
for s in random nearest heading; do evaluate "$s" "$EVAL_HOUSES" --selector "$s"; done
evaluate learned "$EVAL_HOUSES" --selector learned --model "$WORK/runs/main/model"
"$PY" -m intentnav_training.compare --json "$WORK/eval/compare.json" learned="$WORK/eval/learned" \
  nearest="$WORK/eval/nearest" heading="$WORK/eval/heading" random="$WORK/eval/random"

# Ablations of the shipped model: label strategy (0 / 1), objective, no visual memory, no
# "followed frontier" type, without the room-type loss, without the trajectory distance, eq. 4
# alone (the previous model), decision-weighted training, and labels that name the
# demonstrator's own waypoint (its recorded intent, an upper bound for the labeling).
train label0 "${MAIN[@]}" --label-strategy 0
train label1 "${MAIN[@]}" --label-strategy 1
train hard_ce "${MAIN[@]}" --objective hard
train soft_everywhere "${MAIN[@]}" --objective soft_everywhere
train no_visual_memory "${MAIN[@]}" --no-visual-memory
train no_followed "${MAIN[@]}" --no-followed
train no_room_aux --path-distance --visit-distance
train no_visit --path-distance --room-aux 0.5
train eq4_only
train decision_weight "${MAIN[@]}" --decision-weight 10 --select-by balanced
train recorded_intent "${MAIN[@]}" --label-strategy 3
for name in label0 label1 hard_ce soft_everywhere no_visual_memory no_followed no_room_aux \
  no_visit eq4_only decision_weight recorded_intent; do
  evaluate "$name" "$ABLATION_HOUSES" --selector learned --model "$WORK/runs/$name/model"
done

# The charts (SR and SPL with 95 % bootstrap intervals): the main comparison, the ablations.
"$PY" -m intentnav_training.plot_results --out "$WORK/results.png" \
  learned="$WORK/eval/learned" nearest="$WORK/eval/nearest" heading="$WORK/eval/heading" \
  random="$WORK/eval/random"
"$PY" -m intentnav_training.plot_results --out "$WORK/ablations.png" \
  --title "Ablations of the learned selector, synthetic test houses" \
  label0="$WORK/eval/label0" label1="$WORK/eval/label1" \
  hard_ce="$WORK/eval/hard_ce" soft_everywhere="$WORK/eval/soft_everywhere" \
  no_visual_memory="$WORK/eval/no_visual_memory" no_followed="$WORK/eval/no_followed" \
  no_room_aux="$WORK/eval/no_room_aux" no_visit="$WORK/eval/no_visit" \
  eq4_only="$WORK/eval/eq4_only" decision_weight="$WORK/eval/decision_weight" \
  recorded_intent="$WORK/eval/recorded_intent"
# What the demonstrator's edge over the baselines is made of: its terms removed one at a time,
# cumulatively, on the same test episodes.
teacher() {  # name, demonstrator flags...
  local name=$1; shift
  echo "== demonstrator on the test houses: $name"
  "$SIM" demos --split test --houses "$ABLATION_HOUSES" --per-house 5 --jobs "$JOBS" \
    --video-episodes 0 --out "$WORK/teacher/$name" "$@"
}
teacher full
teacher no_prior --prior-weight 0
teacher no_prior_unvisited --prior-weight 0 --unvisited-bonus 0
teacher no_room_knowledge --prior-weight 0 --unvisited-bonus 0 --scan-probability 0
echo "to ship the main model: cp $WORK/runs/main/model/* models/intentnav_selector/"
