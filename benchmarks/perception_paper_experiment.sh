#!/usr/bin/env bash
# Issue 12: perception in the paper's data setting, end to end and resumable across sessions.
#
#   1. data    the generations of perception/plans/paper.json (Town01-03, six procedural towns, all
#              weathers, 20/40/60 vehicles, pedestrians; 74k pool frames + 4k zero-shot frames) and
#              DATA/split.json (train / val / test by episode, stratified by town; zero_shot towns).
#              ~2.3 h on 2 cores (9.3 frames/s with 2 workers, benchmarks/results/datagen_speed.json), ~2.5 GB;
#              each generation resumes.
#   2. main    the cpu-preset TransFuser on the split's train subset for as long as validation improves
#              (--patience, --resume), benchmarked on the held-out test subset (paper-comparable Table I:
#              REPORTS/perception-main-heldout) and on every zero-shot town (REPORTS/perception-main-<town>).
#              Its predictions.parquet is what the policy's error model is fitted from:
#              REPORTS/perception-main-heldout/error_model.json (mtarl-policy fit-error-model).
#   3. ablation the four variants at an equal BUDGET of steps (Table III), seeds 0 and 1 for the two
#              leading variants (LEADING), compared on the held-out test subset.
#   2c. onpolicy  on-policy data (the rule agent driving on MAIN's predictions, the expert as safety driver:
#              data_engine/drivers.py) from an extending plan, then MAIN fine-tuned on all of it (--init-from).
#   4. ab      equal-budget A/B of the image input for distant lights: the cpu default (64x352 composite)
#              vs a larger composite (--image-size 128x576) vs the signal view strip (--signal-view-height 64).
#
# Every step is skipped when its output exists, so rerunning continues where it stopped:
#   bash benchmarks/perception_paper_experiment.sh                 # everything (many hours on 2 cores)
#   STAGE=data bash benchmarks/perception_paper_experiment.sh      # one stage: data | main | ablation | ab
#   PLAN=perception/plans/paper-session-offsets.json DATA=data/paper-session-offsets MAIN=perception-offsets \
#     MAIN_EPOCHS=5 STAGE=main bash benchmarks/perception_paper_experiment.sh   # the lane-offset data's main run
#   PLAN=... DATA=data/paper-session-offsets MAIN=perception-offsets-image_only MAIN_VARIANT=image_only \
#     MAIN_EPOCHS=5 STAGE=main bash benchmarks/perception_paper_experiment.sh   # image-only at the same budget
#   PLAN=... DATA=data/paper-session-offsets MAIN=perception-offsets-signal64 MAIN_EXTRA="--signal-view-height 64" \
#     MAIN_EPOCHS=5 STAGE=main bash benchmarks/perception_paper_experiment.sh   # the signal-view strip, same budget
#   PLAN=perception/plans/paper-session-v4.json DATA=data/paper-session-v4 MAIN=perception-v4-presence MAIN_EPOCHS=3 \
#     MAIN_EXTRA="--lane-weight 10 --signal-view-height 64 --signal-branch 32 --distance-presence" STAGE=main \
#     bash benchmarks/perception_paper_experiment.sh   # the presence heads' A/B against the v4 recipe (BENCHMARKS.md)
#   PLAN=perception/plans/smoke.json TINY=1 DATA=/tmp/smoke RUNS=/tmp/smoke/runs REPORTS=/tmp/smoke/reports \
#     BUDGET=2 MAIN_EPOCHS=1 bash benchmarks/perception_paper_experiment.sh   # smoke test in minutes
# Disk: the preprocessed caches are ~117 KB/frame for the cpu default (8.6 GB for the pool), ~270 KB/frame
# at 128x576 and ~185 KB/frame with the signal view.
# One { ... } block: bash parses it before running any of it, so editing this file during a stage is safe.
{
set -euo pipefail
cd "$(dirname "$0")/.."
BIN=${BIN:-.venv/bin}
PLAN=${PLAN:-perception/plans/paper.json}
DATA=${DATA:-data/paper}
RUNS=${RUNS:-runs}
REPORTS=${REPORTS:-reports}
CACHE=${CACHE:-$DATA/cache}
MAIN=${MAIN:-perception-main}  # the main run's name: RUNS/MAIN, REPORTS/MAIN-heldout, REPORTS/MAIN-<town>
MAIN_VARIANT=${MAIN_VARIANT:-transfuser}  # the main run's variant (image_only: the abstract's image-only baseline)
read -r -a MAIN_EXTRA <<< "${MAIN_EXTRA:-}"  # more train flags of the main run (e.g. --signal-view-height 64)
MAIN_EPOCHS=${MAIN_EPOCHS:-20}  # an upper bound (and the cosine schedule's length); --patience stops earlier
PATIENCE=${PATIENCE:-2}
BUDGET=${BUDGET:-3000}          # steps of every equal-budget run (the earlier ablation used 400)
LEADING=${LEADING:-"transfuser geometric"}
STAGE=${STAGE:-all}
TINY=${TINY:-}
CROSS=${CROSS:-}  # STAGE=cross: the run whose checkpoint is benchmarked on this data's held-out subset
ONPOLICY_PLAN=${ONPOLICY_PLAN:-}  # STAGE=onpolicy: a plan extending PLAN whose generations drive on RUNS/MAIN/best.pt
FINETUNE=${FINETUNE:-$MAIN-onpolicy}  # STAGE=onpolicy: the fine-tune of MAIN on PLAN + the on-policy data
FINETUNE_EPOCHS=${FINETUNE_EPOCHS:-2}
FINETUNE_LR=${FINETUNE_LR:-1e-4}
export HF_HUB_OFFLINE=1 MPLBACKEND=Agg
SPLIT=$DATA/split.json
tiny_flag=()
[ -n "$TINY" ] && tiny_flag=(--tiny)

# --- 1. data -------------------------------------------------------------------------------------------
if [ "$STAGE" = all ] || [ "$STAGE" = data ]; then
  "$BIN/mtarl-perception" plan "$PLAN" --data "$DATA" --run --mtarl-data "$BIN/mtarl-data" "${tiny_flag[@]}"
fi
[ -f "$SPLIT" ] || { echo "error: $SPLIT missing (run STAGE=data first)" >&2; exit 2; }
mapfile -t DIRS < <("$BIN/python" -c "from perception.plan import load_plan; import sys
for g in load_plan(sys.argv[1]).generations: print(sys.argv[2] + '/' + g.name)" "$PLAN" "$DATA")
read -r -a ZERO_SHOT <<< "$("$BIN/python" -c "from perception.plan import load_plan; import sys
print(' '.join(load_plan(sys.argv[1]).zero_shot_towns))" "$PLAN")"

train() {  # train RUN EXTRA...   (resumes an interrupted run, also inside an epoch: a checkpoint every 500
           # steps, ~13 min here; an epoch of the pool is ~100 min; 'done' marks a finished one)
  local run=$1; shift
  [ -f "$RUNS/$run/done" ] && return 0
  "$BIN/mtarl-perception" train --data "${DIRS[@]}" --split "$SPLIT" --out "$RUNS/$run" --preset cpu \
    --batch-size 16 --lr 3e-4 --num-workers 2 --cache-dir "$CACHE" --resume --checkpoint-every 500 "$@"
  touch "$RUNS/$run/done"
}
bench() {  # bench RUN: the held-out test subset and every zero-shot town
  local run=$1
  [ -f "$REPORTS/$run-heldout/metrics.json" ] || "$BIN/mtarl-perception" benchmark \
    --checkpoint "$RUNS/$run/best.pt" --data "${DIRS[@]}" --split "$SPLIT" --subset test \
    --out "$REPORTS/$run-heldout" --cache-dir "$CACHE" --num-workers 2 > /dev/null
  for town in "${ZERO_SHOT[@]}"; do
    local name=${town//:/}
    [ -f "$REPORTS/$run-$name/metrics.json" ] && continue
    "$BIN/mtarl-perception" benchmark --checkpoint "$RUNS/$run/best.pt" --data "${DIRS[@]}" --split "$SPLIT" \
      --subset zero_shot --towns "$town" --out "$REPORTS/$run-$name" --cache-dir "$CACHE" --num-workers 2 > /dev/null
  done
}
compare() {  # compare OUT REPORT...
  local out=$1; shift
  "$BIN/mtarl-perception" benchmark --out "$out" --compare "$@" > /dev/null
}

# --- 2. main run -----------------------------------------------------------------------------------------
if [ "$STAGE" = all ] || [ "$STAGE" = main ]; then
  train "$MAIN" --variant "$MAIN_VARIANT" --epochs "$MAIN_EPOCHS" --patience "$PATIENCE" "${MAIN_EXTRA[@]}"
  bench "$MAIN"
  # The policy's noisy observations: the error model fitted from the held-out predictions, written into the
  # report (a few KB, committed with it) so the SAC main run does not need the checkpoint, which is never committed.
  [ -f "$REPORTS/$MAIN-heldout/error_model.json" ] || "$BIN/mtarl-policy" fit-error-model \
    --predictions "$REPORTS/$MAIN-heldout" --out "$REPORTS/$MAIN-heldout/error_model.json"
fi

# --- 2b. another run's checkpoint on this data's held-out test subset (an A/B on the same frames) ----------
#   PLAN=perception/plans/paper-session-offsets.json DATA=data/paper-session-offsets MAIN=perception-offsets \
#     CROSS=perception-main STAGE=cross bash benchmarks/perception_paper_experiment.sh
#   -> REPORTS/perception-main-on-perception-offsets-heldout
if [ "$STAGE" = cross ]; then
  [ -f "$RUNS/$CROSS/best.pt" ] || { echo "error: CROSS=$CROSS: $RUNS/$CROSS/best.pt missing" >&2; exit 2; }
  out=$REPORTS/$CROSS-on-$MAIN-heldout
  [ -f "$out/metrics.json" ] || "$BIN/mtarl-perception" benchmark --checkpoint "$RUNS/$CROSS/best.pt" \
    --data "${DIRS[@]}" --split "$SPLIT" --subset test --out "$out" --cache-dir "$CACHE" --num-workers 2 > /dev/null
  compare "$REPORTS/perception-$CROSS-vs-$MAIN-heldout" "$out" "$REPORTS/$MAIN-heldout"
  # The error model of CROSS's checkpoint on this data's frames (the policy's noisy observations when CROSS is the
  # better checkpoint on them: perception-offsets-lane10-signal64 on the v3 frames, 2026-12-25).
  [ -f "$out/error_model.json" ] || "$BIN/mtarl-policy" fit-error-model --predictions "$out" \
    --out "$out/error_model.json"
fi

# --- 2c. on-policy data (DAgger for perception) and a fine-tune of MAIN on it ---------------------------------
#   PLAN=perception/plans/paper-session-v4.json DATA=data/paper-session-v4 MAIN=perception-v4-lane10-signal64-sb32 \
#     MAIN_EXTRA="--lane-weight 10 --signal-view-height 64 --signal-branch 32" \
#     ONPOLICY_PLAN=perception/plans/paper-session-v4-onpolicy.json STAGE=onpolicy \
#     bash benchmarks/perception_paper_experiment.sh
#   -> REPORTS/FINETUNE-heldout (the extended split's test subset), REPORTS/FINETUNE-onpolicy-heldout (its on-policy
#      test episodes only) and MAIN's checkpoint on both (REPORTS/MAIN-on-FINETUNE-*): the A/B on the same frames.
#   The control (CONTROL=1, the default): the same fine-tune of MAIN on PLAN's data alone, for as many steps as
#   FINETUNE took (--max-steps, the same cosine length), RUNS/MAIN-contSTEPS, benchmarked on the same two test sets
#   (REPORTS/MAIN-contSTEPS-on-FINETUNE-*): separates what the on-policy frames buy from what more steps at a
#   restarted learning rate do. The 2026-12-25 run: FINETUNE_EPOCHS=1 (1,062 steps; its control ran as --epochs 2 --max-steps
#   1062, the same schedule since the v4 data has ~900 steps per epoch).
if [ "$STAGE" = onpolicy ]; then
  [ -n "$ONPOLICY_PLAN" ] || { echo "error: STAGE=onpolicy needs ONPOLICY_PLAN" >&2; exit 2; }
  [ -f "$RUNS/$MAIN/best.pt" ] || { echo "error: $RUNS/$MAIN/best.pt missing (STAGE=main first)" >&2; exit 2; }
  "$BIN/mtarl-perception" plan "$ONPOLICY_PLAN" --data "$DATA" --run --mtarl-data "$BIN/mtarl-data" "${tiny_flag[@]}"
  read -r SPLIT_FILE ALL_DIRS <<< "$("$BIN/python" -c "from perception.plan import load_plan; import sys
p = load_plan(sys.argv[1]); print(p.split_file, ' '.join(sys.argv[2] + '/' + g.name for g in p.generations))" \
    "$ONPOLICY_PLAN" "$DATA")"
  read -r -a ALL_DIRS <<< "$ALL_DIRS"
  read -r -a OWN_DIRS <<< "$("$BIN/python" -c "from perception.plan import load_plan; import sys
print(' '.join(sys.argv[2] + '/' + g.name for g in load_plan(sys.argv[1]).own_generations))" "$ONPOLICY_PLAN" "$DATA")"
  EXT_SPLIT=$DATA/$SPLIT_FILE
  if [ ! -f "$RUNS/$FINETUNE/done" ]; then
    "$BIN/mtarl-perception" train --data "${ALL_DIRS[@]}" --split "$EXT_SPLIT" --out "$RUNS/$FINETUNE" --preset cpu \
      --batch-size 16 --lr "$FINETUNE_LR" --num-workers 2 --cache-dir "$CACHE" --resume --checkpoint-every 500 \
      --variant "$MAIN_VARIANT" --epochs "$FINETUNE_EPOCHS" --init-from "$RUNS/$MAIN/best.pt" "${MAIN_EXTRA[@]}"
    touch "$RUNS/$FINETUNE/done"
  fi
  runs=("$FINETUNE" "$MAIN")
  if [ "${CONTROL:-1}" = 1 ]; then
    steps=$(tail -n 1 "$RUNS/$FINETUNE/metrics.csv" | cut -d, -f1)
    control=$MAIN-cont$steps
    if [ ! -f "$RUNS/$control/done" ]; then
      "$BIN/mtarl-perception" train --data "${DIRS[@]}" --split "$EXT_SPLIT" --out "$RUNS/$control" --preset cpu \
        --batch-size 16 --lr "$FINETUNE_LR" --num-workers 2 --cache-dir "$CACHE" --resume --checkpoint-every 500 \
        --variant "$MAIN_VARIANT" --epochs 1000 --max-steps "$steps" \
        --init-from "$RUNS/$MAIN/best.pt" "${MAIN_EXTRA[@]}"
      touch "$RUNS/$control/done"
    fi
    runs+=("$control")
  fi
  for run in "${runs[@]}"; do
    prefix=$REPORTS/$run
    [ "$run" != "$FINETUNE" ] && prefix=$REPORTS/$run-on-$FINETUNE
    [ -f "$prefix-heldout/metrics.json" ] || "$BIN/mtarl-perception" benchmark --checkpoint "$RUNS/$run/best.pt" \
      --data "${ALL_DIRS[@]}" --split "$EXT_SPLIT" --subset test --out "$prefix-heldout" --cache-dir "$CACHE" \
      --num-workers 2 > /dev/null
    [ -f "$prefix-onpolicy-heldout/metrics.json" ] || "$BIN/mtarl-perception" benchmark \
      --checkpoint "$RUNS/$run/best.pt" --data "${OWN_DIRS[@]}" --split "$EXT_SPLIT" --subset test \
      --out "$prefix-onpolicy-heldout" --cache-dir "$CACHE" --num-workers 2 > /dev/null
  done
  compared=("$REPORTS/$MAIN-on-$FINETUNE-onpolicy-heldout" "$REPORTS/$FINETUNE-onpolicy-heldout")
  [ -n "${control:-}" ] && compared+=("$REPORTS/$control-on-$FINETUNE-onpolicy-heldout")
  compare "$REPORTS/perception-$MAIN-vs-$FINETUNE-onpolicy-heldout" "${compared[@]}"
  [ -f "$REPORTS/$FINETUNE-heldout/error_model.json" ] || "$BIN/mtarl-policy" fit-error-model \
    --predictions "$REPORTS/$FINETUNE-heldout" --out "$REPORTS/$FINETUNE-heldout/error_model.json"
fi

# --- 3. equal-budget ablation (Table III) ----------------------------------------------------------------
if [ "$STAGE" = all ] || [ "$STAGE" = ablation ]; then
  for variant in transfuser latent geometric image_only; do
    train "ablation-$variant-s0" --variant "$variant" --epochs 1000 --max-steps "$BUDGET" --seed 0
    bench "ablation-$variant-s0"
  done
  for variant in $LEADING; do
    train "ablation-$variant-s1" --variant "$variant" --epochs 1000 --max-steps "$BUDGET" --seed 1
    bench "ablation-$variant-s1"
  done
  for test in heldout "${ZERO_SHOT[@]//:/}"; do
    runs=()
    for variant in transfuser latent geometric image_only; do runs+=("$REPORTS/ablation-$variant-s0-$test"); done
    for variant in $LEADING; do runs+=("$REPORTS/ablation-$variant-s1-$test"); done
    compare "$REPORTS/perception-ablation-$test" "${runs[@]}"
  done
fi

# --- 4. image input A/B for distant lights, same budget as the ablation ----------------------------------
if [ "$STAGE" = all ] || [ "$STAGE" = ab ]; then
  train ablation-transfuser-s0 --variant transfuser --epochs 1000 --max-steps "$BUDGET" --seed 0  # the baseline
  bench ablation-transfuser-s0
  train ab-image128x576 --variant transfuser --epochs 1000 --max-steps "$BUDGET" --seed 0 --image-size 128x576
  bench ab-image128x576
  train ab-signal-view64 --variant transfuser --epochs 1000 --max-steps "$BUDGET" --seed 0 --signal-view-height 64
  bench ab-signal-view64
  for test in heldout "${ZERO_SHOT[@]//:/}"; do
    compare "$REPORTS/perception-image-ab-$test" "$REPORTS/ablation-transfuser-s0-$test" \
      "$REPORTS/ab-image128x576-$test" "$REPORTS/ab-signal-view64-$test"
  done
fi
echo "done: reports in $REPORTS ($MAIN-heldout, $MAIN-<town>, perception-ablation-*, perception-image-ab-*)"
if [ "$STAGE" = all ]; then  # the BENCHMARKS.md tables, copied from the reports by a script
  "$BIN/python" benchmarks/perception_tables.py --layout paper --reports "$REPORTS" --tests heldout "${ZERO_SHOT[@]//:/}" \
    > "$REPORTS/perception-paper-tables.md"
  echo "tables: $REPORTS/perception-paper-tables.md"
fi
exit
}
