# SPDX-License-Identifier: MIT
"""Train the two-wheeler to drive through Gymnasium (docs/gym.md): CMA-ES, from the `cma` package, on
a linear policy, action = tanh(W obs + b), with the episodes of each generation run in worker processes.

    pip install 'ussr[gym]' cma
    python docs/examples/gym_two_wheeler.py              # about 3 minutes on 2 cores
    python docs/examples/gym_two_wheeler.py --quick      # a few seconds (the CI test)

Prints the return of every generation (the sum over an episode of the Eq. 5 reward, the speed of the
centre of mass over each 0.1 s step [m/s]); the return divided by the episode's steps is its mean speed.
Numpy only: no PyTorch.
"""

from __future__ import annotations

import argparse
import time

import numpy as np

import ussr.gym


def policy_action(params: np.ndarray, obs: np.ndarray, n_act: int) -> np.ndarray:
    """The linear policy: params holds W (n_act x n_obs) and then b (n_act)."""
    n_obs = obs.shape[-1]
    w = params[: n_act * n_obs].reshape(n_act, n_obs)
    b = params[n_act * n_obs :]
    return np.tanh(w @ obs + b).astype(np.float32)


def evaluate(envs, policies: list, seed: int) -> list:
    """The return of each policy (a function of the observation), one episode each, as many at a time as
    there are workers (every episode of a generation starts from the same seed: a fair comparison)."""
    n = envs.num_envs
    returns = []
    for start in range(0, len(policies), n):
        batch = policies[start : start + n]
        batch = batch + [batch[-1]] * (n - len(batch))  # fill a short last batch (its returns are dropped)
        obs, _ = envs.reset(seed=[seed] * n)
        total = np.zeros(n)
        done = np.zeros(n, dtype=bool)
        while not done.all():
            actions = np.stack([policy(o) for policy, o in zip(batch, obs)])
            obs, reward, terminated, truncated, _ = envs.step(actions)
            total += np.where(done, 0.0, reward)
            done |= terminated | truncated
        returns += total[: len(policies) - start].tolist()
    return returns


def main(argv=None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--minutes", type=float, default=3.0, help="wall-clock budget (default 3)")
    ap.add_argument("--generations", type=int, default=0, help="stop after this many (default: the budget)")
    ap.add_argument("--popsize", type=int, default=8, help="candidates per generation (default 8)")
    ap.add_argument("--workers", type=int, default=2, help="worker processes (default 2)")
    ap.add_argument("--episode-steps", type=int, default=100, help="0.1 s steps per episode (default 100: 10 s)")
    ap.add_argument("--sigma", type=float, default=0.5, help="CMA-ES initial step size (default 0.5)")
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--save", help="write the final policy's parameters to this .npy file")
    ap.add_argument("--quick", action="store_true", help="2 generations of 2 short episodes (seconds)")
    args = ap.parse_args(argv)
    if args.quick:
        args.generations, args.popsize, args.episode_steps, args.minutes = 2, 2, 10, 1.0

    import cma  # imported here so --help works without it

    def linear(params):
        return lambda obs: policy_action(params, obs, n_act)

    envs = ussr.gym.make_vec("two-wheeler", args.workers, episode_steps=args.episode_steps)
    try:
        n_obs, n_act = envs.single_observation_space.shape[0], envs.single_action_space.shape[0]
        es = cma.CMAEvolutionStrategy(
            np.zeros(n_act * (n_obs + 1)), args.sigma, {"popsize": args.popsize, "seed": args.seed, "verbose": -9}
        )
        print(
            f"two-wheeler: {n_obs} observations, {n_act} joints, {es.N} policy parameters, population "
            f"{args.popsize}, {args.workers} workers, episodes of {args.episode_steps} steps"
        )
        print("gen  best return  mean return  best speed [cm/s]  elapsed [s]", flush=True)
        speed = 100.0 / args.episode_steps  # cm/s per unit of return
        t0 = time.perf_counter()
        gen = 0
        while True:
            gen += 1
            candidates = es.ask()
            returns = evaluate(envs, [linear(p) for p in candidates], args.seed + gen)
            es.tell(candidates, [-r for r in returns])  # cma minimises
            best = max(returns)
            print(
                f"{gen:3d}  {best:11.4f}  {np.mean(returns):11.4f}  {best * speed:17.2f}  "
                f"{time.perf_counter() - t0:11.1f}",
                flush=True,
            )
            if args.generations and gen >= args.generations:
                break
            if not args.generations and time.perf_counter() - t0 > args.minutes * 60:
                break
        final = np.asarray(es.result.xfavorite)
        # on a seed no generation used: the final policy, the bundled car controller's drive (the driver
        # holds, the wheels turn at full speed, opposite ways) and all joints held
        check_seed = 10**6 + args.seed
        car = np.array([0.0, 1.0, -1.0], dtype=np.float32)
        trained, by_car, idle = evaluate(envs, [linear(final), lambda o: car, lambda o: 0 * car], check_seed)
        print(
            f"seed {check_seed}: final policy (the CMA-ES mean) return {trained:.4f} "
            f"({trained * speed:.2f} cm/s), car drive {by_car:.4f} ({by_car * speed:.2f} cm/s), "
            f"joints held {idle:.4f} ({idle * speed:.2f} cm/s)"
        )
        if args.save:
            np.save(args.save, final)
    finally:
        envs.close()


if __name__ == "__main__":
    main()
