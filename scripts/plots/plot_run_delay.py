#!/usr/bin/env python3
"""Plot the log.csv of a `nanoteleop run` delay_robustness experiment: one map per passivity method (rows) ×
environment (columns), one-way delay on the x axis and loss probability on the y axis, each cell coloured by its status
(stable, saturated, no contact, unstable, diverged) and annotated with its minimum network energy in mJ.

Usage: plot_run_delay.py LOG.csv OUT.png
Exit status 3 when matplotlib is missing (the caller reports it as a warning).
"""
import sys

import plot_common

# status -> colour (the legend lists them in this order)
COLOURS = {
    "stable": "#4caf50",
    "saturated": "#ff9800",
    "no_contact": "#9e9e9e",
    "unstable": "#e53935",
    "diverged": "#212121",
}


def ordered(values):
    out = []
    for value in values:
        if value not in out:
            out.append(value)
    return out


def main() -> int:
    started = plot_common.start_run_plot(__doc__, sys.argv)
    if isinstance(started, int):
        return started
    plt, rows = started
    from matplotlib.patches import Patch, Rectangle

    environments = ordered(r["environment"] for r in rows)
    methods = ordered(r["method"] for r in rows)
    delays = sorted({float(r["delay_s"]) for r in rows})
    losses = sorted({float(r["loss_probability"]) for r in rows})
    # One row per method, one column per environment.
    fig, axes = plt.subplots(len(methods), len(environments), dpi=110, squeeze=False,
                             figsize=(1.0 + 0.75 * len(delays) * len(environments), 0.9 + 0.62 * len(losses) * len(methods)))
    for i, method in enumerate(methods):
        for j, environment in enumerate(environments):
            ax = axes[i][j]
            cells = [r for r in rows if r["environment"] == environment and r["method"] == method]
            for r in cells:
                x = delays.index(float(r["delay_s"]))
                y = losses.index(float(r["loss_probability"]))
                colour = COLOURS.get(r["status"], "#7b1fa2")
                ax.add_patch(Rectangle((x - 0.5, y - 0.5), 1, 1, facecolor=colour, edgecolor="white", linewidth=1.5))
                energy_mJ = plot_common.number(r["min_energy_network_J"]) * 1e3
                # |E| below 1 µJ is the observer's rounding at rest: written 0.
                text = "0" if abs(energy_mJ) < 1e-3 else f"{energy_mJ:.2g}" if abs(energy_mJ) < 1e4 else f"{energy_mJ:.1e}"
                ax.text(x, y, text, ha="center", va="center", fontsize=7,
                        color="white" if r["status"] in ("unstable", "diverged") else "black")
            ax.set_xlim(-0.5, len(delays) - 0.5)
            ax.set_ylim(-0.5, len(losses) - 0.5)
            ax.set_xticks(range(len(delays)))
            ax.set_xticklabels([f"{d * 1e3:g}" for d in delays], fontsize=8)
            ax.set_yticks(range(len(losses)))
            ax.set_yticklabels([f"{p:g}" for p in losses], fontsize=8)
            if i == len(methods) - 1:
                ax.set_xlabel("one-way delay (ms)", fontsize=8)
            if j == 0:
                ax.set_ylabel(f"{method}\nloss probability", fontsize=8)
            controlled = cells and cells[0]["controlled"] == "1"
            ax.set_title(f"{environment} · {method}" + ("" if controlled else " (no control)"), fontsize=9)
            ax.tick_params(length=0)
            for spine in ax.spines.values():
                spine.set_visible(False)
    present = [s for s in COLOURS if any(r["status"] == s for r in rows)]
    burst = rows[0]["loss_burst_length"]
    fig.legend(handles=[Patch(facecolor=COLOURS[s], label=s) for s in present], loc="lower center",
               ncol=len(present), fontsize=8, frameon=False)
    fig.suptitle(f"Delay robustness: status per cell, min network energy in mJ (bursty loss, mean burst {burst})",
                 fontsize=10)
    fig.tight_layout(rect=(0, 0.05, 1, 1))
    fig.savefig(sys.argv[2])
    return 0


if __name__ == "__main__":
    sys.exit(main())
