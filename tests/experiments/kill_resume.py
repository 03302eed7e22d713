#!/usr/bin/env python3
"""Kill a run with SIGKILL at random moments, resume it each time, and check that nothing
committed is lost and that the resumed run equals an uninterrupted one byte for byte.

    kill_resume.py CURIOUS WORKDIR --kills K --seed S [--label L] -- EXPLORE_ARGS...

EXPLORE_ARGS are `explore`'s own (for example `--transitions 300 --seed 4`), without --out.
Steps:
  1. the uninterrupted run, WORKDIR/ref;
  2. the same run in WORKDIR/killed, started in the background and killed K times with
     SIGKILL, each time resumed in the background with `explore --resume DIR`, then left to
     finish. The moments of the kills come from a generator seeded with S (printed): for
     each kill a transition count T is drawn (increasing, below 85 % of the run) and a delay
     D of 0-40 ms; the run is killed D after a reader of run.sqlite first sees T committed
     transitions, so kills land anywhere within an action, in the start-up of a resume, and
     always while the process is running (a kill that would come after the process ended
     fails the test rather than being skipped);
  3. after each kill: the committed transitions the reader saw before the kill are all
     still there; every row committed before the previous kill is still there, unchanged
     (all of its columns); the count of rows never decreases;
  4. at the end: the resumed run's `transitions` and `trajectory` rows equal the
     uninterrupted run's (the trajectory's joint vectors bit for bit), and every
     transitions*.csv, rewards*.csv, model*.json and growth*.json is byte-identical.
Prints one line per kill and a summary line `RESULT kills=K lost=N identical=yes|no`; exits
non-zero on any failure.
"""
import argparse
import filecmp
import glob
import os
import random
import signal
import sqlite3
import subprocess
import sys
import time

COLUMNS = "agent, n, state, action, goal, outcome, ending, start_robot_s, duration_s, reward, start_deg, final_deg, events"


def connect(run_dir):
    path = os.path.join(run_dir, "run.sqlite")
    return sqlite3.connect(f"file:{path}?mode=ro", uri=True, timeout=5)


def count_rows(run_dir):
    """Committed transitions as a reader sees them now, or None if not readable yet."""
    if not os.path.exists(os.path.join(run_dir, "run.sqlite")):
        return None
    try:
        con = connect(run_dir)
        try:
            return con.execute("SELECT count(*) FROM transitions").fetchone()[0]
        finally:
            con.close()
    except sqlite3.Error:
        return None  # being created: no schema yet


def rows(run_dir):
    """Every committed transition, {(agent, n): row}."""
    con = connect(run_dir)
    try:
        return {(r[0], r[1]): r for r in con.execute(f"SELECT {COLUMNS} FROM transitions")}
    finally:
        con.close()


def trajectory(run_dir):
    """The trajectory's rows in order, (robot_s, q_deg bytes): compared bit for bit."""
    con = connect(run_dir)
    try:
        return list(con.execute("SELECT robot_s, q_deg FROM trajectory ORDER BY robot_s, rowid"))
    finally:
        con.close()


def asked_rows(run_dir):
    con = connect(run_dir)
    try:
        meta = dict(con.execute("SELECT key, value FROM meta"))
    finally:
        con.close()
    import json
    return int(meta["transitions"]) * len(json.loads(meta["agents"]))


def output_files(run_dir):
    names = []
    for pattern in ("transitions*.csv", "rewards*.csv", "model*.json", "growth*.json"):
        names += [os.path.basename(p) for p in glob.glob(os.path.join(run_dir, pattern))]
    return sorted(names)


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("curious")
    parser.add_argument("workdir")
    parser.add_argument("--kills", type=int, default=3)
    parser.add_argument("--seed", type=int, required=True)
    parser.add_argument("--label", default="run")
    argv = sys.argv[1:]
    split = argv.index("--") if "--" in argv else len(argv)
    args = parser.parse_args(argv[:split])
    explore = argv[split + 1:]
    rng = random.Random(args.seed)
    label = args.label
    failures = []

    def fail(message):
        failures.append(message)
        print(f"FAIL: {label}: {message}", flush=True)

    ref = os.path.join(args.workdir, f"{label}-ref")
    killed = os.path.join(args.workdir, f"{label}-killed")
    print(f"{label}: explore {' '.join(explore)}; {args.kills} kills, kill-time seed {args.seed}", flush=True)

    start = time.monotonic()
    done = subprocess.run([args.curious, "explore", *explore, "--no-progress", "--out", ref],
                          stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    ref_seconds = time.monotonic() - start
    if done.returncode != 0:
        print(f"FAIL: {label}: the uninterrupted run failed: {done.stderr.strip()}")
        return 1
    print(f"{label}: uninterrupted run {ref_seconds:.1f} s", flush=True)

    total = None
    targets = None
    log = open(os.path.join(args.workdir, f"{label}-killed.log"), "w")
    command = [args.curious, "explore", *explore, "--no-progress", "--out", killed]
    previous = {}  # rows after the previous kill
    lost = 0
    kills = 0
    for i in range(args.kills + 1):
        process = subprocess.Popen(command, stdout=log, stderr=log)
        command = [args.curious, "explore", "--resume", killed, "--no-progress"]
        if i == args.kills:  # the last resume runs to the end
            if process.wait() != 0:
                fail(f"the last resume exited {process.returncode} (see {log.name})")
            break
        seen = None
        while True:  # until the reader sees the target count of committed transitions
            if process.poll() is not None:
                break
            seen = count_rows(killed)
            if seen is not None and total is None:
                try:
                    total = asked_rows(killed)
                except (sqlite3.Error, KeyError):
                    seen = None  # being created
                    time.sleep(0.002)
                    continue
                top = max(args.kills + 1, int(total * 0.85))
                targets = sorted(rng.sample(range(1, top), args.kills))
            if seen is not None and seen >= targets[i]:
                break
            time.sleep(0.002)
        delay = rng.uniform(0.0, 0.040)
        time.sleep(delay)
        if process.poll() is not None:
            fail(f"kill {i + 1}: the run had ended (exit {process.returncode}) before the kill; "
                 f"see {log.name}")
            return 1
        # The last count a reader saw before the kill: all of it must survive.
        seen = max(seen or 0, count_rows(killed) or 0)
        process.send_signal(signal.SIGKILL)
        process.wait()
        kills += 1
        after = rows(killed)
        missing = [key for key, row in previous.items() if after.get(key) != row]
        if len(after) < seen:
            fail(f"kill {i + 1}: {seen} transitions committed before the kill, {len(after)} after")
        if missing:
            fail(f"kill {i + 1}: {len(missing)} rows committed before the previous kill are "
                 f"gone or changed, e.g. {missing[:3]}")
        if len(after) < len(previous):
            fail(f"kill {i + 1}: the row count went down from {len(previous)} to {len(after)}")
        lost += max(0, seen - len(after)) + len(missing)
        print(f"{label}: kill {i + 1}: target {targets[i]} + {delay * 1000:.0f} ms, reader saw "
              f"{seen} committed, {len(after)} after the kill (of {total})", flush=True)
        previous = after

    final = rows(killed)
    missing = [key for key, row in previous.items() if final.get(key) != row]
    if missing:
        fail(f"after the last resume: {len(missing)} rows committed before the last kill are "
             f"gone or changed, e.g. {missing[:3]}")
        lost += len(missing)
    reference = rows(ref)
    if final != reference:
        differ = sorted(k for k in set(final) | set(reference) if final.get(k) != reference.get(k))
        fail(f"transitions rows differ from the uninterrupted run's: {len(differ)} rows, "
             f"e.g. {differ[:3]} ({len(final)} rows, the uninterrupted run {len(reference)})")
    samples, reference_samples = trajectory(killed), trajectory(ref)
    identical = True
    if not reference_samples:
        identical = False
        fail("the uninterrupted run recorded no trajectory")
    if samples != reference_samples:
        identical = False
        first = next((i for i, (a, b) in enumerate(zip(samples, reference_samples)) if a != b),
                     min(len(samples), len(reference_samples)))
        fail(f"trajectory rows differ from the uninterrupted run's from row {first} "
             f"({len(samples)} rows, the uninterrupted run {len(reference_samples)})")
    names = output_files(ref)
    if names != output_files(killed):
        identical = False
        fail(f"other files: {names} against {output_files(killed)}")
    for name in names:
        a, b = os.path.join(ref, name), os.path.join(killed, name)
        if not os.path.exists(b) or not filecmp.cmp(a, b, shallow=False):
            identical = False
            fail(f"{name} differs from the uninterrupted run's (cmp {a} {b})")
    identical = identical and final == reference
    print(f"{label}: compared {len(final)} transitions rows, {len(samples)} trajectory rows "
          f"and {len(names)} files: "
          f"{', '.join(names)}", flush=True)
    print(f"RESULT {label}: kills={kills} lost={lost} identical={'yes' if identical else 'no'} "
          f"uninterrupted_s={ref_seconds:.1f} seed={args.seed}", flush=True)
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
