#!/bin/bash
mkdir -p build/fc_runs
# Data seeds × GMM training seeds on the workcell preset (issue 19 item 4), then
# python3 components/skeleton_forecaster/tools/seeds_summary.py. Run from the worktree root after
# building skeleton_train and skeleton_evaluate; writes build/fc_runs/. ~5–9 min per run at load 10–25.
set -x
B=build/bin; R=build/fc_runs; M=components/skeleton_forecaster/models
t() { /usr/bin/time -f "%e s wall" "$@"; }
# 1. the default models: data seed 7, training seed 1
t nice -n 10 $B/skeleton_train --method gmm --preset workcell --seed 7 --gmm-seed 1 --out $R/gmm_wc_s7_g1.bin > $R/train_gmm_s7_g1.log 2>&1
t nice -n 10 $B/skeleton_train --method knn --preset workcell --seed 7 --codec $R/gmm_wc_s7_g1.bin --out $R/knn_wc_s7_g1.bin > $R/train_knn_s7_g1.log 2>&1
cp $R/gmm_wc_s7_g1.bin $M/gmm_default.bin; cp $R/knn_wc_s7_g1.bin $M/knn_default.bin
t nice -n 10 $B/skeleton_evaluate --preset workcell --seed 7 --gmm $M/gmm_default.bin --knn 1 --default 1 --ood-preset thesis --every 3 --out $R/eval_s7_g1.md > $R/eval_s7_g1.log 2>&1
# 2. more seeds, every 6th window
for cfg in "8 1" "9 1" "7 2" "7 3" "8 2" "9 2" "8 3" "9 3"; do
  set -- $cfg; ds=$1; gs=$2
  t nice -n 10 $B/skeleton_train --method gmm --preset workcell --seed $ds --gmm-seed $gs --out $R/gmm_wc_s${ds}_g${gs}.bin > $R/train_gmm_s${ds}_g${gs}.log 2>&1
  t nice -n 10 $B/skeleton_evaluate --preset workcell --seed $ds --gmm $R/gmm_wc_s${ds}_g${gs}.bin --knn 1 --ood-preset thesis --every 6 --out $R/eval_s${ds}_g${gs}.md > $R/eval_s${ds}_g${gs}.log 2>&1
done
echo ALL DONE
