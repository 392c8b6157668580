"""The soak's figures: one line per sample while it runs, the goals at the
end (pass/fail), the summary table and the PNG plot."""
import os
import statistics

import soak_faults

RSS_GROWTH_KB = 1024  # goal: ≤ 1 MB after the first minute
RATIO = 1.1           # goal: the loop no worse than the bare timer


def sample_line(row):
    c = row["console"] or {}
    loop = c.get("loop", {})
    ct = row["cyclictest"]
    procs = " ".join(f"{n} {p['rss_kb'] / 1024:.1f}MB/{p['fds']}fd" for n, p in row["processes"].items())
    late = (f"loop p99 {1e6 * loop['lateness_p99_s']:.0f} max {1e6 * loop['lateness_max_s']:.0f} µs "
            f"missed {loop.get('missed_in_period')} | " if loop else "")
    return (f"soak: {row['phase']:>8} {row['t_s']:7.1f} s: {late}cyclictest p99 {ct['lateness_p99_us']} max "
            f"{ct['lateness_max_us']} µs missed {ct['missed']} | {procs} | load {row['load_average'][0]}")


def _growth(samples, name, key, phase_start_s):
    """A process's figure after the first minute of its phase: the value at
    1 min, the last, the max, and the rise of the least-squares line through
    them over that span ("trend": a leak rises, an allocator's sawtooth does
    not)."""
    after = [(r["t_s"], r["processes"][name][key]) for r in samples
             if name in r["processes"] and r["t_s"] - phase_start_s >= 60.0]
    if len(after) < 3:
        return None
    ts, vs = [t for t, _ in after], [v for _, v in after]
    mt, mv = statistics.fmean(ts), statistics.fmean(vs)
    sxx = sum((t - mt) ** 2 for t in ts)
    slope = sum((t - mt) * (v - mv) for t, v in after) / sxx if sxx > 0 else 0.0
    return {"at_1_min": vs[0], "last": vs[-1], "max_after_1_min": max(vs), "min_after_1_min": min(vs),
            "growth": vs[-1] - vs[0], "trend": round(slope * (ts[-1] - ts[0]), 1), "samples_after_1_min": len(after)}


def _ratio(loop, floor):
    if loop is None or floor is None:
        return None
    if floor == 0:
        return 0.0 if loop == 0 else float("inf")
    return loop / floor


def _console_deltas(samples):
    """Per sample: DDS samples/s, video fps and drops in the period, from consecutive stats lines."""
    out = []
    previous = None
    for row in samples:
        c = row["console"]
        if not c:
            continue
        if previous is not None:
            dt = c["t_s"] - previous["t_s"]
            d = {"t_s": row["t_s"], "servo_per_s": (c["dds"]["servo_published"] - previous["dds"]["servo_published"]) / dt,
                 "measured_per_s": (c["dds"]["measured_received"] - previous["dds"]["measured_received"]) / dt}
            if "video" in c and "video" in previous:
                d["video_fps"] = (c["video"]["presented"] - previous["video"]["presented"]) / dt
                d["video_dropped"] = c["video"]["dropped"] - previous["video"]["dropped"]
            out.append(d)
        previous = c
    return out


def evaluate(phases, injected, args):
    result = {"goals": [], "phases": {}}

    def goal(name, passed, detail):
        result["goals"].append({"goal": name, "passed": passed, "detail": detail})

    for name, phase in phases.items():
        report = phase["report"] or {}
        loop = report.get("loop", {})
        ct = phase["cyclictest"] or {}
        lateness = loop.get("lateness_s", {})
        figures = {
            "exit": phase["exit"], "realtime": loop.get("realtime"), "cycles": loop.get("cycles"),
            "loop_missed": loop.get("missed_deadlines"),
            "loop_p99_us": None if lateness.get("p99") is None else round(1e6 * lateness["p99"], 1),
            "loop_max_us": None if lateness.get("max") is None else round(1e6 * lateness["max"], 1),
            "cyclictest_wakeups": ct.get("total"), "cyclictest_missed": ct.get("missed_deadlines"),
            "cyclictest_p99_us": ct.get("p99_us"), "cyclictest_max_us": ct.get("max_us"),
            "cyclictest_overflows": ct.get("overflows"),
            "load_average": [r["load_average"][0] for r in phase["samples"]],
            "console_deltas": _console_deltas(phase["samples"]),
        }
        figures["missed_ratio"] = _ratio(figures["loop_missed"], figures["cyclictest_missed"])
        figures["p99_ratio"] = _ratio(figures["loop_p99_us"], figures["cyclictest_p99_us"])
        result["phases"][name] = figures
        goal(f"{name}: ran and exited cleanly", phase["exit"] == 0 and bool(report),
             f"exit {phase['exit']}, report {'read' if report else 'MISSING'}")
        goal(f"{name}: missed deadlines ≤ {RATIO} × cyclictest's",
             figures["missed_ratio"] is not None and figures["missed_ratio"] <= RATIO,
             f"loop {figures['loop_missed']} of {figures['cycles']} cycles, cyclictest {figures['cyclictest_missed']} "
             f"of {figures['cyclictest_wakeups']} wake-ups (ratio {_fmt(figures['missed_ratio'])})")
        goal(f"{name}: lateness p99 ≤ {RATIO} × cyclictest's",
             figures["p99_ratio"] is not None and figures["p99_ratio"] <= RATIO,
             f"loop {figures['loop_p99_us']} µs, cyclictest {figures['cyclictest_p99_us']} µs "
             f"(ratio {_fmt(figures['p99_ratio'])})")
        names = sorted({p for r in phase["samples"] for p in r["processes"]} - {"cyclictest"})
        for process in names:
            rss = _growth(phase["samples"], process, "rss_kb", phase["start_s"])
            fds = _growth(phase["samples"], process, "fds", phase["start_s"])
            figures.setdefault("growth", {})[process] = {"rss_kb": rss, "fds": fds}
            if rss is None:
                goal(f"{name}: {process} RSS growth ≤ 1 MB after the first minute", False, "too few samples after 1 min")
                continue
            goal(f"{name}: {process} RSS growth ≤ 1 MB after the first minute", rss["trend"] <= RSS_GROWTH_KB,
                 f"trend {rss['trend']:+.0f} kB; {rss['at_1_min'] / 1024:.1f} → {rss['last'] / 1024:.1f} MB "
                 f"({rss['growth']:+d} kB), range {rss['min_after_1_min'] / 1024:.1f}–"
                 f"{rss['max_after_1_min'] / 1024:.1f} MB")
            goal(f"{name}: {process} no fd growth", fds["growth"] <= 0 and fds["max_after_1_min"] <= fds["at_1_min"],
                 f"{fds['at_1_min']} → {fds['last']} (max {fds['max_after_1_min']})")
        plan = injected if name == "headless" else []
        stalls = [tuple(x) for x in ct.get("stalls", [])]
        other = ct.get("sched_other") or {}
        other_stalls = [tuple(x) for x in other.get("stalls", [])]
        explained, machine, unexplained, unseen = soak_faults.explain(phase["events"], plan, stalls + other_stalls)
        figures.update(explained=explained, machine=machine, unexplained=unexplained, unseen=unseen,
                       stalls=len(stalls), stalls_sched_other=len(other_stalls),
                       cyclictest_other={k: other.get(k) for k in ("p99_us", "max_us", "missed_deadlines", "total")})
        not_injected = machine + unexplained
        goal(f"{name}: no fault that was not injected", not not_injected,
             f"{len(explained)} fault events from injected faults, {len(not_injected)} not injected" +
             "".join(f"; {e['t_s']} s {e['arm']} {e['name']}: {e['message'][:60]}" for e in not_injected[:3]))
        goal(f"{name}: every fault not injected came in a machine stall that cyclictest saw", not unexplained,
             f"{len(machine)} in a stall ≥ {ct.get('stall_threshold_us')} µs of the SCHED_FIFO or the SCHED_OTHER "
             f"cyclictest ({len(stalls)} / {len(other_stalls)} such stalls), {len(unexplained)} with none" +
             "".join(f"; {e['t_s']} s {e['arm']} {e['name']}: {e['message'][:60]}" for e in unexplained[:3]))
        if plan:
            goal(f"{name}: every injected fault was seen", not unseen,
                 f"{len(plan)} injected, {len(unseen)} without their expected event" +
                 "".join(f"; {u['t_s']} s {u['kind']} missing {u['missing']}" for u in unseen[:5]))
    result["passed"] = all(g["passed"] for g in result["goals"])
    return result


def _fmt(value):
    return "n/a" if value is None else f"{value:.2f}"


def print_summary(result, phases, log):
    print("soak: injected faults:")
    for entry in log:
        print(f"soak:   {entry['t_s']:8.2f} s  {entry['kind']:<14} {entry['what']}")
    print("soak: | phase | loop missed | cyclictest missed | ratio | loop p99 µs | cyclictest p99 µs | ratio | loop max µs | cyclictest max µs |")
    for name, f in result["phases"].items():
        print(f"soak: | {name} | {f['loop_missed']} / {f['cycles']} | {f['cyclictest_missed']} / {f['cyclictest_wakeups']} | "
              f"{_fmt(f['missed_ratio'])} | {f['loop_p99_us']} | {f['cyclictest_p99_us']} | {_fmt(f['p99_ratio'])} | "
              f"{f['loop_max_us']} | {f['cyclictest_max_us']} |")
        o = f.get("cyclictest_other") or {}
        print(f"soak:   {name}: the same timer at SCHED_OTHER, nice {os.nice(0)}: p99 {o.get('p99_us')} µs, max {o.get('max_us')} µs, "
              f"{o.get('missed_deadlines')} missed of {o.get('total')}")
        loads = f["load_average"]
        if loads:
            print(f"soak:   {name}: load average (1 min) median {statistics.median(loads):.2f}, max {max(loads):.2f}")
    print("soak: | goal | result | figures |")
    for g in result["goals"]:
        print(f"soak: | {g['goal']} | {'PASS' if g['passed'] else 'FAIL'} | {g['detail']} |")
    print(f"soak: {'PASS' if result['passed'] else 'FAIL'}: "
          f"{sum(g['passed'] for g in result['goals'])} of {len(result['goals'])} goals met")


def plot(phases, injected, path, args, result=None):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(5, 1, figsize=(12, 15), sharex=True)
    rows = [r for p in phases.values() for r in p["samples"]]
    t = [r["t_s"] / 60 for r in rows]
    ax = axes[0]
    for key, label, style in (("lateness_p99_s", "loop p99", "-"), ("lateness_max_s", "loop max", ":")):
        pts = [(r["t_s"] / 60, 1e6 * r["console"]["loop"][key]) for r in rows if r["console"]]
        if pts:
            ax.plot(*zip(*pts), style, color="tab:blue", label=label, marker=".")
    for key, label, style in (("lateness_p99_us", "cyclictest p99", "-"), ("lateness_max_us", "cyclictest max", ":")):
        pts = [(r["t_s"] / 60, r["cyclictest"][key]) for r in rows if r["cyclictest"][key] is not None]
        if pts:
            ax.plot(*zip(*pts), style, color="tab:orange", label=label, marker=".")
    pts = [(r["t_s"] / 60, r["cyclictest_other"]["lateness_max_us"]) for r in rows
           if r.get("cyclictest_other") and r["cyclictest_other"]["lateness_max_us"] is not None]
    if pts:
        ax.plot(*zip(*pts), ":", color="grey", label="SCHED_OTHER cyclictest max", marker=".")
    ax.axhline(1e6 / args.rate, color="red", lw=0.8, label="period")
    marks = {"explained": ("tab:green", "injected fault's event"), "machine": ("tab:purple", "fault in a machine stall"),
             "unexplained": ("red", "UNEXPLAINED fault")}
    for key, (color, label) in marks.items():
        ts = [e["t_s"] / 60 for f in (result or {}).get("phases", {}).values() for e in f.get(key, [])]
        if ts:
            ax.plot(ts, [1e6 / args.rate * 1.5] * len(ts), "v", color=color, label=label, ls="none")
    ax.set_yscale("log")
    ax.set_ylabel(f"lateness per {args.period:g} s, µs")
    ax.legend(fontsize=8, ncol=5)
    ax = axes[1]
    pts = [(r["t_s"] / 60, r["console"]["loop"].get("missed_in_period", 0)) for r in rows if r["console"]]
    if pts:
        ax.plot(*zip(*pts), color="tab:blue", marker=".", label="loop (headless)")
    ax.plot(t, [r["cyclictest"]["missed"] for r in rows], color="tab:orange", marker=".", label="cyclictest")
    ax.set_ylabel(f"missed deadlines per {args.period:g} s")
    ax.legend(fontsize=8)
    names = sorted({n for r in rows for n in r["processes"]})
    for name in names:  # RSS against its value one minute into its phase: growth shows as a rise
        for phase_name, phase in phases.items():
            series = [(r["t_s"], r["processes"][name]["rss_kb"]) for r in phase["samples"] if name in r["processes"]]
            base = next((v for t, v in series if t - phase["start_s"] >= 60.0), None)
            if base is not None:
                axes[2].plot([t / 60 for t, _ in series], [(v - base) / 1024 for _, v in series], marker=".",
                             label=f"{phase_name} {name}")
            axes[3].plot([t / 60 for t, _ in series],
                         [r["processes"][name]["fds"] for r in phase["samples"] if name in r["processes"]],
                         marker=".", label=f"{phase_name} {name}")
    axes[2].axhline(RSS_GROWTH_KB / 1024, color="red", lw=0.8)
    axes[2].set_ylabel("RSS − RSS at 1 min, MB")
    axes[2].set_ylim(-3, 3)  # the start-up (first minute) is off the scale
    axes[3].set_ylabel("open fds")
    for ax in axes[2:4]:
        ax.legend(fontsize=7, ncol=4)
    ax = axes[4]
    deltas = _console_deltas(phases.get("headless", {}).get("samples", []))
    if deltas:
        x = [d["t_s"] / 60 for d in deltas]
        ax.plot(x, [d["servo_per_s"] for d in deltas], marker=".", label="servo_cp published /s")
        ax.plot(x, [d["measured_per_s"] for d in deltas], marker=".", label="measured_cp received /s")
        if "video_fps" in deltas[0]:
            ax.plot(x, [10 * d.get("video_fps", 0) for d in deltas], marker=".", label="video fps × 10")
            ax.plot(x, [d.get("video_dropped", 0) for d in deltas], marker="x", label="video frames dropped")
    ax.set_ylabel("DDS and video, per period")
    ax.set_xlabel("soak time, min")
    ax.legend(fontsize=8, ncol=4)
    for ax in axes:
        for entry in injected:
            ax.axvspan(entry["t_s"] / 60, (entry["end_s"] + 3) / 60, color="red", alpha=0.12)
        if "window" in phases and phases["window"]["start_s"]:
            ax.axvline(phases["window"]["start_s"] / 60, color="black", lw=0.8, ls="--")
    axes[0].set_title("LapSurgie soak: red bands = injected faults (+3 s), dashed = window phase starts")
    fig.tight_layout()
    fig.savefig(path, dpi=90)
