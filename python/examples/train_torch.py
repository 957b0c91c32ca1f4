#!/usr/bin/env python3
"""Trains a small PyTorch actor-critic (A2C) on dronerl.VectorEnv: docs/python.md's example.

    PYTHONPATH=build/python python3 python/examples/train_torch.py --steps 100000

The envs step in C++ (same_step autoreset: a timeout bootstraps from info["final_obs"]); the
networks, the observation normaliser and the update are plain PyTorch and numpy. It prints one
line per --log-every env steps and a JSON summary at the end. --check (the test's mode) fails
unless the losses stayed finite and episodes finished. Exits 77, saying why, where PyTorch
(Debian's python3-torch) is not installed.
"""

import argparse
import json
import sys
import time

import numpy as np

try:
    import torch
    from torch import nn
except ImportError:
    print("skipped: PyTorch is not installed (apt-get install python3-torch, or "
          "DRONERL_WITH_TORCH=1 bash deploy/install-deps.sh)")
    sys.exit(77)

import dronerl


class RunningNorm:
    """Running mean and variance of observations (as SB3's VecNormalize), clipped to +-10."""

    def __init__(self, size):
        self.mean, self.var, self.count = np.zeros(size), np.ones(size), 1e-4

    def update(self, x):
        batch_mean, batch_var, n = x.mean(0), x.var(0), len(x)
        delta, total = batch_mean - self.mean, self.count + n
        self.mean = self.mean + delta * n / total
        self.var = (self.var * self.count + batch_var * n + delta**2 * self.count * n / total) / total
        self.count = total

    def __call__(self, x):
        return np.clip((x - self.mean) / np.sqrt(self.var + 1e-8), -10, 10).astype(np.float32)


def mlp(sizes):
    layers = []
    for a, b in zip(sizes[:-1], sizes[1:]):
        layers += [nn.Linear(a, b), nn.Tanh()]
    return nn.Sequential(*layers[:-1])


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--steps", type=int, default=100_000, help="env steps to train")
    p.add_argument("--envs", type=int, default=32)
    p.add_argument("--n-steps", type=int, default=8, help="steps per env per update")
    p.add_argument("--config", default="configs/default.yaml")
    p.add_argument("--lr", type=float, default=7e-4)
    p.add_argument("--gamma", type=float, default=0.99)
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--log-every", type=int, default=20_000)
    p.add_argument("--check", action="store_true", help="fail unless training really ran")
    args = p.parse_args()

    torch.manual_seed(args.seed)
    torch.set_num_threads(1)
    envs = dronerl.VectorEnv(args.envs, config=args.config, autoreset_mode="same_step")
    obs_size, n_actions = envs.single_observation_space.shape[0], envs.single_action_space.n
    actor, critic = mlp([obs_size, 64, 64, n_actions]), mlp([obs_size, 64, 64, 1])
    optimizer = torch.optim.Adam(list(actor.parameters()) + list(critic.parameters()), lr=args.lr)
    norm = RunningNorm(obs_size)

    obs, _ = envs.reset(seed=args.seed)
    steps, updates, start = 0, 0, time.monotonic()
    returns, outcomes, losses = [], [], []
    next_log = args.log_every
    while steps < args.steps:
        norm.update(obs)
        batch_obs, batch_actions, batch_rewards, batch_done, batch_boot = [], [], [], [], []
        for _ in range(args.n_steps):
            x = torch.from_numpy(norm(obs))
            with torch.no_grad():
                actions = torch.distributions.Categorical(logits=actor(x)).sample()
            next_obs, rewards, terminated, truncated, info = envs.step(actions.numpy())
            # A timeout is a truncation: bootstrap from the ended episode's last observation.
            boot = np.zeros(args.envs, dtype=np.float32)
            if truncated.any():
                with torch.no_grad():
                    v = critic(torch.from_numpy(norm(info["final_obs"]))).squeeze(1).numpy()
                boot[truncated] = args.gamma * v[truncated]
            batch_obs.append(x)
            batch_actions.append(actions)
            batch_rewards.append(torch.from_numpy(rewards + boot))
            batch_done.append(torch.from_numpy((terminated | truncated).astype(np.float32)))
            ended = info["_outcome"]
            returns += info["episode_return"][ended].tolist()
            outcomes += [dronerl.OUTCOMES[c] for c in info["outcome"][ended]]
            obs = next_obs
            steps += args.envs
        with torch.no_grad():
            ret = critic(torch.from_numpy(norm(obs))).squeeze(1)
        targets = []
        for r, d in zip(reversed(batch_rewards), reversed(batch_done)):
            ret = r + args.gamma * ret * (1 - d)
            targets.append(ret)
        targets = torch.stack(targets[::-1]).reshape(-1)
        x = torch.cat(batch_obs)
        values = critic(x).squeeze(1)
        dist = torch.distributions.Categorical(logits=actor(x))
        advantages = (targets - values).detach()
        loss = (-(dist.log_prob(torch.cat(batch_actions)) * advantages).mean()
                + 0.5 * (targets - values).pow(2).mean() - 0.01 * dist.entropy().mean())
        optimizer.zero_grad()
        loss.backward()
        nn.utils.clip_grad_norm_(list(actor.parameters()) + list(critic.parameters()), 0.5)
        optimizer.step()
        losses.append(loss.item())
        updates += 1
        if steps >= next_log or steps >= args.steps:
            next_log += args.log_every
            recent = outcomes[-200:]
            print(f"steps {steps:>8}  {steps / (time.monotonic() - start):8.0f} steps/s  "
                  f"episodes {len(outcomes):>5}  mean return (last 200) "
                  f"{np.mean(returns[-200:]) if returns else float('nan'):7.2f}  reached "
                  f"{recent.count('reached') / max(1, len(recent)):.1%}", flush=True)

    summary = {"env_steps": steps, "updates": updates, "episodes": len(outcomes),
               "wall_s": round(time.monotonic() - start, 2),
               "mean_return_last_200": float(np.mean(returns[-200:])) if returns else None,
               "reached_last_200": recent.count("reached") / max(1, len(recent)),
               "final_loss": losses[-1]}
    print(json.dumps(summary))
    if args.check:
        assert all(np.isfinite(losses)), "a loss was not finite"
        assert outcomes, "no episode finished"
        assert steps >= args.steps
    return 0


if __name__ == "__main__":
    sys.exit(main())
