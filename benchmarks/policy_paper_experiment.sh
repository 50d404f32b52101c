#!/usr/bin/env bash
# Issue 10: the policy half of the paper, end to end and resumable (each step is skipped when its output
# exists; an interrupted training run continues from its last checkpoint).
#
#   1. main     SAC on `noisy` observations (ground truth through the perception error model fitted from
#               the main perception run's held-out predictions, ERROR_MODEL), Table II settings, Town03,
#               60 vehicles, pedestrians, dense reward, STEPS env steps. --train-freq 8 keeps one update per
#               env step in bursts (1.2-1.6x the env steps/s of train_freq 1 with SBX, BENCHMARKS.md): 1M steps
#               in ~1.7 h of the machine alone, so the run fits one 3-hour session. The run's config,
#               progress.csv, reward curve and learning-curve table go to REPORTS/policy/DENSE.
#   baselines  the expert, rule and random agents on `ground_truth`, the full grid (DRIVING/<agent>-ground_truth).
#   2. eval     the full grid (Town01/02/03 x 10 routes x 20/40/60 vehicles x 3 repeats) of the trained
#               policy on `noisy` (without and with the safety wrapper) and on `ground_truth`, and of the
#               rule agent on `noisy`
#               (REPORTS/driving/{sac_noisy-noisy,sac_noisy_shield-noisy,sac_noisy-ground_truth,rule-noisy}:
#               <agent>-<observation>, the agent named after its training run); compare-noisy-60 beside them.
#   3. sparse   Table VII: the same run with --reward sparse (R_rule dropped), same budget, and its grid.
#   netgen     (STAGE=netgen only) zero-shot on the SUMO net netgen07: expert, rule and the main SAC run on
#               ground truth, rule and SAC on noisy, 90 episodes each, REPORTS/driving/netgen07/.
#   4. predicted (needs PERCEPTION, a perception checkpoint on this machine) the paper's setting: SAC, the rule
#               agent and SAC with the safety wrapper on `predicted` observations, density 60, one
#               repeat (~7 control steps/s per worker: rendering + perception), and compare-sources
#               (same policy, same seeds, noisy vs predicted: how far the error model is from the model).
#
# DENSE / SPARSE name the two training runs (RUNS/DENSE, RUNS/SPARSE; default sac-dense, sac-sparse); their
# grids are named after them with "-" -> "_" (sac-dense -> REPORTS/driving/sac_dense-noisy ...), their reports
# REPORTS/policy/DENSE and REPORTS/policy/SPARSE. The first main run (2026-12-24 morning, 6 m hold window, the
# error model of perception-main) was DENSE=sac-noisy: reports/policy/sac-noisy-dense, reports/driving/hold-6m/.
#
# TRAIN_EXTRA adds mtarl-policy train options to the main and the sparse run: sac-v5 (2026-12-25) is sac-v4 with
# TRAIN_EXTRA="--start-pose-probability 0.5" (half the training episodes start standing off the route's centre,
# against sac-v4's pose lock; policy/README.md), DENSE=sac-v5 SPARSE=sac-v5-sparse.
#   bash benchmarks/policy_paper_experiment.sh                       # main + eval (+ predicted with PERCEPTION)
#   PERCEPTION=runs/perception-offsets/best.pt STAGE=predicted bash benchmarks/policy_paper_experiment.sh
#   STAGE=sparse bash benchmarks/policy_paper_experiment.sh          # one stage: main | baselines | eval | sparse |
#                                                                    #   netgen | predicted
#   STEPS=3000 LEARNING_STARTS=500 RUNS=/tmp/p/runs REPORTS=/tmp/p/reports REPEATS=1 DENSITIES=20 \
#     TOWNS=town01 bash benchmarks/policy_paper_experiment.sh        # smoke test in minutes
# The whole script is one { ... } block: bash parses it before running any of it, so editing this file while a
# stage runs (hours) cannot change what the running copy does next.
{
set -euo pipefail
cd "$(dirname "$0")/.."
BIN=${BIN:-.venv/bin}
RUNS=${RUNS:-runs}
REPORTS=${REPORTS:-reports}
# The perception run the policy works with: the lane-offset data's main run (lateral slope 0.72 against 0.08
# for perception-main, whose policy grids are in reports/driving/hold-6m/ and hold-15/).
ERROR_MODEL=${ERROR_MODEL:-reports/perception-offsets-heldout/error_model.json}
PERCEPTION=${PERCEPTION:-}
# Where the driving grids go (DRIVING=reports/driving/v3: a new generation of grids beside the published ones,
# promoted when complete).
DRIVING=${DRIVING:-$REPORTS/driving}
# STAGE=predicted: where its grids go, and whether to stop after SAC's and the rule agent's (no shield grid, no
# compare-sources): PREDICTED_OUT=reports/driving/image_only PREDICTED_SAC_ONLY=1 for another perception model.
PREDICTED_OUT=${PREDICTED_OUT:-$DRIVING}
PREDICTED_SAC_ONLY=${PREDICTED_SAC_ONLY:-}
STEPS=${STEPS:-1000000}
LEARNING_STARTS=${LEARNING_STARTS:-50000}
TRAIN_FREQ=${TRAIN_FREQ:-8}
CHECKPOINT_EVERY=${CHECKPOINT_EVERY:-25000}
KEEP_MODELS_EVERY=${KEEP_MODELS_EVERY:-50000}
TOWNS=${TOWNS:-"town01 town02 town03"}
DENSITIES=${DENSITIES:-"20 40 60"}
REPEATS=${REPEATS:-3}
WORKERS=${WORKERS:-2}
STAGE=${STAGE:-all}
DENSE=${DENSE:-sac-dense}
SPARSE=${SPARSE:-sac-sparse}
dense=${DENSE//-/_}
sparse=${SPARSE//-/_}
export HF_HUB_OFFLINE=1 MPLBACKEND=Agg JAX_PLATFORMS=cpu
[ -f "$ERROR_MODEL" ] || { echo "error: $ERROR_MODEL missing (benchmarks/perception_paper_experiment.sh STAGE=main fits it)" >&2; exit 2; }
read -r -a towns <<< "$TOWNS"
# TRAIN_EXTRA: more mtarl-policy train options for the main run (sac-v5: "--start-pose-probability 0.5").
read -r -a train_extra <<< "${TRAIN_EXTRA:-}"
read -r -a densities <<< "$DENSITIES"

train() {  # train RUN EXTRA...
  local run=$RUNS/$1; shift
  [ -f "$run/final.zip" ] && return 0
  local resume=()
  [ -e "$run/checkpoints/latest" ] && resume=(--resume)
  "$BIN/mtarl-policy" train --town town03 --vehicles 60 --observation noisy --error-model "$ERROR_MODEL" \
    --steps "$STEPS" --learning-starts "$LEARNING_STARTS" --train-freq "$TRAIN_FREQ" \
    --checkpoint-every "$CHECKPOINT_EVERY" --keep-models-every "$KEEP_MODELS_EVERY" --out "$run" \
    --no-progress "${resume[@]}" "$@"
}
publish() {  # publish RUN NAME: config, progress and curves into REPORTS/policy/NAME (never the models)
  local run=$RUNS/$1 out=$REPORTS/policy/$2
  mkdir -p "$out"
  cp "$run/config.json" "$run/progress.csv" "$out/"
  [ -f "$run/reward_curve.png" ] && cp "$run/reward_curve.png" "$out/"
  "$BIN/mtarl-policy" curve --run "$run" > "$out/learning_curve.md"
  sha256sum "$run/final.zip" | cut -d' ' -f1 > "$out/final.sha256"
}
grid() {  # grid OUT AGENT OBSERVATION EXTRA...
  local out=$1 agent=$2 obs=$3; shift 3
  [ -f "$out/eval_info.json" ] && return 0
  local resume=()
  [ -f "$out/config.json" ] && resume=(--resume)
  local model=()
  [ "$obs" = noisy ] && model=(--error-model "$ERROR_MODEL")
  [ "$obs" = predicted ] && model=(--perception "$PERCEPTION")
  "$BIN/mtarl-eval" run --agent "$agent" --observation "$obs" "${model[@]}" --towns "${towns[@]}" \
    --densities "${densities[@]}" --repeats "$REPEATS" --workers "$WORKERS" --out "$out" --quiet "${resume[@]}" "$@"
}

if [ "$STAGE" = all ] || [ "$STAGE" = main ]; then
  train "$DENSE" "${train_extra[@]}"
  publish "$DENSE" "$DENSE"
fi
if [ "$STAGE" = all ] || [ "$STAGE" = baselines ]; then  # the privileged expert, the rule agent and random
  grid "$DRIVING/expert-ground_truth" expert ground_truth
  grid "$DRIVING/rule-ground_truth" rule ground_truth
  grid "$DRIVING/random-ground_truth" random ground_truth
fi
if [ "$STAGE" = all ] || [ "$STAGE" = eval ]; then
  sac="sac:$RUNS/$DENSE/final.zip"
  grid "$DRIVING/$dense-noisy" "$sac" noisy
  grid "$DRIVING/$dense-ground_truth" "$sac" ground_truth
  grid "$DRIVING/rule-noisy" rule noisy
  grid "$DRIVING/${dense}_shield-noisy" "$sac" noisy --safety-wrapper
  "$BIN/mtarl-eval" compare --density 60 --out "$DRIVING/compare-$dense-60" \
    --names rule-noisy "$dense-noisy" "${dense}_shield-noisy" "$dense-ground_truth" -- \
    "$DRIVING/rule-noisy" "$DRIVING/$dense-noisy" "$DRIVING/${dense}_shield-noisy" \
    "$DRIVING/$dense-ground_truth" > /dev/null
fi
if [ "$STAGE" = sparse ]; then
  train "$SPARSE" --reward sparse "${train_extra[@]}"
  publish "$SPARSE" "$SPARSE"
  "$BIN/mtarl-policy" plot --run "dense=$RUNS/$DENSE" --run "sparse=$RUNS/$SPARSE" \
    --out "$REPORTS/policy/$SPARSE/reward_curves_dense_vs_sparse.png"
  grid "$DRIVING/$sparse-noisy" "sac:$RUNS/$SPARSE/final.zip" noisy
  "$BIN/mtarl-eval" compare --density 60 --out "$DRIVING/compare-$sparse-60" \
    --names "$dense-noisy" "$sparse-noisy" -- "$DRIVING/$dense-noisy" "$DRIVING/$sparse-noisy" \
    > /dev/null  # Table VII: dense vs sparse shaping, same budget, same observations
fi
if [ "$STAGE" = netgen ]; then  # zero-shot: the SUMO net netgen07 (never trained on), the expert, rule and SAC
  towns=(netgen07)
  net=$DRIVING/netgen07
  sac="sac:$RUNS/$DENSE/final.zip"
  grid "$net/expert-ground_truth" expert ground_truth
  grid "$net/rule-ground_truth" rule ground_truth
  grid "$net/$dense-ground_truth" "$sac" ground_truth
  grid "$net/rule-noisy" rule noisy
  grid "$net/$dense-noisy" "$sac" noisy
  "$BIN/mtarl-eval" compare --density 60 --out "$net/compare-60" \
    --names expert-ground_truth rule-ground_truth "$dense-ground_truth" rule-noisy "$dense-noisy" -- \
    "$net/expert-ground_truth" "$net/rule-ground_truth" "$net/$dense-ground_truth" "$net/rule-noisy" \
    "$net/$dense-noisy" > /dev/null
fi
if { [ "$STAGE" = all ] && [ -n "$PERCEPTION" ]; } || [ "$STAGE" = predicted ]; then
  [ -f "$PERCEPTION" ] || { echo "error: PERCEPTION=$PERCEPTION is not a perception checkpoint" >&2; exit 2; }
  densities=(60)
  REPEATS=1
  grid "$PREDICTED_OUT/$dense-predicted" "sac:$RUNS/$DENSE/final.zip" predicted
  grid "$PREDICTED_OUT/rule-predicted" rule predicted
  [ -n "$PREDICTED_SAC_ONLY" ] && exit
  grid "$PREDICTED_OUT/${dense}_shield-predicted" "sac:$RUNS/$DENSE/final.zip" predicted --safety-wrapper
  "$BIN/mtarl-policy" compare-sources --agent "sac:$RUNS/$DENSE/final.zip" --town town03 --vehicles 60 \
    --error-model "$ERROR_MODEL" --perception-checkpoint "$PERCEPTION" --episodes 5 --max-steps 1000 \
    --out "$REPORTS/policy/noisy_vs_predicted-$dense.json"
fi
exit
}
