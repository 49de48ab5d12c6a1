# Summarise build/fc_runs/eval_s*_g*.md: MPJPE [CI] on the workcell test split and on the thesis
# generator's test subjects, per method and run.
import glob, re, statistics, sys
# argument: the run prefix, 'eval_' (camera-frame features, seeds.sh) or 'eval_c_' (body-centred,
# seeds_canonical.sh)
prefix = sys.argv[1] if len(sys.argv) > 1 else 'eval_'
runs = sorted(glob.glob(f'build/fc_runs/{prefix}s*_g*.md'))
want = ['zero_velocity', 'damped_velocity', 'knn', 'gmm', 'gmm_guarded', 'knn_guarded', 'default']
rows = {}
for f in runs:
    tag = re.search(r'(s\d+_g\d+)\.md', f).group(1)
    parts = open(f).read().split('### ')[1:]
    for pi, part in enumerate(parts[:2]):
        for line in part.split('MPJPE mm [95')[0].splitlines():
            if not line.startswith('| ') or line.startswith('| method'): continue
            c = [x.strip() for x in line.strip('|').split('|')]
            name = c[0].split(' (')[0]
            if name not in want: continue
            rows.setdefault((pi, name), {})[tag] = (float(c[2]), c[3])
tags = [re.search(r'(s\d+_g\d+)\.md', f).group(1) for f in runs]
for pi, title in enumerate(['workcell preset, cross-layout test subjects', "thesis generator's test subjects (not trained on)"]):
    print(f'\n{title}: MPJPE mm [95 % subject CI] per data seed s / training seed g\n')
    print('| method | ' + ' | '.join(tags) + ' | mean over runs |')
    print('|---|' + '---|' * (len(tags) + 1))
    for name in want:
        r = rows.get((pi, name), {})
        if not r: continue
        vals = [r[t][0] for t in tags if t in r]
        print(f'| {name} | ' + ' | '.join(f'{r[t][0]:.1f} [{r[t][1]}]' if t in r else '–' for t in tags) + f' | {statistics.mean(vals):.1f} ({len(vals)} runs) |')
