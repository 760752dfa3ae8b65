#!/usr/bin/env bash
# The 1 kHz master–slave round trip over loopback next to Cyclone's own ddsperf, in one run on one machine (issue
# 14's performance bar; docs/performance.md, "DDS round trip at 1 kHz vs ddsperf").
#
#   scripts/bench_dds.sh [--duration S] [--rounds R] [--build DIR] [--no-docs]
#
# 1. ddsperf: `ddsperf -u -D S ping 1kHz MODE` against `ddsperf -u pong MODE`, MODE listener (its default) then
#    waitset, with the project's loopback configuration (CYCLONEDDS_URI=teleop_dds/config/cyclonedds-loopback.xml)
#    on a domain drawn from this script's process id.
#    -u (best effort) because teleop_dds's real-time streams are best effort; ping/pong is always keep-last-1.
# 2. ours: DIR/teleop_dds/teleop_dds_round_trip --duration S --echo E (master and slave processes, real-time QoS)
#    with the same CYCLONEDDS_URI, E = listener right after ddsperf listener (both answer and receive on Cyclone's
#    receive thread) and E = thread right after ddsperf waitset (both wake an application thread on each side).
# The four parts run in R rounds (default 6) of S/R seconds each, in this order every round, so that drift in the
# machine's load (other tenants of a shared VM) falls on all four alike.
# ddsperf prints one line a second whose latencies are HALF round trips (it halves the time from the ping's write
# to the pong's receipt; docs/performance.md says how that was checked): they are doubled here, then aggregated
# like ours over one-second windows (count-weighted mean of the windows' p50 and p99; the largest max).
#
# Writes DIR/bench_dds/{ddsperf_MODE_ping.txt,ddsperf_MODE_pong.txt,round_trip_E.txt,result.json} and, unless
# --no-docs, the section between the markers in docs/performance.md. result.json is one line: {"dds_p99_vs_ddsperf": {...}}.
set -euo pipefail

root=$(cd "$(dirname "$0")/.." && pwd)
duration=60
rounds=6
build="$root/build"
write_docs=1
while [ $# -gt 0 ]; do
  case "$1" in
    --duration) duration="$2"; shift 2 ;;
    --rounds) rounds="$2"; shift 2 ;;
    --build) build=$(cd "$2" && pwd); shift 2 ;;
    --no-docs) write_docs=0; shift ;;
    *) echo "usage: scripts/bench_dds.sh [--duration S] [--rounds R] [--build DIR] [--no-docs]" >&2; exit 2 ;;
  esac
done
case "$duration" in
  ''|*[!0-9]*) echo "bench_dds.sh: --duration ($duration) must be a whole number of seconds" >&2; exit 2 ;;
esac
case "$rounds" in
  ''|*[!0-9]*|0) echo "bench_dds.sh: --rounds ($rounds) must be a whole number >= 1" >&2; exit 2 ;;
esac
round_s=$((duration / rounds))
[ "$round_s" -ge 2 ] || { echo "bench_dds.sh: --duration / --rounds must be at least 2 s" >&2; exit 2; }
program="$build/teleop_dds/teleop_dds_round_trip"
[ -x "$program" ] || { echo "bench_dds.sh: $program not built (ninja -C $build teleop_dds_round_trip)" >&2; exit 2; }
command -v ddsperf >/dev/null || { echo "bench_dds.sh: ddsperf not found (Debian: cyclonedds-tools)" >&2; exit 2; }

out="$build/bench_dds"
mkdir -p "$out"
export CYCLONEDDS_URI="file://$root/teleop_dds/config/cyclonedds-loopback.xml"
domain=$((1 + $$ % 230))
load_before=$(cut -d' ' -f1-3 /proc/loadavg)

rm -f "$out"/ddsperf_*_ping.txt "$out"/ddsperf_*_pong.txt "$out"/round_trip_*.txt
# ddsperf MODE: ping/pong for $round_s s in MODE (listener: the pong answers on Cyclone's receive thread, ddsperf's
# default; waitset: an application thread wakes up on each side), appended to ddsperf_MODE_{ping,pong}.txt.
run_ddsperf() {
  echo "bench_dds.sh: round $round: ddsperf ping/pong ($1) for $round_s s on domain $domain" \
       "(load average $(cut -d' ' -f1-3 /proc/loadavg))"
  ddsperf -u -i "$domain" pong "$1" >>"$out/ddsperf_$1_pong.txt" 2>&1 &
  pong=$!
  trap 'kill "$pong" 2>/dev/null || true' EXIT
  ddsperf -u -i "$domain" -D "$round_s" ping 1kHz "$1" >>"$out/ddsperf_$1_ping.txt" 2>&1
  kill "$pong" 2>/dev/null || true
  wait "$pong" 2>/dev/null || true
  trap - EXIT
}
# Ours with --echo E for $round_s s, its JSON line appended to round_trip_E.txt.
run_ours() {
  echo "bench_dds.sh: round $round: teleop_dds_round_trip --echo $1 for $round_s s" \
       "(load average $(cut -d' ' -f1-3 /proc/loadavg))"
  "$program" --duration "$round_s" --echo "$1" | tail -n 1 >>"$out/round_trip_$1.txt"
}
for round in $(seq 1 "$rounds"); do
  run_ddsperf listener
  run_ours listener
  [ "$round" -eq 1 ] && load_listener=$(cut -d' ' -f1-3 /proc/loadavg)
  run_ddsperf waitset
  [ "$round" -eq 1 ] && load_between=$(cut -d' ' -f1-3 /proc/loadavg)
  run_ours thread
done
load_after=$(cut -d' ' -f1-3 /proc/loadavg)

python3 - "$out" "$root/docs/performance.md" "$write_docs" "$duration" "$rounds" "$load_before" "$load_listener" \
  "$load_between" "$load_after" <<'EOF'
import json
import os
import platform
import re
import sys
import time

out, page, write_docs, duration, rounds, *loads = sys.argv[1:]
LINE = re.compile(r"size \d+ mean [\d.]+us min [\d.]+us 50% ([\d.]+)us 90% [\d.]+us 99% ([\d.]+)us "
                  r"max ([\d.]+)us cnt (\d+)")


def ddsperf(mode):
    """ddsperf's per-second lines of `mode`, doubled (half round trips) and aggregated like ours."""
    text = open(f"{out}/ddsperf_{mode}_ping.txt").read()
    windows = [tuple(map(float, m.groups())) for m in map(LINE.search, text.splitlines()) if m]
    if not windows:
        sys.exit(f"bench_dds.sh: no latency lines in ddsperf's output (see ddsperf_{mode}_ping.txt)")
    count = sum(w[3] for w in windows)
    # Each round's ddsperf counts its timeouts from 0: sum every round's last count.
    totals = [int(t) for t in re.findall(r"ping timed out \(total (\d+) times\)", text)]
    timeouts = sum(a for a, b in zip(totals, totals[1:] + [0]) if b <= a)
    return {"p50_us": 2 * sum(w[0] * w[3] for w in windows) / count,
            "p99_us": 2 * sum(w[1] * w[3] for w in windows) / count,
            "max_us": 2 * max(w[2] for w in windows), "round_trips": int(count),
            "ping_timeouts": timeouts}


peer = ddsperf("listener")
peer_waitset = ddsperf("waitset")
def combined(echo):
    """Our rounds of one --echo as one run: counts summed, maxima the largest, window means weighted by ticks, and
    the whole-run quantiles as their tick-weighted mean (the rounds' own quantiles are not mergeable exactly)."""
    parts = [json.loads(line) for line in open(f"{out}/round_trip_{echo}.txt").read().split("\n") if line.strip()]
    if not parts:
        sys.exit(f"bench_dds.sh: no result of teleop_dds_round_trip --echo {echo} (see round_trip_{echo}.txt)")
    ticks = sum(p["ticks"] for p in parts)
    mean = lambda key: sum(p[key] * p["ticks"] for p in parts) / ticks
    total = lambda key: sum(p[key] for p in parts)
    result = {"echo": echo, "ticks": ticks, "rounds": len(parts)}
    for key in ["window_p50_us", "window_p99_us", "p50_us", "p90_us", "p99_us", "p999_us"]:
        result[key] = mean(key)
    for key in ["max_us", "wakeup_max_us"]:
        result[key] = max(p[key] for p in parts)
    result["wakeup_p99_us"] = mean("wakeup_p99_us")
    for key in ["lost", "deadline_miss_ticks", "dds_deadline_misses_master", "dds_deadline_misses_slave",
                "slave_answered", "allocations_master", "allocations_slave", "mallocs_master", "mallocs_slave"]:
        result[key] = total(key)
    result["deadline_miss_rate"] = result["deadline_miss_ticks"] / ticks
    result["allocations_per_tick"] = (result["allocations_master"] + result["allocations_slave"]) / ticks
    return result


ours = combined("listener")
ours_thread = combined("thread")

ratio = ours["window_p99_us"] / peer["p99_us"]
met_p99 = ratio <= 1.5
met_misses = ours["deadline_miss_rate"] < 0.001
met_allocations = ours["allocations_master"] == 0 and ours["allocations_slave"] == 0
result = {"dds_p99_vs_ddsperf": {"ours": round(ours["window_p99_us"], 1), "peer": round(peer["p99_us"], 1),
                                 "unit": "us", "ratio": round(ratio, 3), "goal": 1.5, "met": met_p99,
                                 "deadline_miss_rate": ours["deadline_miss_rate"], "deadline_miss_goal": 0.001,
                                 "allocations_per_tick": ours["allocations_per_tick"],
                                 "mallocs_per_tick": (ours["mallocs_master"] + ours["mallocs_slave"]) / ours["ticks"],
                                 "peer_waitset": round(peer_waitset["p99_us"], 1),
                                 "ours_thread": round(ours_thread["window_p99_us"], 1),
                                 "ratio_thread_vs_waitset": round(ours_thread["window_p99_us"] / peer_waitset["p99_us"], 3),
                                 "deadline_miss_rate_thread": ours_thread["deadline_miss_rate"],
                                 "duration_s": float(duration), "rounds": int(rounds),
                                 "date": time.strftime("%Y-%m-%d %H:%M UTC", time.gmtime())}}
line = json.dumps(result)
open(f"{out}/result.json", "w").write(line + "\n")
print(line)

cpu = next((l.split(":", 1)[1].strip() for l in open("/proc/cpuinfo") if l.startswith("model name")), "?")
yes = lambda ok: "yes" if ok else "**no**"
table = f"""<!-- bench_dds:begin (written by scripts/bench_dds.sh; edit the script, not this block) -->
{result['dds_p99_vs_ddsperf']['date']}, {duration} s each in {rounds} rounds of {int(duration) // int(rounds)} s (every round: ddsperf
listener, teleop_dds listener, ddsperf waitset, teleop_dds thread): {os.cpu_count()} CPUs ({cpu}), {platform.system()}
{platform.release()}; load average (1, 5, 15 min) {loads[0]} at the start, {loads[1]} and {loads[2]} in the first
round, {loads[3]} at the end. Whole-run quantiles of ours are the tick-weighted means of the rounds'.

| round trip, µs | p50 | p99 | max | deadline misses | allocations per tick |
|---|---|---|---|---|---|
| teleop_dds {ours['echo']}, 1 s windows | {ours['window_p50_us']:.0f} | {ours['window_p99_us']:.0f} | {ours['max_us']:.0f} | {ours['deadline_miss_ticks']} of {ours['ticks']} ticks ({100 * ours['deadline_miss_rate']:.3f} %), {ours['lost']} lost; DDS deadline missed: master {ours['dds_deadline_misses_master']}, slave {ours['dds_deadline_misses_slave']} | C++: {ours['allocations_per_tick']:g} (master {ours['allocations_master']}, slave {ours['allocations_slave']}); every malloc of the sending threads, Cyclone's included: {ours['mallocs_master'] / ours['ticks']:.2f} master, {ours['mallocs_slave'] / ours['slave_answered']:.2f} slave |
| teleop_dds {ours['echo']}, whole run | {ours['p50_us']:.0f} | {ours['p99_us']:.0f} (p90 {ours['p90_us']:.0f}, p99.9 {ours['p999_us']:.0f}) | {ours['max_us']:.0f} | | |
| teleop_dds {ours_thread['echo']}, 1 s windows | {ours_thread['window_p50_us']:.0f} | {ours_thread['window_p99_us']:.0f} | {ours_thread['max_us']:.0f} | {ours_thread['deadline_miss_ticks']} of {ours_thread['ticks']} ticks ({100 * ours_thread['deadline_miss_rate']:.3f} %), {ours_thread['lost']} lost; DDS deadline missed: master {ours_thread['dds_deadline_misses_master']}, slave {ours_thread['dds_deadline_misses_slave']} | C++: {ours_thread['allocations_per_tick']:g} (master {ours_thread['allocations_master']}, slave {ours_thread['allocations_slave']}); every malloc of the sending threads, Cyclone's included: {ours_thread['mallocs_master'] / ours_thread['ticks']:.2f} master, {ours_thread['mallocs_slave'] / ours_thread['slave_answered']:.2f} slave |
| teleop_dds {ours_thread['echo']}, whole run | {ours_thread['p50_us']:.0f} | {ours_thread['p99_us']:.0f} (p90 {ours_thread['p90_us']:.0f}, p99.9 {ours_thread['p999_us']:.0f}) | {ours_thread['max_us']:.0f} | | |
| ddsperf listener (×2), 1 s windows | {peer['p50_us']:.0f} | {peer['p99_us']:.0f} | {peer['max_us']:.0f} | {peer['round_trips']} round trips, {peer['ping_timeouts']} ping timeouts | |
| ddsperf waitset (×2), 1 s windows | {peer_waitset['p50_us']:.0f} | {peer_waitset['p99_us']:.0f} | {peer_waitset['max_us']:.0f} | {peer_waitset['round_trips']} round trips, {peer_waitset['ping_timeouts']} ping timeouts | |

| goal | measured | met |
|---|---|---|
| p99 ≤ 1.5 × ddsperf's p99 (listener, its default) | {ratio:.2f} × | {yes(met_p99)} |
| (teleop_dds thread against ddsperf waitset, both waking a thread on each side) | {ours_thread['window_p99_us'] / peer_waitset['p99_us']:.2f} × | |
| < 0.1 % deadline misses | {100 * ours['deadline_miss_rate']:.3f} % (thread: {100 * ours_thread['deadline_miss_rate']:.3f} %) | {yes(met_misses)} |
| no allocation per tick after start | C++: {ours['allocations_master'] + ours['allocations_slave']} in {ours['ticks']} ticks; Cyclone's mallocs: {(ours['mallocs_master'] + ours['mallocs_slave']) / ours['ticks']:.1f} a tick | {yes(met_allocations)} (C++); {yes(ours['mallocs_master'] + ours['mallocs_slave'] == 0)} (malloc) |

The master's tick thread woke up late by {ours['wakeup_p99_us']:.0f} µs at p99 and {ours['wakeup_max_us']:.0f} µs at most
(listener run).

```json
{line}
```
<!-- bench_dds:end -->"""
if write_docs == "1":
    text = open(page, encoding="utf-8").read()
    block = re.compile(r"<!-- bench_dds:begin.*?<!-- bench_dds:end -->", re.S)
    if not block.search(text):
        sys.exit(f"bench_dds.sh: {page} has no bench_dds:begin/end markers")
    open(page, "w", encoding="utf-8").write(block.sub(lambda _: table, text))
    print(f"bench_dds.sh: wrote the table into {page}")
else:
    print(table)
EOF
