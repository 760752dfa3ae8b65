"""Shared start-up of the nanoteleop plot scripts: arguments, matplotlib (headless), CSV rows.

A script exits with MISSING_MATPLOTLIB (3) when matplotlib is absent; the nanoteleop program turns that into a
one-line warning and keeps every other output.
"""
import argparse
import csv
import math
import sys

MISSING_MATPLOTLIB = 3


def parse_args(doc, input_name, default_title, extra=()):
    """INPUT OUT.png [--title TEXT], plus `extra` options given as (flag, keyword arguments of add_argument)."""
    parser = argparse.ArgumentParser(description=doc)
    parser.add_argument(input_name)
    parser.add_argument("output")
    parser.add_argument("--title", default=default_title)
    for flag, options in extra:
        parser.add_argument(flag, **options)
    return parser.parse_args()


def number(text):
    """float(text); NaN for an empty or non-numeric field."""
    try:
        return float(text)
    except ValueError:
        return math.nan


def pyplot():
    """matplotlib.pyplot on the Agg backend, or None (with a message on stderr) when it is not installed."""
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        print("matplotlib is not installed (Debian: python3-matplotlib)", file=sys.stderr)
        return None
    return plt


def read_rows(path):
    with open(path, newline="") as handle:
        return list(csv.DictReader(handle))


def start_run_plot(doc, argv, argument_counts=(3,)):
    """The start of a `LOG.csv OUT.png` script: (pyplot, rows), or the exit status to return — 2 with the usage
    for a wrong argument count, MISSING_MATPLOTLIB, or 1 for a log without rows."""
    if len(argv) not in argument_counts:
        print(doc, file=sys.stderr)
        return 2
    return pyplot_and_rows(argv[1])


def pyplot_and_rows(path):
    """(pyplot, the rows of the CSV at `path`), or the exit status: MISSING_MATPLOTLIB, or 1 without rows."""
    plt = pyplot()
    if plt is None:
        return MISSING_MATPLOTLIB
    rows = read_rows(path)
    if not rows:
        print(f"{path}: no rows", file=sys.stderr)
        return 1
    return plt, rows


def column_reader(rows):
    """col(name, scale=1.0): the column `name` of `rows` as floats times `scale`."""
    def col(name, scale=1.0):
        return [float(r[name]) * scale for r in rows]
    return col
