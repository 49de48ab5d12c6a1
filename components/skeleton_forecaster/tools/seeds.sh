#!/bin/bash
# Data seeds × GMM training seeds on the workcell preset (issue 19 item 4), then
# python3 components/skeleton_forecaster/tools/seeds_summary.py. Run from the worktree root after
# building skeleton_train and skeleton_evaluate; writes build/fc_runs/. ~5–9 min per run at load 10–25.
source "$(dirname "$0")/seeds_lib.sh"
M=components/skeleton_forecaster/models
# 1. the default models: data seed 7, training seed 1
train_gmm '' 7 1
train_knn '' 7 1
cp $R/gmm_wc_s7_g1.bin $M/gmm_default.bin; cp $R/knn_wc_s7_g1.bin $M/knn_default.bin
evaluate eval_s7_g1 7 $M/gmm_default.bin --default 1 --ood-preset thesis --every 3
# 2. more seeds, every 6th window
for cfg in "8 1" "9 1" "7 2" "7 3" "8 2" "9 2" "8 3" "9 3"; do
  set -- $cfg; ds=$1; gs=$2
  train_gmm '' $ds $gs
  evaluate eval_s${ds}_g${gs} $ds $R/gmm_wc_s${ds}_g${gs}.bin --ood-preset thesis --every 6
done
echo ALL DONE
