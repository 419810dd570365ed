#!/usr/bin/env python3
"""End-to-end reliability checks of `dem run` (docs/reliability.md, section DEM runs).

    reliability_test.py DEM kill-restart SCENE KILLS CHECKPOINT_EVERY SNAPSHOT_EVERY
                                                       SIGKILLs at random times, restarts
    reliability_test.py DEM concurrent SCENE           two runs into one output directory
    reliability_test.py DEM full-disk-tmpfs SCENE      outputs on small tmpfs mounts
    reliability_test.py DEM full-disk-streams          each output stream on /dev/full
    reliability_test.py DEM corrupt-files SCENE        a flipped bit in a state, a checkpoint
    reliability_test.py DEM memory                     a scene too large for the memory
    reliability_test.py DEM interrupt STEPS            SIGKILL, SIGINT, SIGTERM at random times
                                                       during a run of STEPS steps

Run from the tests' build directory (the scenes' relative paths start there). Exits 0 on
success, 1 on failure, 77 when the case cannot run here (CTest SKIP_RETURN_CODE).
"""

import os
import random
import resource
import shutil
import signal
import subprocess
import sys
import time

SKIP = 77


def fail(message):
    print(f"FAIL: {message}", flush=True)
    sys.exit(1)


def with_output_keys(scene_path, keys):
    """The scene's text with `keys` added to its [output] section (made if missing)."""
    text = open(scene_path).read()
    if "[output]\n" in text:
        return text.replace("[output]\n", "[output]\n" + keys, 1)
    return "[output]\n" + keys + text


def run(dem, args, **kwargs):
    return subprocess.run([dem, "run", *args], capture_output=True, text=True, **kwargs)


def output_files(directory):
    """Relative paths of the files a run's outputs are compared on (not its lock or checkpoint)."""
    found = []
    for root, _, files in os.walk(directory):
        for name in files:
            rel = os.path.relpath(os.path.join(root, name), directory)
            if rel not in ("run.lock", "checkpoint.state"):
                found.append(rel)
    return sorted(found)


def compare_outputs(reference, other):
    ref_files, other_files = output_files(reference), output_files(other)
    if ref_files != other_files:
        fail(f"file lists differ: {ref_files} against {other_files}")
    for rel in ref_files:
        with open(os.path.join(reference, rel), "rb") as a, open(os.path.join(other, rel), "rb") as b:
            if a.read() != b.read():
                fail(f"{rel} differs from the uninterrupted run's")
    return ref_files


def fresh_dir(path):
    shutil.rmtree(path, ignore_errors=True)
    os.makedirs(path)
    return path


def kill_restart(dem, scene_path, kills, checkpoint_every, snapshot_every):
    """SIGKILL runs `kills` times at random moments (half of them as soon as a checkpoint is
    being written), restart each from its checkpoint until it ends, and compare every output
    file byte for byte with an uninterrupted run's. A run that ends before all kills are spent
    is compared, and a new one is started for the kills left: how many kills one run takes
    depends on the machine's speed, what each must give does not."""
    name = os.path.splitext(os.path.basename(scene_path))[0]
    work = fresh_dir(f"reliability_kill_{name}")
    scene = os.path.join(work, "scene.toml")
    with open(scene, "w") as f:
        f.write(with_output_keys(scene_path, f"checkpoint_every = {checkpoint_every}\n"
                                             f"snapshot_every = {snapshot_every}\n"))
    reference = os.path.join(work, "reference")
    t0 = time.monotonic()
    r = run(dem, [scene, "--output", reference, "--quiet", "-j1"])
    duration = time.monotonic() - t0
    if r.returncode != 0:
        fail(f"uninterrupted run failed ({r.returncode}): {r.stderr}")
    # The fixed cost of a start (scene, table, state), paid again by every restart: a kill is
    # due at a random moment of the work after it.
    t0 = time.monotonic()
    r = run(dem, [scene, "--output", os.path.join(work, "one_step"), "--quiet", "-j1",
                  "--stop-after", "1"])
    startup = min(time.monotonic() - t0, duration)
    if r.returncode != 0:
        fail(f"a one-step run failed ({r.returncode}): {r.stderr}")
    seed = int(os.environ.get("RELIABILITY_SEED", random.SystemRandom().randrange(1 << 30)))
    rng = random.Random(seed)
    print(f"{name}: uninterrupted run {duration:.2f} s; seed {seed} (RELIABILITY_SEED)", flush=True)
    killed = during_checkpoint = resumed = runs = 0
    files = []
    while killed < kills and runs < kills:
        runs += 1
        out = os.path.join(work, f"killed{runs}")
        checkpoint = os.path.join(out, "checkpoint.state")
        ended = False
        while not ended:
            args = [scene, "--output", out, "--quiet", "-j1"]
            if os.path.exists(checkpoint):
                args += ["--restart", checkpoint]
            p = subprocess.Popen([dem, "run", *args], stdout=subprocess.DEVNULL,
                                 stderr=subprocess.PIPE)
            if killed < kills:
                deadline = (time.monotonic() + startup +
                            rng.uniform(0.05, 0.9) * (duration - startup) / 2)
                at_checkpoint = killed % 2 == 1
                while time.monotonic() < deadline and p.poll() is None:
                    if at_checkpoint and os.path.exists(checkpoint + ".tmp"):
                        during_checkpoint += 1
                        break
                    time.sleep(0.0005 if at_checkpoint else 0.002)
                if p.poll() is None:
                    p.send_signal(signal.SIGKILL)
                    killed += 1
                    resumed += "--restart" in args
            p.wait()
            err = p.stderr.read().decode()
            p.stderr.close()
            if p.returncode not in (0, -signal.SIGKILL):
                fail(f"a run exited with {p.returncode}: {err}")
            ended = p.returncode == 0
        files = compare_outputs(reference, out)
    print(f"{name}: {killed} kills ({during_checkpoint} while a checkpoint was written, "
          f"{resumed} of a resumed run) over {runs} runs", flush=True)
    if killed < kills:
        fail(f"only {killed} of {kills} kills in {runs} runs: the runs end too soon")
    if resumed < 1:
        fail("no killed run had been resumed from a checkpoint")
    print(f"{name}: {len(files)} files identical in each run: {', '.join(files)}")
    shutil.rmtree(work)


def concurrent(dem, scene_path):
    """A second run into the output directory of a running one is refused, naming the
    directory and the first run's PID; the first run is unaffected."""
    work = fresh_dir("reliability_concurrent")
    out = os.path.join(work, "out")
    first = subprocess.Popen([dem, "run", scene_path, "--output", out, "--quiet", "-j1"],
                             stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    lock = os.path.join(out, "run.lock")
    deadline = time.monotonic() + 30
    while time.monotonic() < deadline:
        if os.path.exists(lock) and open(lock).read().strip() == str(first.pid):
            break
        time.sleep(0.002)
    else:
        fail("the first run did not write its PID into run.lock")
    second = run(dem, [scene_path, "--output", out, "--quiet", "-j1"], timeout=30)
    if first.poll() is not None:
        fail("the first run ended before the second started: the test proves nothing")
    if second.returncode == 0:
        fail("the second run into the same output directory was accepted")
    for needed in (out, f"PID {first.pid}", "in use by another dem run"):
        if needed not in second.stderr:
            fail(f"the refusal does not say '{needed}': {second.stderr}")
    first.wait()
    err = first.stderr.read()
    if first.returncode != 0:
        fail(f"the first run failed ({first.returncode}): {err}")
    rows = open(os.path.join(out, "series.csv")).read().splitlines()
    width = len(rows[0].split(","))
    steps = [float(line.split(",")[0]) for line in rows[1:]]
    if any(len(line.split(",")) != width for line in rows) or steps != sorted(set(steps)):
        fail("the first run's series.csv is not a clean single series")
    print(f"refused with exit {second.returncode}: {second.stderr.strip()}")
    shutil.rmtree(work)


def short_scene(path, extra=""):
    """A 250-sphere scene of a few hundred steps with every kind of output."""
    with open(path, "w") as f:
        f.write("[sample]\ncount = 250\nseed = 5\n[numerics]\ntime_step_factor = 0.3\n"
                "[output]\nseries_every = 10\nsnapshot_every = 100\ncheckpoint_every = 100\n"
                "progress_seconds = 0\n" + extra +
                "[[stage]]\ntype = \"compress\"\npressure = 10e3\nmax_steps = 300\n"
                "[[stage]]\ntype = \"save\"\nfile = \"prep.state\"\n")


def expect_write_error(result, name, where):
    if result.returncode != 1:
        fail(f"{where}: exit {result.returncode} (expected 1); stderr: {result.stderr}")
    if "No space left on device" not in result.stderr or name not in result.stderr:
        fail(f"{where}: the error does not name {name} and the OS error: {result.stderr}")


def full_disk_streams(dem):
    """Each output stream in turn on /dev/full (every write fails with ENOSPC): the run exits 1,
    naming the file and the OS error."""
    work = fresh_dir("reliability_streams")
    scene = os.path.join(work, "short.toml")
    short_scene(scene)
    # series.csv is opened directly; whole files are written to NAME.tmp and renamed.
    for target in ("series.csv", "snapshots/particles_00000.vtu", "snapshots/box_00001.vtu",
                   "snapshots.pvd", "checkpoint.state", "prep.state", "final.state"):
        out = fresh_dir(os.path.join(work, "out"))
        os.makedirs(os.path.join(out, "snapshots"))
        link = target if target == "series.csv" else target + ".tmp"
        os.symlink("/dev/full", os.path.join(out, link))
        r = run(dem, [scene, "--output", out, "--quiet", "-j1"])
        expect_write_error(r, os.path.join(out, target), target)
        print(f"{target}: {r.stderr.strip()}")
    shutil.rmtree(work)


def full_disk_tmpfs(dem, scene_path):
    """The output directory on tmpfs mounts too small for the run (in a private mount
    namespace): the run exits 1 naming the file it could not write, never 0."""
    if os.environ.get("RELIABILITY_IN_NAMESPACE") != "1":
        if shutil.which("unshare") is None or subprocess.run(
                ["unshare", "-m", "true"], capture_output=True).returncode != 0:
            print("SKIP: cannot make a private mount namespace (unshare -m) here")
            sys.exit(SKIP)
        env = dict(os.environ, RELIABILITY_IN_NAMESPACE="1")
        r = subprocess.run(["unshare", "-m", "--propagation", "private", sys.executable,
                            os.path.abspath(__file__), dem, "full-disk-tmpfs", scene_path], env=env)
        sys.exit(r.returncode)
    work = fresh_dir("reliability_tmpfs")
    scene = os.path.join(work, "scene.toml")
    with open(scene, "w") as f:
        f.write(with_output_keys(scene_path, "snapshot_every = 5000\ncheckpoint_every = 2000\n"))
    mount = os.path.join(work, "mnt")
    os.makedirs(mount)
    for kib in (8, 40, 120, 300):
        r = subprocess.run(["mount", "-t", "tmpfs", "-o", f"size={kib}k", "tmpfs", mount],
                           capture_output=True, text=True)
        if r.returncode != 0:
            print(f"SKIP: cannot mount a tmpfs here: {r.stderr.strip()}")
            sys.exit(SKIP)
        try:
            out = os.path.join(mount, "out")
            r = run(dem, [scene, "--output", out, "--quiet", "-j1"])
            expect_write_error(r, out, f"{kib} KiB tmpfs")
            print(f"{kib} KiB: {r.stderr.strip().splitlines()[-1]}")
        finally:
            subprocess.run(["umount", mount], check=True)
    shutil.rmtree(work)


def flip_bit(path, offset, bit):
    with open(path, "r+b") as f:
        f.seek(offset)
        byte = f.read(1)[0]
        f.seek(offset)
        f.write(bytes([byte ^ (1 << bit)]))


def corrupt_files(dem, scene_path):
    """A state file and a checkpoint with one flipped bit are refused, naming the file."""
    work = fresh_dir("reliability_corrupt")
    scene = os.path.join(work, "short.toml")
    short_scene(scene)
    out = os.path.join(work, "out")
    r = run(dem, [scene, "--output", out, "--quiet", "-j1", "--stop-after", "150"])
    if r.returncode != 0:
        fail(f"the short run failed: {r.stderr}")
    checkpoint = os.path.join(out, "checkpoint.state")
    flip_bit(checkpoint, os.path.getsize(checkpoint) // 3, 5)
    r = run(dem, [scene, "--output", out, "--quiet", "-j1", "--restart", checkpoint])
    if r.returncode != 1 or checkpoint not in r.stderr or "checksum mismatch" not in r.stderr:
        fail(f"a corrupt checkpoint: exit {r.returncode}: {r.stderr}")
    print(r.stderr.strip())
    state = os.path.join(work, "corrupt.state")
    shutil.copy(scene_path, state)
    flip_bit(state, os.path.getsize(state) // 2, 1)
    with open(scene, "w") as f:
        f.write(f"[sample]\nstate = \"{state}\"\n[[stage]]\ntype = \"save\"\nfile = \"x.state\"\n")
    r = run(dem, [scene, "--output", out, "--quiet"])
    if r.returncode != 1 or state not in r.stderr or "checksum mismatch" not in r.stderr:
        fail(f"a corrupt state: exit {r.returncode}: {r.stderr}")
    print(r.stderr.strip())
    shutil.rmtree(work)


def memory(dem):
    """A scene too large for the memory is refused at once, with the estimate and the available
    amount; --ignore-memory-check lets it allocate (and fail, under a small address space)."""
    work = fresh_dir("reliability_memory")
    scene = os.path.join(work, "huge.toml")

    def write(count):
        with open(scene, "w") as f:
            f.write(f"[sample]\ncount = {count}\n[[stage]]\ntype = \"save\"\nfile = \"x.state\"\n")

    def limit_address_space():
        return lambda: resource.setrlimit(resource.RLIMIT_AS, (512 << 20, 512 << 20))

    out = os.path.join(work, "out")
    write(100000000)
    t0 = time.monotonic()
    r = run(dem, [scene, "--output", out, "--quiet"], timeout=60)
    elapsed = time.monotonic() - t0
    for needed in ("needs about", "GB available", "100000000 spheres", "--ignore-memory-check"):
        if needed not in r.stderr:
            fail(f"1e8 spheres: the refusal lacks '{needed}' (exit {r.returncode}): {r.stderr}")
    if r.returncode != 1 or elapsed > 10:
        fail(f"1e8 spheres: exit {r.returncode} after {elapsed:.1f} s")
    print(f"refused in {elapsed:.2f} s: {r.stderr.strip()}")
    if os.environ.get("PENDULAR_SANITIZED") == "1":
        print("the address-space limit cases are left out: AddressSanitizer maps its shadow "
              "memory beyond any ulimit -v")
        return
    # Under a 512 MiB address space, whatever the machine's memory: 2e7 spheres do not fit.
    write(20000000)
    r = run(dem, [scene, "--output", out, "--quiet"], timeout=60, preexec_fn=limit_address_space())
    if r.returncode != 1 or "address-space limit" not in r.stderr:
        fail(f"2e7 spheres under ulimit -v 512 MiB: exit {r.returncode}: {r.stderr}")
    r = run(dem, [scene, "--output", out, "--quiet", "--ignore-memory-check"], timeout=60,
            preexec_fn=limit_address_space())
    if r.returncode != 1 or "out of memory" not in r.stderr or "needs about" in r.stderr:
        fail(f"--ignore-memory-check did not skip the check: exit {r.returncode}: {r.stderr}")
    print(f"with --ignore-memory-check: {r.stderr.strip()}")
    shutil.rmtree(work)


def whole_rows(path, where):
    """The number of data rows of the series `path`; fails unless every line ends with a newline
    and has the header's field count."""
    data = open(path, "rb").read()
    if not data.endswith(b"\n"):
        fail(f"{where}: series.csv ends inside a row: ...{data[-60:]!r}")
    lines = data.decode().split("\n")[:-1]
    width = len(lines[0].split(","))
    for k, line in enumerate(lines):
        if len(line.split(",")) != width:
            fail(f"{where}: line {k + 1} of series.csv has {len(line.split(','))} fields, "
                 f"the header {width}")
    return len(lines) - 1


def wait_stopped(pid, timeout=30.0):
    """Waits until process `pid` is stopped (state T in /proc/PID/stat)."""
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        with open(f"/proc/{pid}/stat") as f:
            state = f.read().rsplit(")", 1)[1].split()[0]
        if state in ("T", "t"):
            return
        time.sleep(0.0005)
    fail(f"process {pid} did not stop within {timeout} s of SIGSTOP")


def interrupt(dem, steps):
    """8 spheres loaded for `steps` steps, a series row every 50 (megabytes of rows a second),
    no checkpoints of the scene's own. Killed at random moments by SIGKILL (between two system
    calls), series.csv holds whole rows; stopped by SIGINT or SIGTERM, the run writes a checkpoint, says so and exits
    with 128 + the signal, its series holds whole rows, and the restart from that checkpoint ends
    with the uninterrupted run's series, byte for byte."""
    work = fresh_dir("reliability_interrupt")
    scene = os.path.join(work, "long.toml")
    with open(scene, "w") as f:
        f.write("[sample]\ncount = 8\nseed = 3\n[output]\nprogress_seconds = 0\n"
                "snapshots = false\nseries_every = 50\n[[stage]]\ntype = \"load\"\nR = 1.0\n"
                f"strain_rate = 1e-3\ntarget_strain = 0.5\nmax_steps = {steps}\n")
    reference = os.path.join(work, "reference")
    t0 = time.monotonic()
    r = run(dem, [scene, "--output", reference, "--quiet", "-j1"])
    duration = time.monotonic() - t0
    if r.returncode not in (0, 3):
        fail(f"uninterrupted run failed ({r.returncode}): {r.stderr}")
    rows = whole_rows(os.path.join(reference, "series.csv"), "uninterrupted run")
    reference_bytes = os.path.getsize(os.path.join(reference, "series.csv"))
    seed = int(os.environ.get("RELIABILITY_SEED", random.SystemRandom().randrange(1 << 30)))
    rng = random.Random(seed)
    print(f"uninterrupted run: {duration:.2f} s, {rows} rows; seed {seed} (RELIABILITY_SEED)",
          flush=True)
    cases = [signal.SIGKILL] * 4 + [signal.SIGINT, signal.SIGTERM] * 2
    for k, sig in enumerate(cases):
        out = os.path.join(work, f"run{k}")
        # (SIGINT at its default: a harness may run its tests with it ignored)
        p = subprocess.Popen([dem, "run", scene, "--output", out, "--quiet", "-j1"],
                             stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True,
                             preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL))
        series = os.path.join(out, "series.csv")
        # The signal is due at a random point of the run, once its series holds that share of
        # the uninterrupted run's (a point of the run, not of the clock: a loaded machine only
        # delays it).
        due = rng.uniform(0.05, 0.6) * reference_bytes
        while p.poll() is None and not (os.path.exists(series) and os.path.getsize(series) >= due):
            time.sleep(0.001)
        if p.poll() is not None:
            fail(f"{sig.name}: the run ended before the signal: the test proves nothing")
        if sig == signal.SIGKILL:
            # Stopped first, so that the kill lands between two system calls: a SIGKILL inside
            # a write(2) can end it part-way at a page boundary (docs/reliability.md), which no
            # writer prevents. A SIGSTOP takes effect only when the write returns, so the kill
            # waits for the stop.
            p.send_signal(signal.SIGSTOP)
            wait_stopped(p.pid)
        p.send_signal(sig)
        _, err = p.communicate()
        where = f"{sig.name} after {os.path.getsize(series)} bytes"
        kept = whole_rows(series, where)
        if sig == signal.SIGKILL:
            if p.returncode != -signal.SIGKILL:
                fail(f"{where}: exit {p.returncode}: {err}")
            print(f"{where}: {kept} whole rows", flush=True)
            continue
        checkpoint = os.path.join(out, "checkpoint.state")
        if p.returncode != 128 + sig:
            fail(f"{where}: exit {p.returncode} (expected {128 + sig}): {err}")
        for needed in (f"stopped by {sig.name}", f"--restart {checkpoint}"):
            if needed not in err:
                fail(f"{where}: the message does not say '{needed}': {err}")
        r = run(dem, [scene, "--output", out, "--quiet", "-j1", "--restart", checkpoint])
        if r.returncode not in (0, 3):
            fail(f"{where}: the restart failed ({r.returncode}): {r.stderr}")
        compare_outputs(reference, out)
        print(f"{where}: {kept} whole rows, exit {128 + sig}: {err.strip()}; the restart "
              f"gives the uninterrupted run's files", flush=True)
    shutil.rmtree(work)


def main():
    dem, case, rest = sys.argv[1], sys.argv[2], sys.argv[3:]
    if case == "kill-restart":
        kill_restart(dem, rest[0], int(rest[1]), int(rest[2]), int(rest[3]))
    elif case == "concurrent":
        concurrent(dem, rest[0])
    elif case == "full-disk-tmpfs":
        full_disk_tmpfs(dem, rest[0])
    elif case == "full-disk-streams":
        full_disk_streams(dem)
    elif case == "corrupt-files":
        corrupt_files(dem, rest[0])
    elif case == "memory":
        memory(dem)
    elif case == "interrupt":
        interrupt(dem, int(rest[0]))
    else:
        fail(f"unknown case {case}")


if __name__ == "__main__":
    main()
