#!/usr/bin/env python3
"""Plot the log.csv of a `nanoteleop run` stability_map experiment: one panel per controller, position scale α_p
against force scale α_f (log axes), one marker per cell by its verdict (passive, not passive, device saturated,
no contact, diverged), with the analytic boundaries α_f = K_max/(k_e·α_p) of the coupled-stability bound (solid)
and the Colgate–Schenkel bound (dashed) drawn across the panel.

Usage: plot_run_stability.py LOG.csv OUT.png
Exit status 3 when matplotlib is missing (the caller reports it as a warning).
"""
import math
import sys

import plot_common

# reason -> (label, marker, colour)
STYLES = {
    "": ("passive", "o", "tab:green"),
    "not_passive": ("not passive (E_obs < −ε)", "x", "tab:red"),
    "device_saturated": ("device saturated", "^", "tab:orange"),
    "no_contact": ("no contact", ".", "tab:gray"),
    "slave_failure": ("slave failure", "s", "black"),
    "non_finite": ("non-finite", "s", "black"),
}


def main() -> int:
    started = plot_common.start_run_plot(__doc__, sys.argv)
    if isinstance(started, int):
        return started
    plt, rows = started
    controllers = []
    for row in rows:
        if row["controller"] not in controllers:
            controllers.append(row["controller"])
    cols = min(2, len(controllers))
    lines = math.ceil(len(controllers) / cols)
    fig, axes = plt.subplots(lines, cols, figsize=(5.4 * cols, 4.4 * lines), dpi=110, squeeze=False)
    alpha_ps = sorted({float(r["position_scale"]) for r in rows})
    alpha_fs = sorted({float(r["force_scale"]) for r in rows})
    line_ps = [alpha_ps[0] / 1.5, alpha_ps[-1] * 1.5]
    for i, name in enumerate(controllers):
        ax = axes[i // cols][i % cols]
        cells = [r for r in rows if r["controller"] == name]
        shown = set()
        for row in cells:
            label, marker, colour = STYLES.get(row["reason"], (row["reason"], "d", "tab:purple"))
            ax.scatter(float(row["position_scale"]), float(row["force_scale"]), marker=marker, color=colour, s=46,
                       label=None if label in shown else label, zorder=3)
            shown.add(label)
        first = cells[0]
        # The bounds are lines of constant α_f·α_p (the impedance scale at which the law's felt stiffness reaches
        # them); an empty field = never reached (a series coupling softer than the bound) or C–S <= 0.
        coupled = float(first["coupled_max_felt_stiffness_N_per_m"])
        colgate = float(first["colgate_schenkel_max_stiffness_N_per_m"])
        if first["coupled_max_impedance_scale"]:
            scale = float(first["coupled_max_impedance_scale"])
            ax.plot(line_ps, [scale / p for p in line_ps], color="tab:blue", linewidth=1.2,
                    label=f"coupled bound K = {coupled:.4g} N/m")
        if first["colgate_schenkel_max_impedance_scale"]:
            scale = float(first["colgate_schenkel_max_impedance_scale"])
            ax.plot(line_ps, [scale / p for p in line_ps], color="tab:blue", linewidth=1, linestyle="--",
                    label=f"Colgate–Schenkel K = {colgate:.4g} N/m")
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_xlim(line_ps)
        ax.set_ylim(alpha_fs[0] / 30, alpha_fs[-1] * 2)  # room below the cells for the legend
        ax.set_xlabel("position scale α_p (z)")
        ax.set_ylabel("force scale α_f")
        ax.set_title(name, fontsize=10)
        ax.grid(True, which="both", alpha=0.25)
        ax.legend(fontsize=7, loc="lower left")
    for j in range(len(controllers), lines * cols):
        axes[j // cols][j % cols].axis("off")
    fig.suptitle("Stability map: passivity observer per cell, analytic bounds on α_f·α_p·k_e", fontsize=11)
    fig.tight_layout()
    fig.savefig(sys.argv[2])
    return 0


if __name__ == "__main__":
    sys.exit(main())
