#!/bin/bash
# Issue 19 item 2: the gesture-clustered GMM/GMR (skeleton_evaluate --gesture 1, its clusters ×
# components chosen on validation) against fixed-window GMM, kNN and damped velocity on the
# workcell cross-layout test, data seeds 7 (the committed GMM, every 3rd window), 8 and 9
# (a GMM trained as seeds_canonical.sh does, every 6th window); training seed 1.
# Run from the worktree root after building skeleton_train and skeleton_evaluate.
source "$(dirname "$0")/seeds_lib.sh"
for cfg in "7 3" "8 6" "9 6"; do
  set -- $cfg; ds=$1; every=$2
  gmm=components/skeleton_forecaster/models/gmm_default.bin
  if [ $ds != 7 ]; then
    gmm=$R/cgmm_wc_s${ds}_g1.bin
    [ -f $gmm ] || train_gmm c $ds 1
  fi
  evaluate eval_g_s${ds}_g1 $ds $gmm --gesture 1 --every $every
done
echo ALL DONE
