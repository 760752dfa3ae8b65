#!/usr/bin/env python3
"""Plot the log.csv of a `nanoteleop run` teleoperation experiment (z axis): the felt force against the scaled
tip force over time, position tracking (master scaled vs slave), the force–distance curve seen at the slave,
and the observed energy of the passivity observer.

Usage: plot_run_teleop.py LOG.csv OUT.png [FORCE_SCALE]
Exit status 3 when matplotlib is missing (the caller reports it as a warning).
"""
import sys

import plot_common


def main() -> int:
    started = plot_common.start_run_plot(__doc__, sys.argv, (3, 4))
    if isinstance(started, int):
        return started
    plt, rows = started
    force_scale = float(sys.argv[3]) if len(sys.argv) == 4 else 1e8
    col = plot_common.column_reader(rows)

    t = col("time_s")
    fig, axes = plt.subplots(2, 2, figsize=(11, 7.5), dpi=110)
    ax = axes[0][0]
    ax.plot(t, col("master_force_N"), label="felt (master actuator) force", color="tab:red", linewidth=1)
    ax.plot(t, col("tip_force_N", force_scale), label=f"α_f · tip force (α_f = {force_scale:g})", color="tab:blue",
            linewidth=1, linestyle="--")
    ax.set_xlabel("time (s)")
    ax.set_ylabel("force (N)")
    ax.set_title("Felt vs scaled tip force")
    ax.legend(fontsize=8)
    ax = axes[0][1]
    ax.plot(t, col("slave_position_m", 1e9), label="slave stage z", color="tab:blue", linewidth=1)
    ax.plot(t, col("slave_reference_m", 1e9), label="slave reference z", color="tab:orange", linewidth=1,
            linestyle="--")
    ax.set_xlabel("time (s)")
    ax.set_ylabel("z (nm)")
    ax.set_title("Position tracking")
    ax.legend(fontsize=8)
    ax = axes[1][0]
    ax.plot(col("slave_position_m", 1e9), col("tip_force_N", 1e9), color="tab:green", linewidth=1)
    ax.set_xlabel("slave stage z (nm)")
    ax.set_ylabel("tip force k_c·δ (nN)")
    ax.set_title("Force–distance at the slave")
    ax = axes[1][1]
    ax.plot(t, col("energy_observed_J"), color="tab:purple", linewidth=1)
    ax.set_xlabel("time (s)")
    ax.set_ylabel("E_obs (J)")
    ax.set_title("Observed energy (passivity observer, z)")
    for row in axes:
        for a in row:
            a.grid(True, alpha=0.3)
    fig.tight_layout()
    fig.savefig(sys.argv[2])
    return 0


if __name__ == "__main__":
    sys.exit(main())
