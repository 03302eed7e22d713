"""The Python side of scripts/python_bench.sh: curious.Env stepped with the rule of
bench/environment_benchmark.cc (action = transition mod actions).

    PYTHONPATH=build/python /usr/bin/python3 bench/python_env_bench.py EXPERIMENT N SEED
prints wall seconds per transition and the sum of end states."""

import sys
import time

import curious


def main():
    experiment, transitions, seed = sys.argv[1], int(sys.argv[2]), int(sys.argv[3])
    env = curious.Env(experiment, seed=seed)
    obs, _ = env.reset()
    check = 0
    start = time.perf_counter()
    for n in range(transitions):
        obs, _, _, _, info = env.step(n % obs["num_actions"])
        check += info["next_state"]
    print((time.perf_counter() - start) / transitions, check)


if __name__ == "__main__":
    main()
