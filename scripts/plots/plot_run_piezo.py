#!/usr/bin/env python3
"""Plot the log.csv of a `nanoteleop run` piezo_tracking experiment: stage position against command for the
open-loop, inverse-compensated and closed-loop modes (the hysteresis loops), and the tracking error against time.

Usage: plot_run_piezo.py LOG.csv OUT.png
Exit status 3 when matplotlib is missing (the caller reports it as a warning).
"""
import sys

import plot_common


def main() -> int:
    started = plot_common.start_run_plot(__doc__, sys.argv)
    if isinstance(started, int):
        return started
    plt, rows = started
    t = [float(r["time_s"]) for r in rows]
    p = [float(r["command_m"]) * 1e6 for r in rows]
    fig, (ax_loop, ax_err) = plt.subplots(1, 2, figsize=(11, 4.5), dpi=110)
    for mode, color in (("open_loop", "tab:red"), ("inverse_compensated", "tab:orange"), ("closed_loop", "tab:blue")):
        x = [float(r[mode + "_m"]) * 1e6 for r in rows]
        ax_loop.plot(p, x, color=color, label=mode.replace("_", " "), linewidth=1)
        ax_err.plot(t, [a - b for a, b in zip(x, p)], color=color, label=mode.replace("_", " "), linewidth=1)
    ax_loop.plot([min(p), max(p)], [min(p), max(p)], color="0.6", linewidth=0.8, linestyle="--")
    ax_loop.set_xlabel("command (µm)")
    ax_loop.set_ylabel("stage position (µm)")
    ax_loop.set_title("Triangle-wave tracking")
    ax_err.set_xlabel("time (s)")
    ax_err.set_ylabel("position − command (µm)")
    for ax in (ax_loop, ax_err):
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(sys.argv[2])
    return 0


if __name__ == "__main__":
    sys.exit(main())
