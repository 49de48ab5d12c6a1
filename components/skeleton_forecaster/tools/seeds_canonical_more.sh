#!/bin/bash
# Body-centred features, more GMM training seeds (every 6th test window). Run from the worktree root.
source "$(dirname "$0")/seeds_lib.sh"
for cfg in "7 2" "8 2" "9 2" "7 3" "8 3" "9 3"; do
  set -- $cfg; ds=$1; gs=$2
  train_gmm c $ds $gs
  evaluate eval_c_s${ds}_g${gs} $ds $R/cgmm_wc_s${ds}_g${gs}.bin --ood-preset thesis --every 6
done
echo ALL DONE
