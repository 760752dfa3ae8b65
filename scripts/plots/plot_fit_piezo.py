#!/usr/bin/env python3
"""Plot a `nanoteleop identify piezo-*` fit: the data and the fitted model, residuals below.

Usage: plot_fit_piezo.py FIT.csv OUT.png [--title TEXT] [--kind loop|creep]
FIT.csv columns: x, data, model (SI). loop: x = voltage (V), displacement (m) drawn in µm against V, in sample
order so the hysteresis branches show; creep: x = time since the step (s) on a log axis, displacement in µm.
Exit status 3 when matplotlib is missing (the caller reports it as a warning).
"""
import sys

import plot_common


def main() -> int:
    args = plot_common.parse_args(__doc__, "fit", "Piezo fit",
                                  [("--kind", {"choices": ["loop", "creep"], "default": "loop"})])
    started = plot_common.pyplot_and_rows(args.fit)
    if isinstance(started, int):
        return started
    plt, rows = started
    x = [plot_common.number(r["x"]) for r in rows]
    data = [plot_common.number(r["data"]) * 1e6 for r in rows]
    model = [plot_common.number(r["model"]) * 1e6 for r in rows]
    residual = [(m - d) * 1e3 for m, d in zip(model, data)]  # nm
    fig, (ax_fit, ax_res) = plt.subplots(2, 1, figsize=(7.5, 7.0), dpi=120, sharex=True,
                                         gridspec_kw={"height_ratios": [3, 1]})
    ax_fit.plot(x, data, ".", markersize=2, color="tab:blue", label="data")
    ax_fit.plot(x, model, color="tab:red", linewidth=1.0, label="fit")
    ax_fit.set_ylabel("displacement (µm)")
    ax_fit.set_title(args.title)
    ax_fit.legend()
    ax_fit.grid(True, alpha=0.3)
    ax_res.plot(x, residual, ".", markersize=2, color="tab:gray")
    ax_res.axhline(0.0, color="tab:red", linewidth=0.8)
    ax_res.set_ylabel("model − data (nm)")
    ax_res.grid(True, alpha=0.3)
    if args.kind == "creep":
        ax_fit.set_xscale("log")
        ax_res.set_xlabel("time since the step (s)")
    else:
        ax_res.set_xlabel("voltage (V)")
    fig.tight_layout()
    fig.savefig(args.output)
    return 0


if __name__ == "__main__":
    sys.exit(main())
