#!/usr/bin/env python3
"""Assembles results/bench.json from the outputs of ./run.sh bench and prints the summary table.

usage: bench_summary.py OUTDIR MACHINE_TEXT
OUTDIR holds usv-bench.json (Google Benchmark, repetitions), formation_cpu<i>.json (the formation
step pinned to CPU i; optional), loop_0.1.json and loop_0.01.json
(usv-fw --bench-loop --json), callgrind_<what>.out + callgrind_<what>.json (usv-bench-driver
instructions), memory.json (usv-bench-driver memory), size.txt (size usv-fw).
"""
import json
import os
import re
import statistics
import sys


def load(path):
    with open(path) as f:
        return json.load(f)


def bench_runs(gb):
    """name -> list of the per-repetition iteration entries."""
    runs = {}
    for b in gb["benchmarks"]:
        if b.get("run_type") != "iteration":
            continue
        runs.setdefault(b["run_name"], []).append(b)
    return runs


def stat(values):
    values = list(values)
    med = statistics.median(values)
    return {"median": med, "min": min(values), "max": max(values),
            "spread_pct": 100.0 * (max(values) - min(values)) / med if med else 0.0, "n": len(values)}


def to_us(entry, key):
    v = entry[key]
    unit = entry.get("time_unit", "ns")
    return v * {"ns": 1e-3, "us": 1.0, "ms": 1e3, "s": 1e6}[unit]


# Issue 19: the MPC step with two neighbours' rows may cost at most what the step without rows did
# when the rows came (408 299 instructions, mpc_step_instructions then).
SEPARATION_BUDGET_INSTRUCTIONS = 408299


def callgrind_total(path):
    with open(path) as f:
        for line in f:
            m = re.match(r"^totals:\s+(\d+)", line)  # the events collected (summary: is 0 with toggles)
            if m:
                return int(m.group(1))
    raise SystemExit(f"bench_summary: no totals in {path}")


def main():
    out, machine = sys.argv[1], sys.argv[2]
    gb = load(os.path.join(out, "usv-bench.json"))
    runs = bench_runs(gb)

    def time_stat(name):
        # CPU time of the process per iteration: on a shared host the wall time of a tight loop
        # also counts the slices other processes ran in; the per-step distributions of the
        # manual-time benchmarks (p50 counters) are robust to that instead.
        return stat(to_us(e, "cpu_time") for e in runs[name])

    def counter_stat(name, key):
        return stat(e[key] for e in runs[name])

    r = {"machine": machine, "context": gb.get("context", {})}
    figures = {}
    figures["qp_cold_median_us"] = time_stat("BM_QP_Cold/base_ltv")
    figures["qp_warm_median_us"] = time_stat("BM_QP_Warm/base_ltv")
    for v in range(3):
        figures[f"mpc_step_vessel{v}_p50_us"] = counter_stat(f"BM_MPC_Step/vessel:{v}/manual_time", "p50_us")
        figures[f"mpc_step_vessel{v}_p99_us"] = counter_stat(f"BM_MPC_Step/vessel:{v}/manual_time", "p99_us")
    figures["formation_step_p50_us"] = counter_stat("BM_Formation_NmpcStep/manual_time", "p50_us")
    figures["formation_step_p99_us"] = counter_stat("BM_Formation_NmpcStep/manual_time", "p99_us")
    figures["formation_step_max_us"] = counter_stat("BM_Formation_NmpcStep/manual_time", "max_us")
    figures["formation_step_cpu_p50_us"] = counter_stat("BM_Formation_NmpcStep/manual_time", "cpu_p50_us")
    figures["formation_step_cpu_p99_us"] = counter_stat("BM_Formation_NmpcStep/manual_time", "cpu_p99_us")
    figures["formation_step_cpu_max_us"] = counter_stat("BM_Formation_NmpcStep/manual_time", "cpu_max_us")
    for v in range(3):
        figures[f"mpc_step_vessel{v}_cpu_p99_us"] = counter_stat(f"BM_MPC_Step/vessel:{v}/manual_time", "cpu_p99_us")
    fleet = {}  # the formation step of 2, 4, 8 followers, and per vessel
    for n in (2, 4, 8):
        name = f"BM_Formation_Fleet/followers:{n}/manual_time"
        if name in runs:
            fleet[str(n)] = {k: counter_stat(name, k)["median"]
                             for k in ("p50_us", "p99_us", "per_vessel_p50_us", "per_vessel_p99_us")}
    figures["formation_fleet"] = fleet
    # Follower 1's MPC step of the case 3 replay given 0, 2, 8 neighbours' separation rows
    # (BM_MPC_Separation; usv-bench-separation has the same inside the neighbours' buffers).
    separation = {}
    for n in ("0", "2", "8"):
        name = f"BM_MPC_Separation/neighbours:{n}/manual_time"
        if name in runs:
            separation[n] = {k: counter_stat(name, k)["median"] for k in ("p50_us", "p99_us") if k in runs[name][0]}
    figures["separation_step"] = separation
    # The estimator's step (issue 20): 10 ms steps of the estimator's test bench, with and
    # without a GNSS outage (BM_Estimator_Step).
    estimator = {}
    for outage in (0, 1):
        name = f"BM_Estimator_Step/outage:{outage}/manual_time"
        if name in runs:
            estimator[f"outage{outage}"] = {k: counter_stat(name, k)["median"] for k in ("p50_us", "p99_us")
                                            if k in runs[name][0]}
    figures["estimator_step"] = estimator
    figures["firmware_cycle_p50_us"] = counter_stat("BM_Formation_FirmwareCycle/manual_time", "p50_us")
    figures["firmware_cycle_p99_us"] = counter_stat("BM_Formation_FirmwareCycle/manual_time", "p99_us")
    stages = {}
    for v in range(3):
        e = runs[f"BM_MPC_Stages/vessel:{v}/manual_time"]
        stages[f"vessel{v}"] = {k: statistics.median(x[k] for x in e) for k in sorted(e[0]) if k.endswith("_us")}
    horizon = {}
    for np_ in (7, 10, 15, 20, 30):
        name = f"BM_MPC_Horizon<{np_}>/manual_time"
        horizon[str(np_)] = {"p50_us": counter_stat(name, "p50_us")["median"],
                             "p99_us": counter_stat(name, "p99_us")["median"],
                             "qp_iterations": statistics.median(x["qp_iterations"] for x in runs[name])}
    can = {name: time_stat(name)["median"] * 1e3 for name in runs if name.startswith("BM_CAN_")}

    pinned = {}  # formation step pinned to each CPU (run_bench.sh), p50 / p99 medians
    cpu = 0
    while os.path.exists(os.path.join(out, f"formation_cpu{cpu}.json")):
        entries = bench_runs(load(os.path.join(out, f"formation_cpu{cpu}.json"))).get(
            "BM_Formation_NmpcStep/manual_time", [])
        if entries:
            pinned[f"cpu{cpu}"] = {"p50_us": statistics.median(e["p50_us"] for e in entries),
                                   "p99_us": statistics.median(e["p99_us"] for e in entries),
                                   "repetitions": len(entries)}
        cpu += 1

    instr = {}
    for what in ("mpc", "formation", "firmware", "fleet2", "fleet8", "sep0", "sep2", "sep8", "vessel"):
        if not os.path.exists(os.path.join(out, f"callgrind_{what}.json")):
            continue
        calls = load(os.path.join(out, f"callgrind_{what}.json"))["calls"]
        total = callgrind_total(os.path.join(out, f"callgrind_{what}.out"))
        instr[what] = {"calls": calls, "instructions_total": total, "per_call": total / calls}
    memory = load(os.path.join(out, "memory.json"))
    loop = load(os.path.join(out, "loop_0.1.json"))
    loop_fast = load(os.path.join(out, "loop_0.01.json"))
    size = open(os.path.join(out, "size.txt")).read().split("\n")[1].split()

    r.update({
        # The acceptance keys of issue 7 (medians over the repetitions of one run).
        "qp_warm_median_us": figures["qp_warm_median_us"]["median"],
        "qp_cold_median_us": figures["qp_cold_median_us"]["median"],
        "mpc_step_median_us": statistics.median(figures[f"mpc_step_vessel{v}_p50_us"]["median"] for v in range(3)),
        "formation_step_median_us": figures["formation_step_p50_us"]["median"],
        "formation_step_p99_us": figures["formation_step_p99_us"]["median"],
        "formation_step_cpu_p99_us": figures["formation_step_cpu_p99_us"]["median"],
        "formation_step_pinned": pinned,
        "mpc_step_instructions": round(instr["mpc"]["per_call"]),
        "formation_step_instructions": round(instr["formation"]["per_call"]),
        "firmware_cycle_instructions": round(instr["firmware"]["per_call"]),
        # The formation step of 2 and 8 followers, per vessel (flat when only the count grows).
        "fleet_instructions_per_vessel": {n: round(instr[f"fleet{n}"]["per_call"] / (int(n) + 1))
                                          for n in ("2", "8") if f"fleet{n}" in instr},
        # One follower's MPC step given 0, 2 and 8 neighbours with separation rows (issue 19: the
        # step with two neighbours' rows within the budget of the step without rows before them).
        "separation_step_instructions": {n: round(instr[f"sep{n}"]["per_call"])
                                         for n in ("0", "2", "8") if f"sep{n}" in instr},
        "separation_step_budget_instructions": SEPARATION_BUDGET_INSTRUCTIONS,
        # One vessel's whole step on the rtk sensors (issue 20): its frames decoded, the
        # estimator, observer and MPC with two neighbours' rows, beside mpc_step_instructions.
        "vessel_step_instructions": round(instr["vessel"]["per_call"]) if "vessel" in instr else None,
        "separation_step_us": figures["separation_step"],
        "estimator_step_us": figures["estimator_step"],
        "loop_wakeup_p99_us": loop["wakeup_latency"]["p99_us"],
        "heap_bytes_after_init": max(memory[w]["heap_bytes_after_init"] for w in ("mpc", "formation", "firmware")),
        "heap_allocations_after_init": max(memory[w]["heap_allocations_after_init"] for w in ("mpc", "formation", "firmware")),
        "stack_bytes_control_step": max(memory[w]["stack_bytes_net"] for w in ("mpc", "formation", "firmware")),
        "usv_fw_size": {"text": int(size[0]), "data": int(size[1]), "bss": int(size[2])},
        "detail": {"figures": figures, "mpc_stages_p50_us": stages, "horizon": horizon, "can_ns": can,
                   "instructions": instr, "memory": memory, "bench_loop_0.1s": loop, "bench_loop_0.01s": loop_fast},
    })
    with open(os.path.join(os.path.dirname(out.rstrip("/")) or ".", "bench.json"), "w") as f:
        json.dump(r, f, indent=2)
        f.write("\n")

    f = figures
    rows = [
        ("QP solve, cold (base_ltv)", f["qp_cold_median_us"]),
        ("QP solve, warm (base_ltv)", f["qp_warm_median_us"]),
    ]
    print(f"\nusv-bench summary on {machine}")
    print("  microseconds: median of the repetitions [min .. max], spread = (max-min)/median; QP: CPU time per")
    print("  solve; MPC, formation, firmware: p50 and p99 of the per-step wall times within each repetition")
    for name, s in rows:
        print(f"  {name:40s} {s['median']:9.2f}  [{s['min']:.2f} .. {s['max']:.2f}]  {s['spread_pct']:.1f} %")
    for v, label in enumerate(("leader", "follower 1", "follower 2")):
        s, p = f[f"mpc_step_vessel{v}_p50_us"], f[f"mpc_step_vessel{v}_p99_us"]
        print(f"  {'MPC step, ' + label + ' (p50 / p99)':40s} {s['median']:9.2f} / {p['median']:.2f}  "
              f"[p50 {s['min']:.2f} .. {s['max']:.2f}]")
    for key, label in (("formation_step", "formation step, 3 vessels (p50/p99/max)"),):
        s, p, m = f[key + "_p50_us"], f[key + "_p99_us"], f[key + "_max_us"]
        print(f"  {label:40s} {s['median']:9.2f} / {p['median']:.2f} / {m['median']:.2f}  "
              f"[p50 {s['min']:.2f} .. {s['max']:.2f}]")
    s, p, m = f["formation_step_cpu_p50_us"], f["formation_step_cpu_p99_us"], f["formation_step_cpu_max_us"]
    print(f"  {'  same, thread CPU time (p50/p99/max)':40s} {s['median']:9.2f} / {p['median']:.2f} / {m['median']:.2f}")
    if pinned:
        print("  " + "  same, pinned (p50 / p99):".ljust(40) + "  " +
              "; ".join(f"{k} {v['p50_us']:.2f} / {v['p99_us']:.2f}" for k, v in pinned.items()))
    if f["formation_fleet"]:
        print("  " + "formation step, N followers (p50 / p99; per vessel p50):".ljust(40) + "  " +
              "; ".join(f"{n}: {v['p50_us']:.1f} / {v['p99_us']:.1f}; {v['per_vessel_p50_us']:.1f}"
                        for n, v in f["formation_fleet"].items()))
    s, p = f["firmware_cycle_p50_us"], f["firmware_cycle_p99_us"]
    print(f"  {'firmware cycle, 3 VesselApp (p50 / p99)':40s} {s['median']:9.2f} / {p['median']:.2f}  "
          f"[p50 {s['min']:.2f} .. {s['max']:.2f}]")
    print("  MPC stages, leader, p50 us: " + ", ".join(f"{k.split('_')[1]} {v:.2f}" for k, v in
                                                   stages["vessel0"].items() if k.endswith("p50_us")))
    print("  horizon Np=Nc, p50 us:      " + ", ".join(f"{k}: {v['p50_us']:.1f}" for k, v in horizon.items()))
    print(f"  instructions per MPC step {instr['mpc']['per_call']:.0f}, per formation step "
          f"{instr['formation']['per_call']:.0f}, per firmware cycle {instr['firmware']['per_call']:.0f} (callgrind)")
    if figures["separation_step"]:
        print("  MPC step with N neighbours' separation rows, p50 / p99 us: " +
              "; ".join(f"{k}: {v.get('p50_us', 0):.1f} / {v.get('p99_us', 0):.1f}"
                        for k, v in figures["separation_step"].items()))
    if "sep2" in instr:
        print(f"  instructions per MPC step with separation rows: 0 neighbours {instr['sep0']['per_call']:.0f}, "
              f"2 {instr['sep2']['per_call']:.0f} (budget {SEPARATION_BUDGET_INSTRUCTIONS}), "
              f"8 {instr['sep8']['per_call']:.0f}")
    if "fleet8" in instr:
        print(f"  instructions per vessel of a formation step: 2 followers {instr['fleet2']['per_call'] / 3:.0f}, "
              f"8 followers {instr['fleet8']['per_call'] / 9:.0f}")
    w = loop["wakeup_latency"]
    c = loop["compute_three_vessels"]
    print(f"  bench-loop 0.1 s x {loop['cycles']}: wake-up p50 {w['median_us']:.1f} p99 {w['p99_us']:.1f} max "
          f"{w['max_us']:.1f} us; compute p50 {c['median_us']:.1f} p99 {c['p99_us']:.1f} max {c['max_us']:.1f} us; "
          f"overruns {loop['overruns']}")
    w = loop_fast["wakeup_latency"]
    print(f"  bench-loop 0.01 s x {loop_fast['cycles']}: wake-up p50 {w['median_us']:.1f} p99 {w['p99_us']:.1f} "
          f"p99.9 {w['p999_us']:.1f} max {w['max_us']:.1f} us; overruns {loop_fast['overruns']}")
    print(f"  usv-fw size: text {size[0]} data {size[1]} bss {size[2]} bytes; stack of the control step "
          f"{r['stack_bytes_control_step']} bytes (painted); heap after start-up {r['heap_allocations_after_init']} "
          f"allocations, {r['heap_bytes_after_init']} bytes")
    print(f"  formation step median < 100 us: {'yes' if r['formation_step_median_us'] < 100 else 'NO'}; "
          f"p99 < 250 us: {'yes' if r['formation_step_p99_us'] < 250 else 'NO'} (wall), "
          f"{'yes' if r['formation_step_cpu_p99_us'] < 250 else 'NO'} (CPU)")
    print("  -> results/bench.json")


if __name__ == "__main__":
    main()
