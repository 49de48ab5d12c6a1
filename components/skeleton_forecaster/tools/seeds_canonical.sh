#!/bin/bash
# Body-centred features (GMM config canonical_yaw, the default since model version 3): the
# default models on data seed 7 (every 3rd test window), then data seeds 8 and 9 (every 6th).
# Run from the worktree root after building skeleton_train and skeleton_evaluate.
source "$(dirname "$0")/seeds_lib.sh"
for cfg in "7 3" "8 6" "9 6"; do
  set -- $cfg; ds=$1; every=$2
  train_gmm c $ds 1
  if [ $ds = 7 ]; then train_knn c 7 1; fi
  evaluate eval_c_s${ds}_g1 $ds $R/cgmm_wc_s${ds}_g1.bin --ood-preset thesis --every $every
done
echo ALL DONE
