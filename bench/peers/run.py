#!/usr/bin/env python3
"""The peers benchmark: dem, LAMMPS and Yade on one dem packing (bench/peers/README.md).

    python3 bench/peers/run.py STATE [--build build] [--steps 5000] [--repetitions 3]
        [--threads 1 2] [--engines dem lammps yade] [--yade-repetitions N] [--work DIR]

STATE is a dry dem state, e.g. the dense A preparation of the paper (20,000 spheres at
11.1 kPa): dem run dem/scenes/paper/prepare_dense_A.toml --output runs/paper/dense_A
writes runs/paper/dense_A/final.state. The script exports it (dem export), then runs each engine
at each thread (rank) count, alternating the engines, `--repetitions` times, and prints one
table of the medians. Not a test: it takes minutes and its figures depend on the machine.
"""

import argparse
import math
import os
import re
import statistics
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))


def run(cmd, cwd=None, env=None):
    out = subprocess.run(cmd, cwd=cwd, env=env, capture_output=True, text=True)
    if out.returncode != 0:
        sys.exit('peers: %s failed (%d):\n%s%s' % (' '.join(cmd), out.returncode, out.stdout,
                                                   out.stderr))
    return out.stdout


def key_values(text):
    values = {}
    for line in text.splitlines():
        parts = line.split()
        if len(parts) == 2 and re.fullmatch(r'[a-z_]+', parts[0]):
            values[parts[0]] = parts[1]
    return values


def damping_gamma(setup_file, data_file, local_damping):
    """fix viscous gamma (kg/s) standing in for Cundall's local damping `local_damping`: the
    viscous ratio 2 alpha / pi (the same energy loss per cycle of a harmonic oscillator) of the
    mean sphere on one contact of stiffness k_n: gamma = 2 zeta sqrt(k_n m)."""
    kn = None
    for line in open(setup_file):
        if line.startswith('pair_style gran/hooke/history'):
            kn = float(line.split()[2])
    masses, section = [], None
    for line in open(data_file):
        s = line.split()
        if not s:
            continue
        if s[0] in ('Atoms', 'Velocities'):
            section = s[0]
            continue
        if section == 'Atoms' and len(s) >= 7:
            d, rho = float(s[2]), float(s[3])
            masses.append(rho * math.pi / 6.0 * d ** 3)
    zeta = 2.0 * local_damping / math.pi
    return 2.0 * zeta * math.sqrt(kn * statistics.mean(masses))


def run_dem(args, state, threads):
    out = run([os.path.join(args.build, 'bench', 'peers', 'dem_peers'), state, '--threads',
               str(threads), '--steps', str(args.steps), '--walls', 'fixed'])
    return key_values(out)


def run_lammps(args, work, ranks, gamma):
    env = dict(os.environ, OMPI_ALLOW_RUN_AS_ROOT='1', OMPI_ALLOW_RUN_AS_ROOT_CONFIRM='1')
    out = run(['mpirun', '--bind-to', 'none', '-np', str(ranks), 'lmp', '-in',
               os.path.join(HERE, 'lammps_peers.in'), '-var', 'setup', 'packing.in', '-var',
               'data', 'packing.data', '-var', 'steps', str(args.steps), '-var', 'gamma',
               repr(gamma), '-log', 'none', '-screen', 'lammps_screen.txt'], cwd=work, env=env)
    text = open(os.path.join(work, 'lammps_screen.txt')).read() + out
    r = {'threads': str(ranks)}
    m = re.search(r'Loop time of (\S+) on (\d+) procs for (\d+) steps with (\d+) atoms', text)
    seconds, atoms = float(m.group(1)), int(m.group(4))
    r['seconds'] = m.group(1)
    r['mps'] = '%.4f' % (atoms * args.steps / seconds / 1e6)
    thermo = re.findall(r'^\s*(\d+)\s+(\d+)\s+(\S+)\s+(\S+)\s*$', text, re.M)
    start = [t for t in thermo if int(t[0]) == 0][0]
    end = [t for t in thermo if int(t[0]) == args.steps][-1]
    r['contacts_start'], r['pressure_start'] = start[1], start[2]
    r['contacts_end'], r['pressure_end'] = end[1], end[2]
    r['max_displacement'] = end[3]
    r['rebuilds'] = re.search(r'Neighbor list builds = (\d+)', text).group(1)
    r['dangerous'] = re.search(r'Dangerous builds = (\d+)', text).group(1)
    return r


def run_yade(args, work, threads):
    out = run(['yade', '-n', '-x', '-j', str(threads), os.path.join(HERE, 'yade_peers.py'),
               'spheres.py', str(args.steps)], cwd=work)
    return key_values(out)


def main():
    p = argparse.ArgumentParser(description=__doc__.split('\n')[0])
    p.add_argument('state', help='dry dem state file (e.g. runs/paper/dense_A/final.state)')
    p.add_argument('--build', default='build', help='build directory (dem, dem_peers)')
    p.add_argument('--steps', type=int, default=5000)
    p.add_argument('--repetitions', type=int, default=3)
    p.add_argument('--threads', type=int, nargs='+', default=[1, 2])
    p.add_argument('--engines', nargs='+', default=['dem', 'lammps', 'yade'],
                   choices=['dem', 'lammps', 'yade'])
    p.add_argument('--yade-repetitions', type=int,
                   help='repetitions of Yade, the slowest (default: --repetitions)')
    p.add_argument('--damping', type=float, default=0.05,
                   help="Cundall local damping of dem and Yade (the state's scene: 0.05)")
    p.add_argument('--work', help='directory for the exported files (default: a temporary one)')
    args = p.parse_args()
    if args.steps < 1 or args.repetitions < 1:
        sys.exit('peers: --steps and --repetitions must be >= 1')
    state = os.path.abspath(args.state)
    if not os.path.isfile(state):
        sys.exit('peers: no state file %s' % state)
    args.build = os.path.abspath(args.build)
    work = args.work or tempfile.mkdtemp(prefix='peers_')
    os.makedirs(work, exist_ok=True)
    dem = os.path.join(args.build, 'dem', 'dem')
    run([dem, 'export', state, '--format', 'lammps', '-o', os.path.join(work, 'packing.data')])
    run([dem, 'export', state, '--format', 'yade', '-o', os.path.join(work, 'spheres.txt')])
    gamma = damping_gamma(os.path.join(work, 'packing.in'), os.path.join(work, 'packing.data'),
                          args.damping)

    yade_repetitions = (args.repetitions if args.yade_repetitions is None else
                        args.yade_repetitions)
    results = {}  # (engine, threads) -> list of runs
    for rep in range(args.repetitions):
        for threads in args.threads:
            # The engines in turn, their order rotated per repetition (the machine drifts).
            order = args.engines[rep % len(args.engines):] + args.engines[:rep % len(args.engines)]
            for engine in order:
                if engine == 'yade' and rep >= yade_repetitions:
                    continue
                if engine == 'dem':
                    r = run_dem(args, state, threads)
                elif engine == 'lammps':
                    r = run_lammps(args, work, threads, gamma)
                else:
                    r = run_yade(args, work, threads)
                results.setdefault((engine, threads), []).append(r)
                print('# repetition %d, %s, %d: %s' % (rep + 1, engine, threads, ' '.join(
                    '%s=%s' % kv for kv in sorted(r.items()))), flush=True)

    def median(engine, threads, key):
        runs = results.get((engine, threads), [])
        return statistics.median(float(r[key]) for r in runs) if runs else float('nan')

    t1, t2 = args.threads[0], args.threads[-1]
    print()
    print('%s, %d steps, medians of %d repetitions (Yade: %d); fix viscous gamma = %.4g kg/s' %
          (state, args.steps, args.repetitions, min(yade_repetitions, args.repetitions), gamma))
    print()
    print('| engine | M p-steps/s, %d | %d | %d-vs-%d | contacts start / end | '
          'pressure start / end (Pa) | rebuilds | largest displacement (m) |' % (t1, t2, t2, t1))
    print('| --- | --- | --- | --- | --- | --- | --- | --- |')
    for engine in args.engines:
        a, b = median(engine, t1, 'mps'), median(engine, t2, 'mps')
        r = results[(engine, t1)][0]
        rebuilds = '/'.join('%g' % median(engine, t, 'rebuilds') for t in args.threads)
        moved = float(r.get('max_displacement', 'nan'))
        if 'max_displacement_rattlers' in r:
            moved = max(moved, float(r['max_displacement_rattlers']))
        print('| %s | %.2f | %.2f | %.2fx | %s / %s | %.5g / %.5g | %s | %.3g |' %
              (engine, a, b, b / a, r['contacts_start'], r['contacts_end'],
               float(r['pressure_start']), float(r['pressure_end']), rebuilds, moved))
    if 'dem' in args.engines:
        print()
        for other in args.engines:
            if other == 'dem':
                continue
            print('dem / %s: %s' % (other, ', '.join(
                '%.2fx at %d' % (median('dem', t, 'mps') / median(other, t, 'mps'), t)
                for t in args.threads)))
    print('\n(contacts and pressure: the sphere-sphere contacts and their virial pressure, '
          'first repetition at %d; rebuilds: medians at %s)' %
          (t1, ', '.join(str(t) for t in args.threads)))


if __name__ == '__main__':
    main()
