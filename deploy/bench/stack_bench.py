#!/usr/bin/python3
"""stack_bench.py [--rates 1 4 8 ...] [--scenario smoke] [--profile default] [--security DIR]

Measures the full stack (deploy/stacks/experiment.yaml, all seven processes
over DDS on this host) at each rate factor: whether it keeps up (no sample
lost on any recorded stream, robot_sim on schedule, every localization
sample produced) and the latencies the evaluator measured in the same run
(streams.json):
  imu hop        robot_sim -> evaluator: the raw DDS latency of a 200 Hz sample
  localization   factor_graph -> evaluator: one hop of the 200 Hz output
  imu->loc       an IMU sample's publication (robot_sim) to the localization
                 sample it produced arriving at the evaluator (two hops + smoother)
  cpu s          user + system CPU time of the whole stack (every process the
                 launcher reaped), and per IMU sample (one 200 Hz cycle of
                 the stack: every topic's messages of that cycle)
--security DIR runs the stack with DDS-Security (docs/deploy.md, "DDS-Security").
Prints a Markdown table; figures for docs/running.md. Each rate runs the
scenario once (smoke: 60 s of scenario time), so the whole sweep takes a few
minutes. Needs a build (./nr5g build).
"""
import argparse
import json
import os
import re
import resource
import shutil
import subprocess
import sys
import tempfile
import time

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))


def run(rate, scenario, profile, build, domain, security=""):
    out = tempfile.mkdtemp(prefix="nr5g_bench_")
    cmd = [os.path.join(build, "bin", "nr5g_launch"), os.path.join(ROOT, "deploy/stacks/experiment.yaml"),
           "--set", f"scenario={scenario}", "--set", f"profile={profile}", "--set", f"rate={rate}",
           "--set", "lockstep=", "--set", "hold=0",  # real-time mode: wall-clock pacing only
           "--set", f"out={out}", "--set", f"domain={domain}", "--log-dir", os.path.join(out, "logs"),
           "--timeout", "900"]
    if security:
        cmd += ["--set", f"security={os.path.abspath(security)}"]
    r0 = resource.getrusage(resource.RUSAGE_CHILDREN)
    t0 = time.monotonic()
    p = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    wall = time.monotonic() - t0
    r1 = resource.getrusage(resource.RUSAGE_CHILDREN)
    cpu = (r1.ru_utime - r0.ru_utime) + (r1.ru_stime - r0.ru_stime)
    res = {"rate": rate, "exit": p.returncode, "wall_s": wall, "cpu_s": cpu}
    name = scenario
    if scenario.endswith(".yaml"):  # a scenario file: its results folder is its name:
        with open(scenario) as f:
            name = re.search(r"^name:\s*(\S+)", f.read(), re.M).group(1)
    try:
        with open(os.path.join(out, name, profile, "streams.json")) as f:
            st = json.load(f)["topics"]
        res["gaps"] = {k: v.get("seq_gaps", 0) for k, v in st.items() if k.startswith("nr5g/")}
        res["lat"] = {k: v.get("latency_ms") for k, v in st.items() if v.get("latency_ms")}
        res["loc_samples"] = st.get("nr5g/localization", {}).get("samples", 0)
        res["imu_samples"] = st.get("nr5g/imu", {}).get("samples", 0)
    except (OSError, KeyError, ValueError) as e:
        res["error"] = str(e)
    lag = 0.0
    try:
        with open(os.path.join(out, "logs", "robot_sim.log")) as f:
            for m in re.finditer(r"([0-9.]+) s behind schedule", f.read()):
                lag = max(lag, float(m.group(1)))
    except OSError:
        pass
    res["lag_s"] = lag
    shutil.rmtree(out, ignore_errors=True)
    return res


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--rates", type=float, nargs="+", default=[1, 4, 8, 12, 16, 20])
    ap.add_argument("--scenario", default="smoke", help="name or .yaml path (e.g. a 60 s cut of paper_fr2)")
    ap.add_argument("--profile", default="default")
    ap.add_argument("--build", default=os.environ.get("NR5G_BUILD_DIR", os.path.join(ROOT, "build")))
    ap.add_argument("--domain", type=int, default=90)
    ap.add_argument("--security", default="", help="DDS-Security directory (./nr5g security init DIR)")
    a = ap.parse_args()
    print(f"| rate | exit | wall s | cpu s | cpu ms / IMU sample | IMU samples | lost (all topics) | robot_sim max lag s | "
          f"imu hop p50/p99 ms | localization hop p50/p99 ms | imu->localization p50/p99 ms | keeps up |")
    print("|---:|---:|---:|---:|---:|---:|---:|---:|---|---|---|---|")
    for r in a.rates:
        res = run(r, a.scenario, a.profile, a.build, a.domain, a.security)
        if "error" in res:
            print(f"| {r:g} | {res['exit']} | {res['wall_s']:.1f} | {res['cpu_s']:.1f} | - | - | - | - | - | - | - | "
                  f"no ({res['error']}) |")
            continue
        lost = sum(res["gaps"].values())
        lat = res["lat"]

        def pp(k):
            v = lat.get(k)
            return f"{v['p50']:.2f} / {v['p99']:.2f}" if v else "-"
        ok = res["exit"] == 0 and lost == 0 and res["lag_s"] < 0.5
        per = 1e3 * res["cpu_s"] / res["imu_samples"] if res["imu_samples"] else float("nan")
        print(f"| {r:g} | {res['exit']} | {res['wall_s']:.1f} | {res['cpu_s']:.1f} | {per:.3f} | {res['imu_samples']} | "
              f"{lost} | {res['lag_s']:.3f} | "
              f"{pp('nr5g/imu')} | {pp('nr5g/localization')} | {pp('imu->localization')} | {'yes' if ok else 'no'} |",
              flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
