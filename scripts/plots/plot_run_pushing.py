#!/usr/bin/env python3
"""Plot the log.csv of a `nanoteleop run` particle_pushing experiment: the tip and particle trajectories in the
sample plane, the push force, the pushing mode and path segment over time, and the felt lateral force at the hand
with the virtual fixture's share.

Usage: plot_run_pushing.py LOG.csv OUT.png
Exit status 3 when matplotlib is missing (the caller reports it as a warning).
"""
import sys

import plot_common

MODES = ["none", "sliding", "rolling", "sticking"]


def main() -> int:
    started = plot_common.start_run_plot(__doc__, sys.argv)
    if isinstance(started, int):
        return started
    plt, rows = started
    col = plot_common.column_reader(rows)

    t = col("time_s")
    fig, axes = plt.subplots(2, 2, figsize=(11, 8), dpi=110)
    ax = axes[0][0]
    ax.plot(col("tip_x_m", 1e9), col("tip_y_m", 1e9), color="tab:blue", linewidth=1, label="tip")
    ax.plot(col("particle_x_m", 1e9), col("particle_y_m", 1e9), color="tab:red", linewidth=2, label="particle")
    ax.plot([float(rows[0]["particle_x_m"]) * 1e9], [float(rows[0]["particle_y_m"]) * 1e9], "o", color="tab:red",
            label="particle start")
    ax.plot([float(rows[-1]["particle_x_m"]) * 1e9], [float(rows[-1]["particle_y_m"]) * 1e9], "s",
            color="tab:red", label="particle end")
    ax.set_xlabel("x (nm)")
    ax.set_ylabel("y (nm)")
    ax.set_aspect("equal", adjustable="datalim")
    ax.set_title("Trajectories in the sample plane")
    ax.legend(fontsize=8)
    ax = axes[0][1]
    ax.plot(t, col("push_force_N", 1e9), color="tab:green", linewidth=1)
    ax.set_xlabel("time (s)")
    ax.set_ylabel("push force (nN)")
    ax.set_title("Push force at the tip")
    ax = axes[1][0]
    mode_index = [MODES.index(r["pushing_mode"]) if r["pushing_mode"] in MODES else 0 for r in rows]
    ax.step(t, mode_index, where="post", color="tab:purple", linewidth=1, label="mode")
    ax.step(t, [int(r["segment"]) for r in rows], where="post", color="tab:gray", linewidth=1, linestyle="--",
            label="segment")
    ax.set_yticks(range(-1, len(MODES)))
    ax.set_yticklabels(["-1"] + [f"{i}: {m}" for i, m in enumerate(MODES)], fontsize=8)
    ax.set_xlabel("time (s)")
    ax.set_title("Pushing mode and path segment")
    ax.legend(fontsize=8)
    ax = axes[1][1]
    ax.plot(t, col("master_force_x_N"), color="tab:red", linewidth=1, label="felt force x")
    ax.plot(t, col("master_force_y_N"), color="tab:orange", linewidth=1, label="felt force y")
    ax.plot(t, col("fixture_force_x_N"), color="tab:blue", linewidth=1, linestyle="--", label="fixture x")
    ax.plot(t, col("fixture_force_y_N"), color="tab:cyan", linewidth=1, linestyle="--", label="fixture y")
    ax.set_xlabel("time (s)")
    ax.set_ylabel("force at the hand (N)")
    ax.set_title("Felt lateral force and the fixture's share")
    ax.legend(fontsize=8)
    for row in axes:
        for a in row:
            a.grid(True, alpha=0.3)
    fig.tight_layout()
    fig.savefig(sys.argv[2])
    return 0


if __name__ == "__main__":
    sys.exit(main())
