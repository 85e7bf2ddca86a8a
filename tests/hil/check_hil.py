#!/usr/bin/env python3
"""Checks of the HIL virtual machine's results (docs/hil.md). Standard library only.

  check_hil.py formation --results DIR --offline DIR [--duration 40] [--window 20] [--tolerance 0.05]
  check_hil.py sensors   --results DIR --offline DIR [--duration 40] [--window 20] [--tolerance 0.01]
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


def fw_counters(log_text, line="counters"):
    """The key=value counters of usv-fw's exit line `usv-fw: counters ...` (line "counters") or
    `usv-fw: link ...` (line "link")."""
    m = re.search(r"usv-fw: " + line + r" (\w+=.*)", log_text)
    return {k: int(v) for k, v in (kv.split("=") for kv in m.group(1).split())} if m else {}


CANDUMP_BUS_LINE = re.compile(r"\((\d+\.\d+)\)\s+(\S+)\s+([0-9A-Fa-f]{8})#([0-9A-Fa-f]*)\s*$")
BUSES = 3  # vcan0, vcan1, vcan2: one per vessel


def candump_logs(d):
    """The per-bus candump -L logs of a run: candump<i>.log of vcan<i>."""
    return [os.path.join(d, f"candump{i}.log") for i in range(BUSES)]


def merged_log(d, tmp):
    """The three buses' logs in one candump -L file, in time order (each line keeps its
    interface), for the decoder: what a logger on all three buses would have written."""
    lines = []
    for path in candump_logs(d):
        with open(path) as f:
            for line in f:
                m = CANDUMP_BUS_LINE.match(line)
                if m:
                    lines.append((float(m.group(1)), line if line.endswith("\n") else line + "\n"))
    lines.sort(key=lambda x: x[0])
    out = os.path.join(tmp, "candump-all.log")
    with open(out, "w") as f:
        f.writelines(l for _, l in lines)
    return out


def netem_spec(d):
    """The netem settings of the run (netem.txt's first line `spec ...`): (delay s, loss), or
    (0, 0) for none."""
    text = read(os.path.join(d, "netem.txt"))
    spec = text.split("\n")[0].removeprefix("spec ").strip()
    delay = re.search(r"delay\s+([\d.]+)(us|ms|s)\b", spec)
    loss = re.search(r"loss\s+([\d.]+)%", spec)
    scale = {"us": 1e-6, "ms": 1e-3, "s": 1.0}
    return spec, (float(delay.group(1)) * scale[delay.group(2)] if delay else 0.0), (
        float(loss.group(1)) / 100 if loss else 0.0)


def netem_stats(text, marker):
    """Packets sent and dropped by lo's root qdisc in the `tc -s qdisc show` after marker."""
    part = text.split("\n" + marker + "\n", 1)
    if len(part) < 2:
        return None
    m = re.search(r"Sent \d+ bytes (\d+) pkt \(dropped (\d+)", part[1])
    return (int(m.group(1)), int(m.group(2))) if m else None


def bus_separation(d):
    """No frame of one vessel's bus on another's: every frame of candump<i>.log was seen on vcan<i>
    and comes from vessel i's sensors (0x20 + i, the simulator) or controller (0x10 + i, its
    usv-fw); both are there, with the GNSS time (126992); the leader's trajectory (0x1FF10) is on
    no bus (it crosses the fleet link)."""
    for i, path in enumerate(candump_logs(d)):
        ifaces, sources, pgns, n = {}, {}, {}, 0
        with open(path) as f:
            for line in f:
                m = CANDUMP_BUS_LINE.match(line)
                if not m:
                    continue
                n += 1
                can_id = int(m.group(3), 16)
                ifaces[m.group(2)] = ifaces.get(m.group(2), 0) + 1
                sources[can_id & 0xFF] = sources.get(can_id & 0xFF, 0) + 1
                pgns[(can_id & 0xFF, pgn_of(can_id))] = pgns.get((can_id & 0xFF, pgn_of(can_id)), 0) + 1
        own = {0x10 + i, 0x20 + i}
        foreign = {f"0x{s:02X}": c for s, c in sources.items() if s not in own}
        check(n > 0 and list(ifaces) == [f"vcan{i}"] and not foreign and all(sources.get(s, 0) > 0 for s in own),
              f"vcan{i}: {n} frames, all on vcan{i} ({ifaces}), from vessel {i}'s controller 0x{0x10 + i:02X} "
              f"({sources.get(0x10 + i, 0)}) and sensors 0x{0x20 + i:02X} ({sources.get(0x20 + i, 0)}) only; "
              f"other sources: {foreign or 'none'}")
        check(pgns.get((0x20 + i, 126992), 0) > 0,
              f"vcan{i}: GNSS time (126992) from 0x{0x20 + i:02X}: {pgns.get((0x20 + i, 126992), 0)} frames")
        trajectory = sum(c for (s, pgn), c in pgns.items() if pgn == 0x1FF10)
        check(trajectory == 0, f"vcan{i}: no leader trajectory frame (0x1FF10) on the bus ({trajectory})")


def gnss_time_spread(d):
    """How far each vessel's GNSS time is off: every 126992 on vcan<i> carries the simulator's
    time, and its candump stamp (the kernel's, the same for every socket, usv-fw's included) is
    when it reached the bus. usv-fw takes its GNSS offset from the latest frame, so the spread of
    stamp - time over the frames is the error of that offset (the first frame: the minimum).
    Reported: it bounds how far a follower's idea of the leader's trajectory age is off."""
    for i, path in enumerate(candump_logs(d)):
        offsets = []
        with open(path) as f:
            for line in f:
                m = CANDUMP_BUS_LINE.match(line)
                if not m or pgn_of(int(m.group(3), 16)) != 126992 or len(m.group(4)) < 16:
                    continue
                data = bytes.fromhex(m.group(4))
                days = int.from_bytes(data[2:4], "little")
                seconds = int.from_bytes(data[4:8], "little") * 1e-4
                offsets.append(float(m.group(1)) - (days * 86400 + seconds))
        if offsets:
            late = sorted(1e3 * (o - min(offsets)) for o in offsets)
            print(f"  info  vcan{i}: 126992 stamp - its time over {len(late)} frames, above the least: median "
                  f"{late[len(late) // 2]:.2f} ms, 90 % {late[int(0.9 * len(late))]:.2f} ms, max {late[-1]:.2f} ms")


def link_checks(d, expected, loss, what="formation"):
    """The fleet link's counters each usv-fw printed at exit (`usv-fw: link ...`): nothing refused
    but, rarely, a datagram too old; each vessel accepted what the others sent it less the link's
    loss (netem on lo: each datagram to each peer crosses it once); every follower took the
    leader's trajectories and was seldom degraded."""
    links = [fw_counters(read(os.path.join(d, f"fw{i}.log")), "link") for i in range(3)]
    if not check(all(links), f"every usv-fw printed its link counters ({[bool(l) for l in links]})"):
        return
    peers = 2  # `sent` counts datagrams; each goes to both peers, as its own UDP datagram
    for i, c in enumerate(links):
        print(f"  info  usv-fw {i} link: " + " ".join(f"{k}={v}" for k, v in c.items()))
        refused = {k: c.get(k, 0) for k in ("malformed", "bad_mac", "unknown_sender", "own_id", "wrong_role",
                                            "replayed", "from_the_future")}
        check(not any(refused.values()) and c.get("too_old", 0) <= 0.01 * max(c.get("accepted", 0), 1),
              f"usv-fw {i}: link accepted {c.get('accepted')}, nothing refused ({refused}), too old "
              f"{c.get('too_old')} (<= 1 % of the accepted)")
        offered = sum(links[s]["sent"] for s in range(3) if s != i)
        ratio = c.get("accepted", 0) / max(offered, 1)
        check(abs(ratio - (1 - loss)) <= 0.05,
              f"usv-fw {i}: accepted {c.get('accepted')} of the {offered:.0f} datagrams the others sent it = "
              f"{100 * ratio:.1f} % (1 - loss = {100 * (1 - loss):.0f} % +- 5 points: the loss applied once per "
              f"datagram)")
        if i == 0:
            check(c.get("sent", 0) >= 0.9 * 2 * expected,
                  f"leader: {c.get('sent')} datagrams sent, each to its {peers} peers (a trajectory and a beacon "
                  f"per cycle: >= 90 % of {2 * expected})")
        else:
            taken = c.get("trajectories_taken", 0)
            check(taken >= 0.75 * (1 - loss) * expected,
                  f"follower {i}: {taken} leader trajectories taken (>= 75 % of the {(1 - loss) * expected:.0f} "
                  f"the lossy link delivers in {expected} cycles)")
            cycles = fw_counters(read(os.path.join(d, f"fw{i}.log"))).get("cycles", 0)
            check(c.get("degraded_cycles", 0) <= 0.05 * max(cycles, 1),
                  f"follower {i}: {c.get('degraded_cycles')} of {cycles} cycles degraded (trajectory older than "
                  f"link.degraded_after_s; <= 5 %)")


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
        check(f"on vcan{i}," in log and c.get("bus_sent", 0) > 0.95 * expected,
              f"usv-fw {i} ran on SocketCAN vcan{i}: {c.get('cycles')} cycles, {c.get('bus_sent')} frames sent, "
              f"{c.get('bus_received')} received")
        vs = hil["vessels"][VESSELS[i]]
        check(vs["commands_accepted"] >= 0.95 * expected and vs["status_frames"] >= 0.95 * expected,
              f"{VESSELS[i]}: {vs['commands_accepted']} commands and {vs['status_frames']} status frames reached "
              f"the simulator (>= 95 % of {expected})")
    check(hil["frames_rejected"] == 0, f"no frame rejected by the simulator ({hil['frames_rejected']})")
    key = read(os.path.join(d, "key.txt")).split()
    check(key == ["600", "32"], f"fleet key made in the VM: mode {key[0] if key else None}, "
          f"{key[1] if len(key) > 1 else None} bytes (600, 32)")
    bus_separation(d)
    gnss_time_spread(d)
    spec, delay_s, loss = netem_spec(d)
    netem_text = read(os.path.join(d, "netem.txt"))
    print(f"  info  fleet link: UDP on 127.0.0.1, netem on lo: {spec}")
    if spec != "none":
        check("netem" in netem_text.split("before")[0], "netem qdisc on lo")
        ping = read(os.path.join(d, "ping.txt"))
        rtt = re.search(r"min/avg/max = ([\d.]+)/([\d.]+)/([\d.]+)", ping)
        lost = re.search(r"(\d+)% packet loss", ping)
        check(rtt is not None and 2 * delay_s * 1e3 - 1 <= float(rtt.group(1)) <= 2 * delay_s * 1e3 + 100,
              f"ping 127.0.0.1 round trip {rtt.group(0) if rtt else None} ms: two crossings of lo's netem "
              f"(2 x {delay_s * 1e3:g} ms; {lost.group(1) if lost else '?'} % of 10 lost)")
        before, after = netem_stats(netem_text, "before"), netem_stats(netem_text, "after")
        if before and after:
            sent, dropped = after[0] - before[0], after[1] - before[1]
            share = dropped / max(sent + dropped, 1)
            print(f"  info  netem on lo during the run: {sent} packets passed, {dropped} dropped "
                  f"({100 * share:.1f} %, spec {100 * loss:g} %)")
    link_checks(d, expected, loss)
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

# The standard sensor set (docs/sensing.md): no two-axis log (130578), no paddle wheel (128259).
NOT_STANDARD = {130578: "two-axis speed log", 128259: "water speed (paddle wheel)"}
ESTIMATOR_ON = "estimator = on"
# The rtk profile's streams (sim_host/sensing.cpp, plant::SensorProfile): position 10 Hz (129029
# and 129025: two samples), COG/SOG 10, heading 10, attitude 20, rate of turn 20, roll rate 20.
RTK_SAMPLES_PER_S = 100


def sensors(a):
    """The sensors run (usv-sim hil --sensors rtk): every vessel's MSSE within --tolerance of the
    offline `usv-sim run --sensors rtk` of the same seed, case and duration; every usv-fw on its
    estimator, never in failsafe; nothing of the log sensors on any bus (candump, filtered on
    126992, 130578 and 128259, and the simulator's truth file)."""
    d = os.path.join(a.results, "sensors")
    need_results(a.results)
    if not os.path.isdir(d):
        print("SKIP: the VM ran without the sensors run (--sensors-duration 0)")
        sys.exit(SKIP)
    print(f"HIL sensors run ({d}) against the offline rtk run ({a.offline})")
    check(read(os.path.join(d, "usv-sim.rc")).strip() == "0", "usv-sim hil --sensors exited 0")
    m = json.loads(read(os.path.join(d, "metrics.json")))
    o = json.loads(read(os.path.join(a.offline, "metrics.json")))
    hil = m["hil"]
    expected = round(a.duration / m["period_s"])
    check(m.get("sensors") == o.get("sensors") == "rtk" and m.get("sensor_seed") == o.get("sensor_seed") is not None,
          f"the same sensors and seed: HIL {m.get('sensors')} seed {m.get('sensor_seed')}, offline "
          f"{o.get('sensors')} seed {o.get('sensor_seed')}")
    check(abs(m["duration_s"] - o["duration_s"]) < 1e-9 and m.get("case") == o.get("case"),
          f"the same case and duration ({m.get('case')}, {m['duration_s']} s; offline {o.get('case')}, "
          f"{o['duration_s']} s)")
    alive = read(os.path.join(d, "alive.txt")).split("\n")
    for i in range(3):
        name = VESSELS[i]
        log = read(os.path.join(d, f"fw{i}.log"))
        c = fw_counters(log)
        est = fw_counters(log, "estimator")
        check(f"fw{i} alive" in alive and read(os.path.join(d, f"fw{i}.rc")).strip() == "0",
              f"usv-fw {i} ran the whole run and exited 0 on SIGTERM")
        conf = read(os.path.join(d, f"vessel{i}.conf"))
        check(ESTIMATOR_ON in conf.split("\n"), f"usv-fw {i}'s configuration (the VM's copy) has {ESTIMATOR_ON}")
        check(bool(est) and est.get("position_north_fused", 0) > 0.9 * expected and est.get("cog_fused", 0) > 0,
              f"usv-fw {i} steered by its estimator: " + " ".join(f"{k}={v}" for k, v in est.items()))
        check(est.get("log_surge_fused", 1) == 0 and est.get("log_sway_fused", 1) == 0 and
              est.get("speed_through_water_fused", 1) == 0 and est.get("divergence_resets", 1) == 0,
              f"usv-fw {i}: nothing of the logs fused (130578 {est.get('log_surge_fused')}/{est.get('log_sway_fused')}, "
              f"128259 {est.get('speed_through_water_fused')}), no divergence reset ({est.get('divergence_resets')})")
        check(c.get("failsafe_entries", 1) == 0 and c.get("decode_errors", 1) == 0,
              f"usv-fw {i}: {c.get('failsafe_entries')} failsafe entries, {c.get('decode_errors')} decode errors, "
              f"{c.get('cycles')} cycles")
        vs = hil["vessels"][name]
        check(vs["failsafe_entries"] == 0 and vs["failsafe_status_frames"] == 0 and
              vs["commands_accepted"] >= 0.95 * expected,
              f"{name}: no failsafe on the bus ({vs['failsafe_entries']} entries, {vs['failsafe_status_frames']} "
              f"status frames, reasons {vs['failsafe_reason_frames']}); {vs['commands_accepted']} commands (>= 95 % "
              f"of {expected})")
        s_ = m.get("sensing", {}).get(name, {})
        check(s_.get("samples_published", 0) >= 0.95 * RTK_SAMPLES_PER_S * a.duration and
              s_.get("queue_overflows", 1) == 0,
              f"{name}: {s_.get('samples_published')} sensor samples published ({s_.get('frames_sent')} frames; >= 95 % "
              f"of the rtk profile's {RTK_SAMPLES_PER_S} a second), queue overflows {s_.get('queue_overflows')}")
    check(hil["frames_rejected"] == 0 and hil["sensor_encode_failures"] == 0,
          f"no frame rejected ({hil['frames_rejected']}), no sample the codec could not encode "
          f"({hil['sensor_encode_failures']})")
    # The bus: candump on each vcan<i> kept 126992, 130578 and 128259 (kernel filters); 126992 at
    # 1 Hz shows the filter passes what it should.
    for i, path in enumerate(candump_logs(d)):
        counts = {}
        with open(path) as f:
            for line in f:
                mm = CANDUMP_BUS_LINE.match(line)
                if mm:
                    pgn = pgn_of(int(mm.group(3), 16))
                    counts[pgn] = counts.get(pgn, 0) + 1
        check(counts.get(126992, 0) >= 0.8 * a.duration and not any(counts.get(p, 0) for p in NOT_STANDARD),
              f"vcan{i}: 126992 {counts.get(126992, 0)} frames (>= {0.8 * a.duration:.0f}: the filter works), "
              + ", ".join(f"{p} ({n}) {counts.get(p, 0)}" for p, n in NOT_STANDARD.items()))
    published = {}
    for r in csv.DictReader(open(os.path.join(d, "hil_truth.csv"))):
        published[int(r["pgn"])] = published.get(int(r["pgn"]), 0) + 1
    print("  info  truth rows per PGN: " + ", ".join(f"{p} {n}" for p, n in sorted(published.items())))
    check(not any(published.get(p, 0) for p in NOT_STANDARD) and all(
          published.get(p, 0) > 0 for p in (129025, 129029, 129026, 127250, 127257, 127251, 0xFF10)),
          "the simulator published the standard set (129025, 129029, 129026, 127250, 127257, 127251, roll rate) "
          "and no 130578 or 128259")
    print(f"  info  ticks {hil['ticks']}, overruns {hil['overruns']}, missed ticks {hil['missed_ticks']} "
          f"({100 * hil['missed_ticks'] / max(hil['ticks'], 1):.1f} %), max latency {hil['max_latency_s'] * 1e3:.1f} ms")
    # The MSSE as hil_formation takes it: the mean error over t >= duration - window (20 s), the
    # same samples in both runs. metrics.json's msse_m starts at each run's convergence instant,
    # so it holds a different stretch of the approach in each, whose length under the emulated
    # CPU depends on how late the first MPC steps were (docs/hil.md, "Sensors run, measured"):
    # reported beside it, not checked.
    start = a.duration - a.window
    h, nh = window_mean_error(os.path.join(d, "timeseries.csv"), start)
    w, nw = window_mean_error(os.path.join(a.offline, "timeseries.csv"), start)
    if not check(h is not None and w is not None and nh == nw, f"same window t >= {start:g} s: {nh} vs {nw} samples"):
        return
    offline = {v["name"]: v for v in o["vessels"]}
    for v in m["vessels"]:
        ov = offline[v["name"]]
        diff = h[v["name"]] - w[v["name"]]
        check(v["converged"] and abs(diff) <= a.tolerance,
              f"{v['name']}: MSSE over t >= {start:g} s HIL {h[v['name']]:.4f} m, offline {w[v['name']]:.4f} m, "
              f"difference {diff:+.4f} m (|.| <= {a.tolerance} m; converged {v['converged']})")
        print(f"  info  {v['name']}: metrics.json msse_m (from each run's convergence instant: HIL "
              f"{v['convergence_s']} s, offline {ov['convergence_s']} s) HIL {v['msse_m']:.4f} m, offline "
              f"{ov['msse_m']:.4f} m, difference {v['msse_m'] - ov['msse_m']:+.4f} m")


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
    # The faults are applied to every vessel's bus (queue full, interface down and up), the short
    # frames to vessel 1's bus: each usv-fw meets each fault on its own bus.
    check(all(f"tbf on vcan{i}" in events and f"vcan{i} down" in events and f"vcan{i} up" in events
              for i in range(BUSES)) and "wrong-dlc" in events,
          "all events happened, on every bus (tbf on, down, up on vcan0, vcan1, vcan2; wrong DLC on vcan1)")
    check(hil["send_busy"] > 0, f"simulator: ENOBUFS while the queue was full counted ({hil['send_busy']} frames)")
    # Not blocked: measured against the main run of the same VM minutes before (no faults), since
    # how many 10 ms ticks an emulated CPU misses depends on the host's load (4.4 % in a fault-free
    # run on a loaded 2-core host). A loop blocked by the 2 s of full queue or the 2 s of interface
    # down would miss at least 13 % more of the 30 s, and wake up over a second late. The load of
    # the host changes between the two runs too: measured on a 2-core host with a build beside
    # the VM, 8.8 % in the main run and 13.9 % in this one with nothing blocked (largest
    # latency 174 ms). Allowed: the main run's fraction plus the larger of 3 points and that
    # fraction again, and never a wake-up a second late.
    base = json.loads(read(os.path.join(a.results, "main", "metrics.json")))["hil"]
    base_fraction = base["missed_ticks"] / max(base["ticks"], 1)
    fraction = hil["missed_ticks"] / max(hil["ticks"], 1)
    allowed = base_fraction + max(0.03, base_fraction)
    check(fraction <= allowed and hil["max_latency_s"] < 1.0,
          f"simulator loop not blocked: {hil['missed_ticks']} of {hil['ticks']} ticks missed ({100 * fraction:.1f} %; "
          f"fault-free main run {100 * base_fraction:.1f} %, allowed {100 * allowed:.1f} %), largest wake-up latency "
          f"{hil['max_latency_s'] * 1e3:.0f} ms (< 1000)")
    check(hil["reopens"] >= BUSES,
          f"simulator reopened its sockets after the interfaces came back ({hil['reopens']}, >= one per bus)")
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
        # Back to tracking after the interface came back: 2 s of tracking in a row after the
        # interface-down gap (the longest silence of the vessel's status frames: none cross a down
        # interface). The very last status is not the test: on a starved host a late publication
        # near the end can make a sensor stale once more (docs/hil.md).
        times = [float(r["t_s"]) for r in mine]
        gap = max(range(len(times) - 1), key=lambda k: times[k + 1] - times[k]) if len(times) > 1 else -1
        after = mine[gap + 1:]
        run = best = 0
        for r in after:
            run = run + 1 if r["mode"] == "tracking" else 0
            best = max(best, run)
        check(best >= 20,
              f"{name}: tracking again after the interface came back ({best} status frames in a row, >= 20; "
              f"last status: {mine[-1]['mode'] if mine else None})")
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
    for i in range(3):
        c = fw_counters(read(os.path.join(d, f"fw{i}.log")), "link")
        print(f"  info  usv-fw {i} link: " + " ".join(f"{k}={v}" for k, v in c.items()))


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
    tmp = tempfile.TemporaryDirectory()
    log = merged_log(d, tmp.name)
    print(f"canboatjs analyzerjs on {', '.join(candump_logs(d))} (merged in time order: {log})")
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
    ap.add_argument("what", choices=["formation", "sensors", "errors", "canboat", "canboat-sample"])
    ap.add_argument("--results")
    ap.add_argument("--sample")
    ap.add_argument("--log")
    ap.add_argument("--manufacturer", type=int)
    ap.add_argument("--offline")
    ap.add_argument("--analyzer")
    ap.add_argument("--duration", type=float, default=40.0)
    ap.add_argument("--window", type=float, default=20.0)
    ap.add_argument("--tolerance", type=float)
    a = ap.parse_args()
    if (a.what == "canboat-sample") != ((a.sample is None) != (a.log is None)) or (
            a.what != "canboat-sample" and not a.results):
        ap.error("canboat-sample needs one of --sample, --log; the others need --results")
    if a.tolerance is None:  # formation: with the link's delay and loss; sensors: issue 20's criterion
        a.tolerance = 0.01 if a.what == "sensors" else 0.05
    {"formation": formation, "sensors": sensors, "errors": errors, "canboat": canboat, "canboat-sample": canboat_sample}[a.what](a)
    print("PASS" if not failures else f"FAILED: {len(failures)} check(s)")
    sys.exit(1 if failures else 0)


if __name__ == "__main__":
    main()
