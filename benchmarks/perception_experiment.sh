#!/usr/bin/env bash
# The perception accuracy experiment behind BENCHMARKS.md ("Perception accuracy"), end to end:
# data (town03 train, zero-shot town01 / town02, held-out town03 episodes, an unseen procedural town
# that has stop signs), the cpu-preset TransFuser run, the equal-budget ablation of the four variants,
# and every benchmark report. Each step is skipped when its output exists, so an interrupted run
# continues where it stopped. On 2 cores: ~20 min data, ~65 min main run, ~8 min per ablation variant.
#
#   bash benchmarks/perception_experiment.sh            # everything
#   MAIN_EPOCHS=1 ABLATION_STEPS=100 bash benchmarks/perception_experiment.sh   # a shorter version
set -euo pipefail
cd "$(dirname "$0")/.."
BIN=${BIN:-.venv/bin}
DATA=${DATA:-data}
RUNS=${RUNS:-runs}
REPORTS=${REPORTS:-reports}
CACHE=${CACHE:-$DATA/cache}
MAIN_EPOCHS=${MAIN_EPOCHS:-3}
ABLATION_STEPS=${ABLATION_STEPS:-400}
export HF_HUB_OFFLINE=1 MPLBACKEND=Agg

gen() {  # gen OUT TOWN EPISODES EPISODES_PER_SHARD SEED   (manifest.json is written when all shards are done)
  [ -f "$1/manifest.json" ] && return 0
  "$BIN/mtarl-data" generate --town "$2" --episodes "$3" --frames-per-episode 100 --workers 2 \
    --episodes-per-shard "$4" --seed "$5" --out "$1" --resume
}
gen "$DATA/town03" town03 30 5 1
gen "$DATA/town03-big" town03 160 10 2
gen "$DATA/town03-test" town03 20 10 5
gen "$DATA/town01" town01 8 4 2
gen "$DATA/town02" town02 8 4 3
gen "$DATA/procedural7-test" procedural:7 20 10 6

TRAIN_DATA=("$DATA/town03" "$DATA/town03-big")
TESTS=(town01 town02 town03-test procedural7-test)

train() {  # train RUN VARIANT EXTRA...
  local run=$1 variant=$2; shift 2
  [ -f "$RUNS/$run/best.pt" ] && [ -f "$RUNS/$run/done" ] && return 0
  "$BIN/mtarl-perception" train --data "${TRAIN_DATA[@]}" --out "$RUNS/$run" --preset cpu --variant "$variant" \
    --batch-size 16 --lr 3e-4 --num-workers 2 --cache-dir "$CACHE" --resume "$@"
  touch "$RUNS/$run/done"
}
bench() {  # bench RUN
  for test in "${TESTS[@]}"; do
    [ -f "$REPORTS/$1-$test/metrics.json" ] && continue
    "$BIN/mtarl-perception" benchmark --checkpoint "$RUNS/$1/best.pt" --data "$DATA/$test" \
      --out "$REPORTS/$1-$test" --cache-dir "$CACHE" --num-workers 2 > /dev/null
  done
}

train cpu-transfuser transfuser --epochs "$MAIN_EPOCHS" --augment
bench cpu-transfuser
for variant in transfuser latent geometric image_only; do
  train "ablation-$variant" "$variant" --epochs 100 --max-steps "$ABLATION_STEPS" --augment
  bench "ablation-$variant"
done
# A/B of the photometric augmentation at the ablation budget.
train ablation-transfuser-noaug transfuser --epochs 100 --max-steps "$ABLATION_STEPS"
bench ablation-transfuser-noaug
for test in "${TESTS[@]}"; do
  "$BIN/mtarl-perception" benchmark --out "$REPORTS/ablation-$test" \
    --compare "$REPORTS"/ablation-{transfuser,latent,geometric,image_only}-"$test"
done
