#!/usr/bin/python3
"""soak.py [--minutes 30] [--scenario rma_fr1_pru] [--profile default] [--out DIR]

The soak benchmark (issue 18 item 5): the full stack (deploy/stacks/
experiment.yaml, every process over DDS on this host) at 1x real time for at
least --minutes of scenario time, with each process's resident memory (VmRSS)
and CPU time sampled from /proc every --every seconds. The scenario is the
named one with the robot's top speed lowered so that its one trajectory
lasts at least --minutes (the world, the radio and the rates are the
scenario's own; the robot drives the same path more slowly). At the end:

  per process: RSS after the warm-up, at the end, the maximum, and the growth
               rate (least-squares slope over the run after the warm-up,
               MiB per hour); mean CPU (% of one core) and CPU time per
               scenario second
  streams:     samples and lost samples per recorded topic (streams.json),
               robot_sim's worst lag behind the wall clock
  health:      nr5g_report's verdict on the run (exit 3: unhealthy)

Writes soak.json, soak.md and soak_samples.csv (every /proc sample) into
--out and prints soak.md. Exits non-zero
when the stack failed, a stream lost samples, robot_sim fell behind by more
than 0.5 s or the report found the run unhealthy: a soak that lost data says
so. Needs a build (./nr5g build). Figures: docs/results/*-soak.md.
"""
import argparse
import json
import os
import re
import subprocess
import sys
import tempfile
import threading
import time

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
TICK = os.sysconf("SC_CLK_TCK")
PAGE_KIB = os.sysconf("SC_PAGE_SIZE") // 1024


def children_of(pid):
    """The direct children of pid, from /proc (name -> pid)."""
    out = {}
    for d in os.listdir("/proc"):
        if not d.isdigit():
            continue
        try:
            with open(f"/proc/{d}/stat") as f:
                s = f.read()
        except OSError:
            continue
        # comm may contain spaces: the fields after the closing parenthesis.
        rest = s[s.rindex(")") + 2:].split()
        if int(rest[1]) == pid:
            with open(f"/proc/{d}/comm") as f:
                out[f.read().strip()] = int(d)
    return out


def sample(pid):
    """(rss MiB, cpu s) of a process, or None when it is gone."""
    try:
        with open(f"/proc/{pid}/stat") as f:
            s = f.read()
        with open(f"/proc/{pid}/statm") as f:
            rss_pages = int(f.read().split()[1])
    except OSError:
        return None
    rest = s[s.rindex(")") + 2:].split()
    cpu = (int(rest[11]) + int(rest[12])) / TICK  # utime + stime
    return rss_pages * PAGE_KIB / 1024.0, cpu


class Sampler(threading.Thread):
    def __init__(self, launcher_pid, every):
        super().__init__(daemon=True)
        self.launcher_pid, self.every = launcher_pid, every
        self.rows = {}  # name -> [(t, rss, cpu)]
        self.stop = threading.Event()

    def run(self):
        t0 = time.monotonic()
        while not self.stop.is_set():
            t = time.monotonic() - t0
            for name, pid in children_of(self.launcher_pid).items():
                s = sample(pid)
                if s:
                    self.rows.setdefault(name, []).append((t, s[0], s[1]))
            self.stop.wait(self.every)


def slope_per_hour(pts):
    """Least-squares slope of (t s, v) in v per hour."""
    n = len(pts)
    if n < 3:
        return float("nan")
    mt = sum(p[0] for p in pts) / n
    mv = sum(p[1] for p in pts) / n
    den = sum((p[0] - mt) ** 2 for p in pts)
    return 3600.0 * sum((p[0] - mt) * (p[1] - mv) for p in pts) / den if den > 0 else float("nan")


def scenario_file(name):
    path = name if name.endswith(".yaml") else os.path.join(ROOT, "config", "scenarios", name + ".yaml")
    if not os.path.isfile(path):
        sys.exit(f"soak: no scenario {path}")
    return os.path.abspath(path)


def overlay(path, base, name, speed, duration=0.0):
    with open(path, "w") as f:
        if duration > 0:
            f.write(f"duration_s: {duration}\n")
        f.write(f"# soak.py: {os.path.basename(base)} driven at {speed} m/s top speed\n"
                f"base: {base}\nname: {name}\n"
                f"description: \"{os.path.basename(base)} at {speed} m/s top speed (the soak benchmark)\"\n"
                f"trajectory:\n  max_speed_mps: {speed}\n")


def trajectory_seconds(build, scen, profile, domain):
    """Scenario seconds of one trajectory: robot_sim as fast as it goes, with no one listening."""
    p = subprocess.run([os.path.join(build, "bin", "robot_sim"), "--scenario", scen, "--profile", profile,
                        "--rate", "0", "--start-with", "", "--domain", str(domain)],
                       stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, timeout=300)
    m = re.search(r"published \d+ samples up to t = ([0-9.]+) s", p.stdout)
    if p.returncode != 0 or not m:
        sys.exit(f"soak: robot_sim could not run {scen}:\n{p.stdout[-2000:]}")
    return float(m.group(1))


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--minutes", type=float, default=30.0, help="scenario (= wall) minutes at 1x, at least")
    ap.add_argument("--scenario", default="rma_fr1_pru", help="name in config/scenarios or a .yaml path")
    ap.add_argument("--profile", default="default")
    ap.add_argument("--speed", type=float, default=None,
                    help="robot top speed m/s (default: the scenario's, lowered to last --minutes)")
    ap.add_argument("--every", type=float, default=5.0, help="seconds between /proc samples")
    ap.add_argument("--warmup", type=float, default=120.0, help="seconds before RSS growth is measured")
    ap.add_argument("--out", default=None)
    ap.add_argument("--build", default=os.environ.get("NR5G_BUILD_DIR", os.path.join(ROOT, "build")))
    ap.add_argument("--domain", type=int, default=91)
    a = ap.parse_args()

    out = os.path.abspath(a.out or tempfile.mkdtemp(prefix="nr5g_soak_"))
    os.makedirs(out, exist_ok=True)
    base = scenario_file(a.scenario)
    with open(base) as f:
        text = f.read()
    name = re.search(r"^name:\s*(\S+)", text, re.M).group(1)
    # The speed at which the one trajectory lasts --minutes: its duration
    # is about still time + length / speed; robot_sim itself measures it.
    soak_name = f"{name}_soak"
    scen = os.path.join(out, f"{soak_name}.yaml")
    target = a.minutes * 60.0
    speed = a.speed or 1.0
    overlay(scen, base, soak_name, speed)
    dur = trajectory_seconds(a.build, scen, a.profile, a.domain)
    if a.speed is None and dur > target:  # shorter than one trajectory: cut it
        overlay(scen, base, soak_name, speed, target)
        dur = target
    elif a.speed is None:
        speed = round(speed * (dur - 7.0) / max(target - 7.0, 1.0), 3)
        while True:
            overlay(scen, base, soak_name, speed)
            dur = trajectory_seconds(a.build, scen, a.profile, a.domain)
            if dur >= target or speed <= 0.05:
                break
            speed = max(0.05, round(speed * 0.97, 3))
    print(f"soak: {soak_name} at {speed} m/s: {dur:.0f} s of scenario time", flush=True)

    cmd = [os.path.join(a.build, "bin", "nr5g_launch"), os.path.join(ROOT, "deploy/stacks/experiment.yaml"),
           "--set", f"scenario={scen}", "--set", f"profile={a.profile}", "--set", "rate=1",
           "--set", "lockstep=", "--set", "hold=0", "--set", "follow=",
           "--set", f"out={out}", "--set", f"domain={a.domain}", "--log-dir", os.path.join(out, "logs"),
           "--timeout", str(int(a.minutes * 60 * 3 + 600))]
    print(f"soak: {' '.join(cmd)}", flush=True)
    t0 = time.monotonic()
    p = subprocess.Popen(cmd, stdout=open(os.path.join(out, "launch.log"), "w"), stderr=subprocess.STDOUT)
    sampler = Sampler(p.pid, a.every)
    sampler.start()
    rc = p.wait()
    wall = time.monotonic() - t0
    sampler.stop.set()
    sampler.join()

    res = {"scenario": soak_name, "base": name, "speed_mps": speed, "profile": a.profile, "launch_exit": rc,
           "wall_s": wall, "processes": {}, "streams": {}}
    scenario_s = None
    try:
        with open(os.path.join(out, soak_name, a.profile, "streams.json")) as f:
            st = json.load(f)["topics"]
        for k, v in st.items():
            res["streams"][k] = {"samples": v.get("samples", 0), "lost": v.get("seq_gaps", 0),
                                 "latency_ms": v.get("latency_ms")}
    except (OSError, KeyError, ValueError, IndexError) as e:
        res["streams_error"] = str(e)
    lag = 0.0
    try:
        with open(os.path.join(out, "logs", "robot_sim.log")) as f:
            log = f.read()
        for m in re.finditer(r"([0-9.]+) s behind schedule", log):
            lag = max(lag, float(m.group(1)))
        m = re.search(r"published \d+ samples up to t = ([0-9.]+) s", log)
        scenario_s = float(m.group(1)) if m else None
    except OSError:
        pass
    res["robot_sim_max_lag_s"] = lag
    res["scenario_s"] = scenario_s
    for pname, rows in sorted(sampler.rows.items()):
        after = [(t, r) for t, r, _ in rows if t >= a.warmup]
        cpu_s = rows[-1][2] - rows[0][2] if len(rows) > 1 else 0.0
        span = rows[-1][0] - rows[0][0] if len(rows) > 1 else 0.0
        res["processes"][pname] = {
            "samples": len(rows),
            "rss_warm_mib": after[0][1] if after else None,
            "rss_end_mib": rows[-1][1],
            "rss_max_mib": max(r for _, r, _ in rows),
            "rss_growth_mib_per_h": slope_per_hour(after),
            "cpu_s": cpu_s,
            "cpu_pct": 100.0 * cpu_s / span if span > 0 else float("nan"),
            "cpu_ms_per_scenario_s": 1000.0 * cpu_s / scenario_s if scenario_s else None,
        }
    rep = subprocess.run([os.path.join(a.build, "bin", "nr5g_report"), out], stdout=subprocess.PIPE,
                         stderr=subprocess.STDOUT, text=True)
    res["report_exit"] = rep.returncode
    with open(os.path.join(out, "report.txt"), "w") as f:
        f.write(rep.stdout)
    # Only DDS topics: a derived entry (imu->localization) pairs samples of
    # two topics, and its gaps are pairs it could not make, not losses.
    lost = sum(v["lost"] for k, v in res["streams"].items() if k.startswith("nr5g/"))
    problems = []
    if rc != 0:
        problems.append(f"the stack exited {rc} (see {out}/launch.log)")
    if "streams_error" in res:
        problems.append(f"no streams.json: {res['streams_error']}")
    if lost:
        problems.append(f"{lost} samples lost")
    if lag >= 0.5:
        problems.append(f"robot_sim fell {lag:.2f} s behind the wall clock")
    # The stack's own soundness (above) and the estimates' health are told
    # apart: a world whose estimators diverge is not a resource problem, but
    # the soak still says so and exits non-zero.
    if rep.returncode != 0:
        problems.append(f"the run's health check failed, nr5g_report exit {rep.returncode} (estimates or coverage: "
                        f"see {out}/report.txt)")
    if scenario_s is not None and scenario_s < a.minutes * 60 * 0.98:
        problems.append(f"only {scenario_s:.0f} s of scenario time, less than {a.minutes:g} min")
    res["problems"] = problems
    with open(os.path.join(out, "soak_samples.csv"), "w") as f:
        f.write("process,wall_s,rss_mib,cpu_s\n")
        for pname, rows in sorted(sampler.rows.items()):
            for t, r, c in rows:
                f.write(f"{pname},{t:.1f},{r:.2f},{c:.2f}\n")

    md = [f"# Soak: {soak_name} ({name} at {speed} m/s), profile {a.profile}, 1x real time",
          "", f"wall {wall:.0f} s, scenario {scenario_s or 0:.0f} s, launcher exit {rc}, report exit "
          f"{rep.returncode}, robot_sim max lag {lag:.3f} s, /proc sampled every {a.every:g} s "
          f"(growth after {a.warmup:g} s)", "",
          "| process | RSS warm MiB | RSS end MiB | RSS max MiB | RSS growth MiB/h | CPU % of a core | "
          "CPU ms per scenario s |", "|---|---:|---:|---:|---:|---:|---:|"]
    for pname, v in res["processes"].items():
        def f1(x):
            return "-" if x is None or x != x else f"{x:.1f}"
        md.append(f"| {pname} | {f1(v['rss_warm_mib'])} | {f1(v['rss_end_mib'])} | {f1(v['rss_max_mib'])} | "
                  f"{f1(v['rss_growth_mib_per_h'])} | {f1(v['cpu_pct'])} | {f1(v['cpu_ms_per_scenario_s'])} |")
    md += ["", "| stream | samples | lost (a pairing's: unpaired) | latency p50 / p99 / max ms |", "|---|---:|---:|---|"]
    for k, v in sorted(res["streams"].items()):
        lat = v.get("latency_ms")
        md.append(f"| {k} | {v['samples']} | {v['lost']} | "
                  f"{'%.2f / %.2f / %.0f' % (lat['p50'], lat['p99'], lat['max']) if lat else '-'} |")
    md += ["", "verdict: " + ("clean" if not problems else "NOT clean: " + "; ".join(problems))]
    with open(os.path.join(out, "soak.json"), "w") as f:
        json.dump(res, f, indent=1)
    with open(os.path.join(out, "soak.md"), "w") as f:
        f.write("\n".join(md) + "\n")
    print("\n".join(md))
    return 0 if not problems else 1


if __name__ == "__main__":
    sys.exit(main())
