#!/usr/bin/env python3
"""Plot a `nanoteleop identify scenario` fit: per matched channel, data and simulation against the abscissa, with
the residuals below (points masked at jumps drawn hollow).

Usage: plot_fit_scenario.py SERIES.csv OUT.png [--title TEXT] [--xlabel COLUMN]
SERIES.csv columns: match (simulated column name, its unit as suffix), segment, abscissa, data, simulated,
residual (simulated − data), used (1, or 0 when masked). Values in SI; lengths and forces are drawn in nm / nN.
Exit status 3 when matplotlib is missing (the caller reports it as a warning).
"""
import sys
import textwrap

import plot_common

# Display unit per SI suffix: (factor, label).
DISPLAY = {"_m": (1e9, "nm"), "_N": (1e9, "nN"), "_s": (1.0, "s"), "_J": (1.0, "J")}


def display(column):
    for suffix, (factor, unit) in DISPLAY.items():
        if column.endswith(suffix):
            return factor, unit
    return 1.0, ""


def main() -> int:
    args = plot_common.parse_args(__doc__, "series", "Scenario fit", [("--xlabel", {"default": "time_s"})])
    started = plot_common.pyplot_and_rows(args.series)
    if isinstance(started, int):
        return started
    plt, rows = started
    matches = list(dict.fromkeys(r["match"] for r in rows))
    x_factor, x_unit = display(args.xlabel)
    fig, axes = plt.subplots(2 * len(matches), 1, figsize=(7.5, 4.0 + 3.0 * len(matches)), dpi=120, sharex=True,
                             gridspec_kw={"height_ratios": [3, 1] * len(matches)}, squeeze=False)
    for k, match in enumerate(matches):
        ax_value, ax_res = axes[2 * k][0], axes[2 * k + 1][0]
        y_factor, y_unit = display(match)
        for segment, colour in (("approach", "tab:blue"), ("retract", "tab:green"), ("", "tab:blue")):
            sel = [r for r in rows if r["match"] == match and r["segment"] == segment]
            if not sel:
                continue
            sel.sort(key=lambda r: plot_common.number(r["abscissa"]))
            x = [plot_common.number(r["abscissa"]) * x_factor for r in sel]
            used = [r["used"] == "1" for r in sel]
            label = segment or "data"
            ax_value.plot([v for v, u in zip(x, used) if u],
                          [plot_common.number(r["data"]) * y_factor for r, u in zip(sel, used) if u],
                          ".", markersize=2, color=colour, label=f"{label} (data)")
            ax_value.plot(x, [plot_common.number(r["simulated"]) * y_factor for r in sel], color="tab:red", linewidth=1.0,
                          label=f"{label} (simulated)")
            ax_res.plot([v for v, u in zip(x, used) if u],
                        [plot_common.number(r["residual"]) * y_factor for r, u in zip(sel, used) if u],
                        ".", markersize=2, color=colour)
            masked = [(v, plot_common.number(r["residual"]) * y_factor) for v, r, u in zip(x, sel, used) if not u]
            if masked:
                ax_res.plot([m[0] for m in masked], [m[1] for m in masked], "o", markersize=3,
                            markerfacecolor="none", color="0.5", label="masked (jump)")
                ax_res.legend(fontsize=7)
        ax_value.set_ylabel(f"{match} ({y_unit})" if y_unit else match)
        ax_value.legend(fontsize=7)
        ax_value.grid(True, alpha=0.3)
        ax_res.axhline(0.0, color="tab:red", linewidth=0.8)
        ax_res.set_ylabel(f"sim − data ({y_unit})" if y_unit else "sim − data")
        ax_res.grid(True, alpha=0.3)
    axes[0][0].set_title("\n".join(textwrap.wrap(args.title, 100)), fontsize=8)
    axes[-1][0].set_xlabel(f"{args.xlabel} ({x_unit})" if x_unit else args.xlabel)
    fig.tight_layout()
    fig.savefig(args.output)
    return 0


if __name__ == "__main__":
    sys.exit(main())
