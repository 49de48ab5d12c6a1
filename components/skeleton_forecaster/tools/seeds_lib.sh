# Sourced by the seeds*.sh scripts, which run from the worktree root after building
# skeleton_train and skeleton_evaluate: where the binaries and the runs live, and the three
# steps every seed grid repeats. Each step is timed and niced; its output goes to a .log beside
# its result in build/fc_runs/.
set -x
B=build/bin
R=build/fc_runs
mkdir -p $R
t() { /usr/bin/time -f "%e s wall" "$@"; }

# train_gmm PREFIX DATA_SEED GMM_SEED: $R/${PREFIX}gmm_wc_s<d>_g<g>.bin on the workcell preset.
# PREFIX '' is the camera-frame grid (seeds.sh), 'c' the body-centred one.
train_gmm() {
  local p=$1 ds=$2 gs=$3
  t nice -n 10 $B/skeleton_train --method gmm --preset workcell --seed $ds --gmm-seed $gs \
    --out $R/${p}gmm_wc_s${ds}_g${gs}.bin > $R/train_${p}gmm_s${ds}_g${gs}.log 2>&1
}

# train_knn PREFIX DATA_SEED GMM_SEED: $R/${PREFIX}knn_wc_s<d>_g<g>.bin, with that GMM's codec.
train_knn() {
  local p=$1 ds=$2 gs=$3
  t nice -n 10 $B/skeleton_train --method knn --preset workcell --seed $ds \
    --codec $R/${p}gmm_wc_s${ds}_g${gs}.bin --out $R/${p}knn_wc_s${ds}_g${gs}.bin \
    > $R/train_${p}knn_s${ds}_g${gs}.log 2>&1
}

# evaluate TAG DATA_SEED GMM [ARG...]: skeleton_evaluate (with the kNN) into $R/TAG.md, the
# ARGs (window stride, out-of-distribution preset, --gesture ...) passed on.
evaluate() {
  local tag=$1 ds=$2 gmm=$3
  shift 3
  t nice -n 10 $B/skeleton_evaluate --preset workcell --seed $ds --gmm $gmm --knn 1 "$@" \
    --out $R/${tag}.md > $R/${tag}.log 2>&1
}
