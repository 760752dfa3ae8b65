#!/usr/bin/env python3
"""Bode plot of `nanoteleop analyze --plot`: the transmitted impedance Z_t felt at the hand against the scaled
environment α_f·α_p·Z_e (the ideal), magnitude and phase, with the transparency band shaded.

Usage: plot_impedance.py RESPONSE.csv OUT.png [--title TEXT] [--band F_MIN_HZ F_MAX_HZ]
RESPONSE.csv is the table of `nanoteleop analyze --frequency-response` (docs/analyze.md).
Exit status 3 when matplotlib is missing (the caller reports it as a warning).
"""
import sys

import plot_common


def main() -> int:
    args = plot_common.parse_args(__doc__, "table", "Transparency",
                                  extra=(("--band", {"nargs": 2, "type": float, "default": None}),))
    started = plot_common.pyplot_and_rows(args.table)
    if isinstance(started, int):
        return started
    plt, rows = started
    col = plot_common.column_reader(rows)
    f = col("frequency_Hz")
    fig, (magnitude, phase) = plt.subplots(2, 1, figsize=(7.5, 6.4), dpi=120, sharex=True,
                                           gridspec_kw={"height_ratios": [3, 2]})
    magnitude.loglog(f, col("transmitted_impedance_magnitude_N_s_per_m"), color="tab:blue", linewidth=2,
                     label="|Z_t| felt at the hand")
    magnitude.loglog(f, col("scaled_environment_impedance_magnitude_N_s_per_m"), color="tab:red", linestyle="--",
                     label="α_f·α_p·|Z_e| (ideal)")
    phase.semilogx(f, col("transmitted_impedance_phase_deg"), color="tab:blue", linewidth=2)
    phase.semilogx(f, col("scaled_environment_impedance_phase_deg"), color="tab:red", linestyle="--")
    for ax in (magnitude, phase):
        if args.band:
            ax.axvspan(args.band[0], args.band[1], color="tab:green", alpha=0.12,
                       label="transparency band" if ax is magnitude else None)
        ax.grid(True, which="both", alpha=0.3)
    magnitude.set_ylabel("impedance magnitude (N·s/m)")
    phase.set_ylabel("phase (deg)")
    phase.set_xlabel("frequency (Hz)")
    phase.set_yticks([-180, -90, 0, 90, 180])
    magnitude.set_title(args.title)
    magnitude.legend()
    fig.tight_layout()
    fig.savefig(args.output)
    return 0


if __name__ == "__main__":
    sys.exit(main())
