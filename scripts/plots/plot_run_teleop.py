#!/usr/bin/env python3
"""Plot the log.csv of a `nanoteleop run` teleoperation experiment (z axis): the felt force against the scaled
tip force over time, position tracking (master scaled vs slave), the force–distance curve seen at the slave,
and the observed energy of the passivity observer. The time panels shade the clutch-open periods
(`clutch_engaged` = 0); each force curve is broken, not joined by a line, across a jump: a change of
`contact_state` or `clutch_engaged`, or a step of the curve larger than JUMP_FRACTION of its range between two
samples.

Usage: plot_run_teleop.py LOG.csv OUT.png [FORCE_SCALE]
Exit status 3 when matplotlib is missing (the caller reports it as a warning).
"""
import math
import sys

import plot_common

JUMP_FRACTION = 0.1


def clutch_open_spans(t, engaged):
    """(start, end) times of the runs of samples with the clutch open."""
    spans = []
    start = None
    for time, on in zip(t, engaged):
        if not on and start is None:
            start = time
        elif on and start is not None:
            spans.append((start, time))
            start = None
    if start is not None:
        spans.append((start, t[-1]))
    return spans


def state_changes(*flags):
    """The samples i where any of the `flags` columns differs from sample i − 1."""
    return {i for i in range(1, len(flags[0])) if any(f[i] != f[i - 1] for f in flags)}


def jump_indices(values, events):
    """The samples i that jumped from sample i − 1: the `events`, and the steps of `values` larger than
    JUMP_FRACTION of its range."""
    threshold = JUMP_FRACTION * (max(values) - min(values))
    return events | {i for i in range(1, len(values)) if abs(values[i] - values[i - 1]) > threshold}


def broken(values, jumps):
    """`values` with a NaN before every jump, so that matplotlib does not draw the segment across it."""
    out = []
    for i, value in enumerate(values):
        if i in jumps:
            out.append(math.nan)
        out.append(value)
    return out


def shade_clutch_open(ax, spans):
    for k, (start, end) in enumerate(spans):
        ax.axvspan(start, end, color="0.85", alpha=0.6, linewidth=0, label="clutch open" if k == 0 else None)


def main() -> int:
    started = plot_common.start_run_plot(__doc__, sys.argv, (3, 4))
    if isinstance(started, int):
        return started
    plt, rows = started
    force_scale = float(sys.argv[3]) if len(sys.argv) == 4 else 1e8
    col = plot_common.column_reader(rows)

    t = col("time_s")
    spans = clutch_open_spans(t, col("clutch_engaged"))
    events = state_changes(col("contact_state"), col("clutch_engaged"))
    felt = col("master_force_N")
    felt_jumps = jump_indices(felt, events)
    tip_force = col("tip_force_N")
    tip_jumps = jump_indices(tip_force, events)
    fig, axes = plt.subplots(2, 2, figsize=(11, 7.5), dpi=110)
    ax = axes[0][0]
    shade_clutch_open(ax, spans)
    ax.plot(broken(t, felt_jumps), broken(felt, felt_jumps), label="felt (master actuator) force", color="tab:red",
            linewidth=1)
    ax.plot(broken(t, tip_jumps), broken([f * force_scale for f in tip_force], tip_jumps),
            label=f"α_f · tip force (α_f = {force_scale:g})", color="tab:blue", linewidth=1, linestyle="--")
    ax.set_xlabel("time (s)")
    ax.set_ylabel("force (N)")
    ax.set_title("Felt vs scaled tip force")
    ax.legend(fontsize=8)
    ax = axes[0][1]
    shade_clutch_open(ax, spans)
    ax.plot(t, col("slave_position_m", 1e9), label="slave stage z", color="tab:blue", linewidth=1)
    ax.plot(t, col("slave_reference_m", 1e9), label="slave reference z", color="tab:orange", linewidth=1,
            linestyle="--")
    ax.set_xlabel("time (s)")
    ax.set_ylabel("z (nm)")
    ax.set_title("Position tracking")
    ax.legend(fontsize=8)
    ax = axes[1][0]
    ax.plot(broken(col("slave_position_m", 1e9), tip_jumps), broken([f * 1e9 for f in tip_force], tip_jumps),
            color="tab:green", linewidth=1)
    ax.set_xlabel("slave stage z (nm)")
    ax.set_ylabel("tip force k_c·δ (nN)")
    ax.set_title("Force–distance at the slave")
    ax = axes[1][1]
    shade_clutch_open(ax, spans)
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
