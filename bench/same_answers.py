#!/usr/bin/env python3
"""Do two vbe builds give the same answers? For refactors that must change
no answer (issue 23): the parameter reference, `vbe validate` of every
shipped scene, the first steps of every shipped scene (statistics.csv and
probes.csv, wall-time columns left out) and, with --compare, the
comparison scenes' iteration counts and errors (comparison.csv).

    /usr/bin/python3 bench/same_answers.py --baseline OLD/vbe --candidate build/vbe

Prints one line per check and exits 1 if any differs. Both binaries run
with the same assembly threads (2), so the same bits are expected.
"""

import argparse
import pathlib
import re
import sys
import tempfile

ROOT = pathlib.Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / 'scripts'))
import vbe_tools as vt  # noqa: E402

TIMING = re.compile(r'wall|seconds', re.I)


def run(binary, args, cwd):
    p = vt.run([str(binary)] + args, cwd=cwd, timeout=3600)
    return p.returncode, p.stdout, p.stderr


def csv_without_timing(path):
    """The rows of a CSV (dicts of cells as written) with the columns that
    hold wall times dropped, and the columns added since the first
    baselines (momentum_*), so that a baseline without them compares;
    None if vbe did not write it."""
    if not path.exists():
        return None
    return [{k: v for k, v in row.items()
             if not TIMING.search(k) and not k.startswith('momentum_')}
            for row in vt.read_rows(path)]


def first_steps(scene, steps=3):
    """--set entries that end the scene after a few of its time steps."""
    text = scene.read_text()
    dt = re.search(r'set\s+Time step\s*=\s*([0-9.eE+-]+)', text)
    dt = float(dt.group(1)) if dt else 0.01
    return ['--set', f'Time/End time={steps * dt!r}',
            '--set', 'Discretization/Assembly threads=2']


def check(name, same, problems):
    print(f'{"same" if same else "DIFFERENT"}  {name}')
    if not same:
        problems.append(name)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument('--baseline', required=True, type=pathlib.Path)
    parser.add_argument('--candidate', required=True, type=pathlib.Path)
    parser.add_argument('--steps', type=int, default=3)
    parser.add_argument('--compare', action='store_true',
                        help='also run parameters/compare_*.prm in full')
    parser.add_argument('--only', default='', help='regex on scene paths')
    args = parser.parse_args()
    binaries = {'baseline': args.baseline.resolve(),
                'candidate': args.candidate.resolve()}
    problems = []

    outputs = {k: run(b, ['parameters', '--markdown'], ROOT)
               for k, b in binaries.items()}
    check('vbe parameters --markdown',
          outputs['baseline'] == outputs['candidate'], problems)

    scenes = sorted(ROOT.glob('parameters/*.prm')) + \
        sorted(ROOT.glob('parameters/hard/*.prm'))
    scenes = [s for s in scenes if re.search(args.only, str(s))]
    with tempfile.TemporaryDirectory() as tmp:
        for scene in scenes:
            rel = scene.relative_to(ROOT)
            validated = {k: run(b, ['validate', str(scene)], ROOT)
                         for k, b in binaries.items()}
            check(f'vbe validate {rel}',
                  validated['baseline'] == validated['candidate'], problems)
            if rel.name.startswith('compare_'):
                continue
            tables = {}
            for k, b in binaries.items():
                out = pathlib.Path(tmp) / k / rel.stem
                code, _, err = run(b, ['run', str(scene)] + first_steps(
                    scene, args.steps) + ['--set', f'Output/Directory={out}',
                                          '--set', 'Output/Quiet=true'], ROOT)
                tables[k] = (code, csv_without_timing(out / 'statistics.csv'),
                             csv_without_timing(out / 'probes.csv'))
            check(f'vbe run {rel} ({args.steps} steps: exit code, '
                  'statistics.csv, probes.csv)',
                  tables['baseline'] == tables['candidate']
                  and tables['baseline'][1] is not None, problems)
        if args.compare:
            for scene in sorted(ROOT.glob('parameters/compare_*.prm')):
                tables = {}
                for k, b in binaries.items():
                    out = pathlib.Path(tmp) / k / ('compare-' + scene.stem)
                    code, _, _ = run(b, ['compare', str(scene),
                                         '--set', f'Output/Directory={out}',
                                         '--set', f'Comparison/Directory={out}'],
                                     ROOT)
                    tables[k] = (code,
                                 csv_without_timing(out / 'comparison.csv'))
                check(f'vbe compare {scene.relative_to(ROOT)} '
                      '(comparison.csv without wall times)',
                      tables['baseline'] == tables['candidate']
                      and tables['baseline'][1] is not None, problems)
    if problems:
        print(f'{len(problems)} checks differ')
        return 1
    print('every check gives the same answer')
    return 0


if __name__ == '__main__':
    sys.exit(main())
