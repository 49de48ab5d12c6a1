#!/bin/bash
# Body-centred features (GMM config canonical_yaw, the default since model version 3): the
# default models on data seed 7 (every 3rd test window), then data seeds 8 and 9 (every 6th).
# Run from the worktree root after building skeleton_train and skeleton_evaluate.
set -x
mkdir -p build/fc_runs
B=build/bin; R=build/fc_runs
t() { /usr/bin/time -f "%e s wall" "$@"; }
for cfg in "7 3" "8 6" "9 6"; do
  set -- $cfg; ds=$1; every=$2
  t nice -n 10 $B/skeleton_train --method gmm --preset workcell --seed $ds --gmm-seed 1 --out $R/cgmm_wc_s${ds}_g1.bin > $R/train_cgmm_s${ds}_g1.log 2>&1
  if [ $ds = 7 ]; then
    t nice -n 10 $B/skeleton_train --method knn --preset workcell --seed 7 --codec $R/cgmm_wc_s7_g1.bin --out $R/cknn_wc_s7_g1.bin > $R/train_cknn_s7_g1.log 2>&1
  fi
  t nice -n 10 $B/skeleton_evaluate --preset workcell --seed $ds --gmm $R/cgmm_wc_s${ds}_g1.bin --knn 1 --ood-preset thesis --every $every --out $R/eval_c_s${ds}_g1.md > $R/eval_c_s${ds}_g1.log 2>&1
done
echo ALL DONE
