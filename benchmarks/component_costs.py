"""Time spent in each component's do_step during a scenario run, stepped one by one (--no-fuse:
a fused component's do_step is not called, the master's C loop steps its law).

    python benchmarks/component_costs.py scenarios/hover.yaml 20    # scenario, stop time (s)
"""
import sys
import time
from collections import defaultdict
from runner.scenario import load_scenario, Overrides
from runner import run as runmod
from runner.build import instantiate
spent = defaultdict(float); calls = defaultdict(int)
def make(spec, seed):
    c = instantiate(spec, seed)
    orig = c.do_step
    def timed(t, h, orig=orig, name=c.name):
        t0 = time.perf_counter()
        orig(t, h)
        spent[name] += time.perf_counter() - t0
        calls[name] += 1
    c.do_step = timed
    return c
sc = load_scenario(sys.argv[1], Overrides(stop=float(sys.argv[2]), fuse=False))
r = runmod.simulate(sc, progress=False, make=make)
steps = round(r.stop_time / sc.step)
print(f"wall {r.wall_time_s:.3f} s for {steps} steps: "
      f"{r.wall_time_s / steps * 1e6:.1f} us/step, rt {r.realtime_factor:.1f}x")
tot = 0
for n in sorted(spent, key=spent.get, reverse=True):
    tot += spent[n]
    print(f"  {n:12s} {spent[n]/calls[n]*1e6:7.1f} us/call  {spent[n]/steps*1e6:7.1f} us/step")
print(f"  components total {tot/steps*1e6:.1f} us/step")
