#!/usr/bin/env python3
"""Plot a `nanoteleop identify` fit: force against indentation (data and model) with the residuals below.

Usage: plot_fit.py FIT.csv OUT.png [--title TEXT] [--xlabel TEXT]
FIT.csv columns: x_m, force_N, model_N, residual_N (residual = model − data).
Exit status 3 when matplotlib is missing (the caller reports it as a warning).
"""
import sys

import plot_common


def main() -> int:
    args = plot_common.parse_args(__doc__, "fit", "Fit", [("--xlabel", {"default": "indentation (nm)"})])
    started = plot_common.pyplot_and_rows(args.fit)
    if isinstance(started, int):
        return started
    plt, rows = started
    x = [plot_common.number(r["x_m"]) * 1e9 for r in rows]
    force = [plot_common.number(r["force_N"]) * 1e9 for r in rows]
    model = [plot_common.number(r["model_N"]) * 1e9 for r in rows]
    residual = [plot_common.number(r["residual_N"]) * 1e9 for r in rows]
    order = sorted(range(len(x)), key=lambda i: x[i])
    fig, (ax_force, ax_res) = plt.subplots(2, 1, figsize=(7.5, 7.0), dpi=120, sharex=True,
                                           gridspec_kw={"height_ratios": [3, 1]})
    ax_force.plot(x, force, ".", markersize=2, color="tab:blue", label="data")
    ax_force.plot([x[i] for i in order], [model[i] for i in order], color="tab:red", label="fit")
    ax_force.axhline(0.0, color="0.6", linewidth=0.8)
    ax_force.set_ylabel("force (nN)")
    ax_force.set_title(args.title)
    ax_force.legend()
    ax_force.grid(True, alpha=0.3)
    ax_res.plot(x, residual, ".", markersize=2, color="tab:gray")
    ax_res.axhline(0.0, color="tab:red", linewidth=0.8)
    ax_res.set_ylabel("model − data (nN)")
    ax_res.set_xlabel(args.xlabel)
    ax_res.grid(True, alpha=0.3)
    fig.tight_layout()
    fig.savefig(args.output)
    return 0


if __name__ == "__main__":
    sys.exit(main())
