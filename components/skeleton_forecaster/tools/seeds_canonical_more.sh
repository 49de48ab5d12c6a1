#!/bin/bash
# Body-centred features, more GMM training seeds (every 6th test window). Run from the worktree root.
set -x
mkdir -p build/fc_runs
B=build/bin; R=build/fc_runs
t() { /usr/bin/time -f "%e s wall" "$@"; }
for cfg in "7 2" "8 2" "9 2" "7 3" "8 3" "9 3"; do
  set -- $cfg; ds=$1; gs=$2
  t nice -n 10 $B/skeleton_train --method gmm --preset workcell --seed $ds --gmm-seed $gs --out $R/cgmm_wc_s${ds}_g${gs}.bin > $R/train_cgmm_s${ds}_g${gs}.log 2>&1
  t nice -n 10 $B/skeleton_evaluate --preset workcell --seed $ds --gmm $R/cgmm_wc_s${ds}_g${gs}.bin --knn 1 --ood-preset thesis --every 6 --out $R/eval_c_s${ds}_g${gs}.md > $R/eval_c_s${ds}_g${gs}.log 2>&1
done
echo ALL DONE
