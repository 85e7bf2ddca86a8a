#!/usr/bin/env python3
"""Checks of the HIL virtual machine's results (docs/hil.md). Standard library only.

  check_hil.py formation --results DIR --offline DIR [--duration 40] [--window 20] [--tolerance 0.05]
  check_hil.py errors    --results DIR
  check_hil.py canboat   --results DIR --analyzer PATH [--manufacturer N]
  check_hil.py canboat-sample (--sample PROGRAM | --log FILE) --analyzer PATH [--manufacturer N]

canboat-sample runs the proprietary and 128006 checks of `canboat` on the candump log PROGRAM
writes (tests/hil/can_sample.cpp: our encoder's frames) or on FILE, without the VM; every
proprietary PGN must be there, 128006 must carry a 0.5 s timeout and 126992 the sample's system
time. --manufacturer defaults to kManufacturerCode of hal/can/include/can/pgn.hpp.

Exit 0 pass, 1 fail, 77 skip (no VM results: the boot test was skipped).
"""
import argparse
import csv
import json
import os
import re
import subprocess
import sys
import tempfile

VESSELS = ["leader", "follower1", "follower2"]
SKIP = 77
failures = []


def check(ok, what):
    print(("  ok    " if ok else "  FAIL  ") + what)
    if not ok:
        failures.append(what)
    return ok


def read(path):
    with open(path) as f:
        return f.read()


def need_results(d):
    if not os.path.isfile(os.path.join(d, "timings.txt")):
        print(f"SKIP: no HIL results in {d} (the VM test hil_vm_boot was skipped or failed)")
        sys.exit(SKIP)


def window_mean_error(timeseries, start_s):
    sums = {v: 0.0 for v in VESSELS}
    n = 0
    with open(timeseries) as f:
        for row in csv.DictReader(f):
            if float(row["t_s"]) + 1e-9 < start_s:
                continue
            n += 1
            for v in VESSELS:
                sums[v] += float(row[v + "_error_m"])
    return {v: sums[v] / n for v in VESSELS} if n else None, n


def fw_counters(log_text):
    m = re.search(r"usv-fw: counters (.*)", log_text)
    return {k: int(v) for k, v in (kv.split("=") for kv in m.group(1).split())} if m else {}


def formation(a):
    d = os.path.join(a.results, "main")
    need_results(a.results)
    print(f"HIL formation run ({d}) against the offline MPC run ({a.offline})")
    check(read(os.path.join(d, "usv-sim.rc")).strip() == "0", "usv-sim hil exited 0")
    metrics_path = os.path.join(d, "metrics.json")
    if not check(os.path.isfile(metrics_path), "metrics.json written"):
        return
    m = json.loads(read(metrics_path))
    hil = m["hil"]
    expected = round(a.duration / m["period_s"])
    alive = read(os.path.join(d, "alive.txt")).split("\n")
    for i in range(3):
        log = read(os.path.join(d, f"fw{i}.log"))
        c = fw_counters(log)
        check(f"fw{i} alive" in alive, f"usv-fw {i} still running when the {a.duration:g} s run ended")
        check(read(os.path.join(d, f"fw{i}.rc")).strip() == "0", f"usv-fw {i} exited 0 on SIGTERM")
        check("on vcan0" in log and c.get("bus_sent", 0) > 0.95 * expected,
              f"usv-fw {i} ran on SocketCAN vcan0: {c.get('cycles')} cycles, {c.get('bus_sent')} frames sent, "
              f"{c.get('bus_received')} received")
        vs = hil["vessels"][VESSELS[i]]
        check(vs["commands_accepted"] >= 0.95 * expected and vs["status_frames"] >= 0.95 * expected,
              f"{VESSELS[i]}: {vs['commands_accepted']} commands and {vs['status_frames']} status frames reached "
              f"the simulator (>= 95 % of {expected})")
    check(hil["frames_rejected"] == 0, f"no frame rejected by the simulator ({hil['frames_rejected']})")
    print(f"  info  frames sent {hil['frames_sent']}, received {hil['frames_received']}, rejected "
          f"{hil['frames_rejected']}, ignored {hil['frames_ignored']}, send busy {hil['send_busy']}; ticks "
          f"{hil['ticks']}, overruns {hil['overruns']}, missed ticks {hil['missed_ticks']}, max latency "
          f"{hil['max_latency_s'] * 1e3:.1f} ms")
    for v in m["vessels"]:
        check(v["converged"], f"{v['name']} converged (final error {v['final_error_m']:.3f} m, msse "
              f"{v['msse_m']:.4f} m)")
    start = a.duration - a.window
    h, nh = window_mean_error(os.path.join(d, "timeseries.csv"), start)
    o, no = window_mean_error(os.path.join(a.offline, "timeseries.csv"), start)
    check(h is not None and o is not None and nh == no, f"same window t >= {start:g} s: {nh} vs {no} samples")
    if h is None or o is None:
        return
    for v in VESSELS:
        diff = h[v] - o[v]
        line = f"{v}: MSSE over t >= {start:g} s HIL {h[v]:.4f} m, offline {o[v]:.4f} m, difference {diff:+.4f} m"
        if v == "leader":
            print("  info  " + line)
        else:
            check(abs(diff) <= a.tolerance, line + f" (|.| <= {a.tolerance} m)")


def errors(a):
    d = os.path.join(a.results, "errors")
    need_results(a.results)
    if not os.path.isdir(d):
        print("SKIP: the VM ran without the error checks")
        sys.exit(SKIP)
    print(f"SocketCAN error handling ({d})")
    events = read(os.path.join(d, "events.txt"))
    print("  info  events (uptime s):\n" + "\n".join("        " + e for e in events.strip().split("\n")))
    probe = read(os.path.join(d, "probe.txt"))
    print("  info  txqueuelen 1 probe (cangen flood): " +
          ("ENOBUFS seen" if "No buffer space" in probe else "no ENOBUFS (vcan transmits synchronously)"))
    check(read(os.path.join(d, "usv-sim.rc")).strip() == "0", "usv-sim hil exited 0")
    m = json.loads(read(os.path.join(d, "metrics.json")))
    hil = m["hil"]
    expected = round(m["duration_s"] / m["period_s"])
    check("tbf on" in events and "vcan0 down" in events and "vcan0 up" in events, "all events happened")
    check(hil["send_busy"] > 0, f"simulator: ENOBUFS while the queue was full counted ({hil['send_busy']} frames)")
    # Not blocked: measured against the main run of the same VM minutes before (no faults), since
    # how many 10 ms ticks an emulated CPU misses depends on the host's load (4.4 % in a fault-free
    # run on a loaded 2-core host). A loop blocked by the 2 s of full queue or the 2 s of interface
    # down would miss at least 3 % more of the 30 s, and wake up over a second late.
    base = json.loads(read(os.path.join(a.results, "main", "metrics.json")))["hil"]
    base_fraction = base["missed_ticks"] / max(base["ticks"], 1)
    fraction = hil["missed_ticks"] / max(hil["ticks"], 1)
    check(fraction <= base_fraction + 0.03 and hil["max_latency_s"] < 1.0,
          f"simulator loop not blocked: {hil['missed_ticks']} of {hil['ticks']} ticks missed ({100 * fraction:.1f} %; "
          f"fault-free main run {100 * base_fraction:.1f} %, allowed + 3 points), largest wake-up latency "
          f"{hil['max_latency_s'] * 1e3:.0f} ms (< 1000)")
    check(hil["reopens"] >= 1, f"simulator reopened its socket after the interface came back ({hil['reopens']})")
    alive = read(os.path.join(d, "alive.txt")).split("\n")
    status = list(csv.DictReader(open(os.path.join(d, "status.csv"))))
    for i in range(3):
        name = VESSELS[i]
        log = read(os.path.join(d, f"fw{i}.log"))
        c = fw_counters(log)
        check(f"fw{i} alive" in alive and read(os.path.join(d, f"fw{i}.rc")).strip() == "0",
              f"usv-fw {i} survived and exited 0")
        check(c.get("send_busy", 0) > 0 and c.get("bus_tx_busy", 0) > 0,
              f"usv-fw {i}: ENOBUFS counted ({c.get('bus_tx_busy')} frames)")
        check(c.get("cycles", 0) >= expected,
              f"usv-fw {i}: loop not blocked ({c.get('cycles')} cycles, >= {expected}; max wake-up latency "
              f"{c.get('max_latency_ns', 0) / 1e6:.1f} ms)")
        check("is down; failsafe" in log and "is back" in log,
              f"usv-fw {i}: failsafe on interface down (bus_down), socket back after up "
              f"({c.get('bus_reopen_attempts')} reopen attempts)")
        mine = [r for r in status if r["vessel"] == name]
        check(len(mine) > 0 and mine[-1]["mode"] == "tracking",
              f"{name}: tracking again at the end (last status: {mine[-1]['mode'] if mine else None})")
        vs = hil["vessels"][name]
        check(vs["failsafe_entries"] >= 1, f"{name}: failsafe entries seen on the bus {vs['failsafe_entries']}, "
              f"reasons {vs['failsafe_reason_frames']}")
        if i == 1:
            check(c.get("decode_errors", 0) >= 5,
                  f"usv-fw 1: the 5 position frames with DLC 2 counted as decode errors ({c.get('decode_errors')})")
            check(vs["commands_rejected"] == 5,
                  f"simulator: the 5 force commands with DLC 3 rejected ({vs['commands_rejected']})")
    for v in m["vessels"]:
        print(f"  info  {v['name']}: final error {v['final_error_m']:.3f} m, converged {v['converged']}")


RESOLUTION = {  # canboatjs field -> (truth field, resolution)
    129025: {"Latitude": ("latitude_deg", 1e-7), "Longitude": ("longitude_deg", 1e-7)},
    127257: {"Yaw": ("yaw_rad", 1e-4), "Roll": ("roll_rad", 1e-4)},
    127251: {"Rate": ("rate_radps", 3.125e-8)},  # canboatjs prints it with 8 decimals: PRINTED
    130578: {"Longitudinal Speed, Water-referenced": ("water_longitudinal_mps", 1e-3),
             "Transverse Speed, Water-referenced": ("water_transverse_mps", 1e-3),
             "Longitudinal Speed, Ground-referenced": ("ground_longitudinal_mps", 1e-3),
             "Transverse Speed, Ground-referenced": ("ground_transverse_mps", 1e-3)},
}
# Half a unit of the last decimal canboatjs prints, where that is coarser than the field's resolution.
PRINTED = {(127251, "Rate"): 0.5e-8}


HERE = os.path.dirname(os.path.abspath(__file__))
# Our proprietary PGNs (docs/can.md): canboat has no definition of their data, so canboatjs decodes
# them only with --show-non-matches, as its generic proprietary PGN: Manufacturer Code, Industry Code
# and the data bytes.
PROPRIETARY = {0xFF10: "roll rate", 0xFF11: "force command", 0xFF12: "controller status",
               0x1FF10: "leader trajectory (fast-packet)"}
FAST_PACKET = {0x1FF10, 130578}
MANUFACTURER_BITS = 11
THRUSTER_TIMEOUT_RESOLUTION_S = 0.005  # 128006 Command Timeout, canboat.json Resolution
CANDUMP_LINE = re.compile(r"\((\d+\.\d+)\)\s+\S+\s+([0-9A-Fa-f]{8})#([0-9A-Fa-f]*)\s*$")


def our_manufacturer_code():
    text = read(os.path.join(HERE, "..", "..", "hal", "can", "include", "can", "pgn.hpp"))
    return int(re.search(r"kManufacturerCode\s*=\s*(\d+)\s*;", text).group(1))


def pgn_of(can_id):
    """PGN of a 29-bit identifier: EDP/DP, PF and, for PDU2 (PF >= 240), PS."""
    dp = (can_id >> 24) & 0x3
    pf = (can_id >> 16) & 0xFF
    ps = (can_id >> 8) & 0xFF
    return (dp << 16) | (pf << 8) | (ps if pf >= 240 else 0)


def logged_messages(log):
    """Messages per PGN in a candump -L log: single frames, and frame 0 of each fast-packet
    message (byte 0 index bits = 0). Also the sources each PGN came from."""
    counts, sources = {}, {}
    with open(log) as f:
        for line in f:
            m = CANDUMP_LINE.match(line)
            if not m:
                continue
            can_id, data = int(m.group(2), 16), m.group(3)
            pgn = pgn_of(can_id)
            if pgn in FAST_PACKET and (len(data) < 2 or int(data[:2], 16) & 0x1F) != 0:
                continue
            counts[pgn] = counts.get(pgn, 0) + 1
            sources.setdefault(pgn, set()).add(can_id & 0xFF)
    return counts, sources


def run_analyzer(analyzer, log):
    """analyzerjs on a candump -L file: (exit code, decoded messages, warning lines)."""
    p = subprocess.run([analyzer, "--file", log, "--show-warnings", "--show-non-matches"], capture_output=True,
                       text=True, timeout=600)
    warnings = [line for line in (p.stderr + "\n" + "\n".join(
        l for l in p.stdout.split("\n") if l and not l.startswith("{"))).split("\n") if line.strip()]
    messages = [json.loads(l) for l in p.stdout.split("\n") if l.startswith("{")]
    return p.returncode, messages, warnings


def check_proprietary(messages, log, manufacturer, required, cut_log):
    """Every proprietary message of the log decodes in canboatjs with our manufacturer code (a
    value, not one of the 11-bit field's not available / error / reserved raw values) and the
    marine industry; PGNs in `required` must be in the log. cut_log: the log was cut while the
    senders ran (the HIL run), so a fast-packet message per source may be incomplete. Returns the
    count per PGN."""
    limit = (1 << MANUFACTURER_BITS) - 1 - 3
    check(0 <= manufacturer <= limit, f"our manufacturer code {manufacturer} is a value (<= {limit}; "
          f"{limit + 1}..{limit + 3} are reserved, error, not available)")
    logged, sources = logged_messages(log)
    decoded = {pgn: 0 for pgn in PROPRIETARY}
    good = {pgn: 0 for pgn in PROPRIETARY}
    bad = []
    for msg in messages:
        pgn = msg.get("pgn")
        if pgn not in PROPRIETARY:
            continue
        decoded[pgn] += 1
        fields = msg.get("fields", {})
        code, industry = fields.get("Manufacturer Code"), fields.get("Industry Code")
        if code == manufacturer and industry == "Marine Industry":
            good[pgn] += 1
        else:
            bad.append(f"0x{pgn:X} src {msg.get('src')}: Manufacturer Code {code!r}, Industry Code {industry!r}")
    for pgn, name in PROPRIETARY.items():
        n = logged.get(pgn, 0)
        if n == 0:
            if pgn in required:
                check(False, f"PGN 0x{pgn:X} ({name}) in the log")
            else:
                print(f"  info  PGN 0x{pgn:X} ({name}) not in the log")
            continue
        # A fast-packet message cut by the end of the log does not complete: one per source.
        slack = len(sources.get(pgn, ())) if pgn in FAST_PACKET and cut_log else 0
        check(n - slack <= good[pgn] and decoded[pgn] <= n,
              f"PGN 0x{pgn:X} ({name}): {good[pgn]} of {n} logged messages decoded by canboatjs with "
              f"Manufacturer Code {manufacturer}, Marine Industry ({decoded[pgn]} decoded)")
    check(not bad, f"no proprietary message with another manufacturer or industry ({len(bad)}: {bad[:3]})")
    return good


def duration_s(text):
    """canboatjs prints DURATION fields as HH:MM:SS.fffff."""
    h, m, sec = text.split(":")
    return int(h) * 3600 + int(m) * 60 + float(sec)


def check_thruster_timeouts(messages, expected_s=None):
    """128006: canboatjs's Command Timeout equals our raw byte 5 times 5 ms (the codec's rule)."""
    seen, bad = 0, []
    for msg in messages:
        if msg.get("pgn") != 128006:
            continue
        seen += 1
        raw = int(msg["input"][0].split("#")[1][10:12], 16)
        got = msg.get("fields", {}).get("Command Timeout")
        want = raw * THRUSTER_TIMEOUT_RESOLUTION_S if raw <= 252 else None
        got_s = duration_s(got) if isinstance(got, str) else got
        if (want is None) != (got_s is None) or (want is not None and abs(got_s - want) > 1e-9) or (
                expected_s is not None and (got_s is None or abs(got_s - expected_s) > 1e-9)):
            bad.append(f"raw {raw}: canboatjs {got!r}, ours {want}")
    if seen == 0 and expected_s is None:
        print("  info  no 128006 in the log (allocation none)")
        return
    check(seen > 0 and not bad, f"128006: {seen} messages, canboatjs's Command Timeout = raw x 5 ms"
          + (f" = {expected_s:g} s" if expected_s is not None else "") + f" ({len(bad)} bad: {bad[:3]})")


def check_system_time(messages):
    """126992 of can_sample.cpp: canboatjs reads SID 7, GPS, 2024-03-01 12:34:56.7890 UTC."""
    want = {"SID": 7, "Source": "GPS", "Date": "2024.03.01", "Time": "12:34:56.78900"}
    got = [msg.get("fields", {}) for msg in messages if msg.get("pgn") == 126992]
    check(len(got) == 1 and all(got[0].get(k) == v for k, v in want.items()),
          f"126992: canboatjs reads {got} as {want}")


def canboat_sample(a):
    if not os.path.exists(a.analyzer):
        print(f"FAIL: {a.analyzer} missing: run tests/hil/install_decoder.sh")
        sys.exit(1)
    manufacturer = a.manufacturer if a.manufacturer is not None else our_manufacturer_code()
    with tempfile.TemporaryDirectory() as tmp:
        log = a.log
        if a.sample:
            log = os.path.join(tmp, "sample.log")
            with open(log, "w") as f:
                rc = subprocess.run([a.sample], stdout=f, timeout=60).returncode
            check(rc == 0, f"{a.sample} exit {rc}")
        print(f"canboatjs analyzerjs on {log}:")
        print("\n".join("        " + l.rstrip() for l in open(log)))
        code, messages, warnings = run_analyzer(a.analyzer, log)
        check(code == 0, f"analyzerjs exit {code}")
        check(not warnings, f"no warning from analyzerjs --show-warnings ({len(warnings)}: {warnings[:3]})")
        check_proprietary(messages, log, manufacturer, required=set(PROPRIETARY), cut_log=False)
        check_thruster_timeouts(messages, expected_s=0.5)
        if a.sample:
            check_system_time(messages)


def canboat(a):
    d = os.path.join(a.results, "main")
    need_results(a.results)
    if not os.path.exists(a.analyzer):
        print(f"FAIL: {a.analyzer} missing: run tests/hil/install_decoder.sh")
        sys.exit(1)
    log = os.path.join(d, "candump.log")
    print(f"canboatjs analyzerjs on {log}")
    truth = {}
    for r in csv.DictReader(open(os.path.join(d, "hil_truth.csv"))):
        key = (int(r["source"]), int(r["pgn"]))
        truth.setdefault(key, {}).setdefault(float(r["wall_s"]), {})[r["field"]] = (float(r["value"]), int(r["sid"]))
    times = {k: sorted(v) for k, v in truth.items()}
    code, all_messages, warnings = run_analyzer(a.analyzer, log)
    check(code == 0, f"analyzerjs exit {code}")
    check(not warnings, f"no warning from analyzerjs --show-warnings ({len(warnings)}: {warnings[:3]})")
    manufacturer = a.manufacturer if a.manufacturer is not None else our_manufacturer_code()
    check_proprietary(all_messages, log, manufacturer, required={0xFF10, 0xFF11, 0xFF12}, cut_log=True)
    check_thruster_timeouts(all_messages)
    decoded = {pgn: 0 for pgn in RESOLUTION}
    worst = {}
    skews = []
    bad = []
    unmatched = 0
    # Matching a decoded message to the publication it came from: 127257 and 127251 by SID, 130578
    # by its fast-packet sequence counter (truth column sid), each the nearest in time among equal
    # counters; 129025 has no SID: it is the publication of the next 127257 from the same source in
    # the log (the simulator writes a vessel's position frame just before its attitude frame).
    messages = [m for m in all_messages if m["pgn"] in RESOLUTION and m["src"] in (0x20, 0x21, 0x22)]
    def stamp_of(msg):
        return float(re.match(r"\((\d+\.\d+)\)", msg["input"][0]).group(1))
    def nearest(src, pgn, counter, stamp):
        best = None
        for w in times.get((src, pgn), []):
            if abs(w - stamp) > 2.0:
                continue
            if next(iter(truth[(src, pgn)][w].values()))[1] != counter:
                continue
            if best is None or abs(w - stamp) < abs(best - stamp):
                best = w
        return best
    pending = {}
    matched = []
    for msg in messages:
        pgn, src, stamp = msg["pgn"], msg["src"], stamp_of(msg)
        if pgn == 129025:
            pending.setdefault(src, []).append(msg)
            continue
        if pgn == 130578:
            counter = int(msg["input"][0].split("#")[1][:2], 16) >> 5
        else:
            counter = msg["fields"].get("SID")
        w = nearest(src, pgn, counter, stamp)
        if w is None:
            unmatched += 1
            continue
        matched.append((msg, w))
        if pgn == 127257:
            for pos in pending.pop(src, [])[-1:]:
                if w in truth.get((src, 129025), {}):
                    matched.append((pos, w))
                else:
                    unmatched += 1
    unmatched += sum(len(v) for v in pending.values())
    for msg, w in matched:
        pgn, src, stamp = msg["pgn"], msg["src"], stamp_of(msg)
        skews.append(stamp - w)
        fields = truth[(src, pgn)][w]
        decoded[pgn] += 1
        for name, (tfield, res) in RESOLUTION[pgn].items():
            if name not in msg["fields"]:
                bad.append(f"{pgn} src {src} at {stamp}: field {name} missing")
                continue
            err = abs(float(msg["fields"][name]) - fields[tfield][0])
            worst[(pgn, name)] = max(worst.get((pgn, name), 0.0), err / res)
            if err > 0.5 * res * (1 + 1e-6) + PRINTED.get((pgn, name), 0.0) + 1e-12:
                bad.append(f"{pgn} src {src} at {stamp}: {name} {msg['fields'][name]} vs truth {fields[tfield][0]}")
    published = {pgn: sum(len(times.get((s, pgn), [])) for s in (0x20, 0x21, 0x22)) for pgn in RESOLUTION}
    for pgn in RESOLUTION:
        check(decoded[pgn] > 0 and decoded[pgn] >= published[pgn] - 6,
              f"PGN {pgn}: {decoded[pgn]} messages decoded and matched of {published[pgn]} published")
    check(unmatched == 0, f"every decoded message of the four PGNs matched a truth record ({unmatched} unmatched)")
    check(not bad, f"every decoded field within half its resolution of the truth ({len(bad)} bad: {bad[:3]})")
    for (pgn, name), w in sorted(worst.items()):
        print(f"  info  {pgn} {name}: worst |decoded - truth| = {w:.3f} resolution")
    if skews:
        print(f"  info  time skew candump - truth: min {min(skews) * 1e3:.3f} ms, max {max(skews) * 1e3:.3f} ms, "
              f"mean {sum(skews) / len(skews) * 1e3:.3f} ms over {len(skews)} messages")


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("what", choices=["formation", "errors", "canboat", "canboat-sample"])
    ap.add_argument("--results")
    ap.add_argument("--sample")
    ap.add_argument("--log")
    ap.add_argument("--manufacturer", type=int)
    ap.add_argument("--offline")
    ap.add_argument("--analyzer")
    ap.add_argument("--duration", type=float, default=40.0)
    ap.add_argument("--window", type=float, default=20.0)
    ap.add_argument("--tolerance", type=float, default=0.05)
    a = ap.parse_args()
    if (a.what == "canboat-sample") != ((a.sample is None) != (a.log is None)) or (
            a.what != "canboat-sample" and not a.results):
        ap.error("canboat-sample needs one of --sample, --log; the others need --results")
    {"formation": formation, "errors": errors, "canboat": canboat, "canboat-sample": canboat_sample}[a.what](a)
    print("PASS" if not failures else f"FAILED: {len(failures)} check(s)")
    sys.exit(1 if failures else 0)


if __name__ == "__main__":
    main()
