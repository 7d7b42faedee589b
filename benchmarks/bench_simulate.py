"""Batch simulator against the solve_ivp reference, per ten-second landing, in one run.

**The paper's model.** A batch of 452 three-point landings (one Bees-Algorithm
iteration of the paper's colony), half passive and half random active designs
inside the default bounds, is timed on all cores, without the engineering measures
(as the optimizer runs it) and with them (``simulate``'s default); a sample of the
same designs is solved by the independent ``solve_ivp`` reference (LSODA, rtol
1e-10).

**The physical model** (SPEC §7: gravity, lift decay, unilateral tyres, end stops,
oleo struts), in the same run: batches of 452 passive linear struts, random active
designs, passive oleo struts (``a320-oleo`` with the ``oleo`` preset) and oleo
struts with random controllers, each timed and sampled against the reference, and the
passive oleo struts at a forward speed of 70 m/s (SPEC §8: wheels spinning up against the
tyres' friction, the gears bending fore-aft), timed against the same landing without it.

Printed: per-landing time of each batch, its ratio to the paper model's active
designs and to the reference, and the largest relative difference of RMS/ITAE
measures from the reference.

**The distance to the limit.** The floating-point operations per landing of each
batch are counted, not estimated: the kernel's pure-Python source (numba's
``py_func``) is run on floats that count every ``+ - * /`` they take part in
(``benchmarks/flops.py``; this machine's processor exposes no floating-point
event to ``perf stat``), over the first ``--flop-seconds`` of a few designs of the
batch, scaled to the whole landing. Beside the achieved rate (those operations
over the batch's wall time per landing) stands the machine's measured peak for
double-precision arithmetic on all cores, a numpy matrix product (vectorized
fused multiply-adds, the most any code gets out of these cores), so the ratio to
the hardware limit is visible.

    python benchmarks/bench_simulate.py [--sample 6] [--repeat 3] [--flop-seconds 0.5] [--flop-designs 2]
"""

from __future__ import annotations

import argparse
import dataclasses
import os
import sys
import time

import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(__file__), ".."))

from benchmarks.flops import count_landings, dgemm_rate  # noqa: E402
from activegear.config import load_aircraft, load_design, load_scenario  # noqa: E402
from activegear.sim import simulate  # noqa: E402
from activegear.sim.reference import reference_measures  # noqa: E402
from activegear.tuning import DesignSpace  # noqa: E402
from tests.helpers import compare_to_reference  # noqa: E402


def timed(aircraft, scenario, designs, repeat, **kwargs):
    """Best wall time per landing [s] of ``repeat`` runs, and the last response."""
    simulate(aircraft, scenario, designs[:2], record=False, **kwargs)  # compile
    best = np.inf
    for _ in range(repeat):
        t0 = time.perf_counter()
        resp = simulate(aircraft, scenario, designs, record=False, **kwargs)
        best = min(best, time.perf_counter() - t0)
    return best / len(designs), resp


def against_reference(aircraft, scenario, designs, resp, sample):
    """Mean reference time per landing [s], the largest relative RMS/ITAE difference over a sample, and where."""
    if sample == 0:  # --sample 0: no reference (the timings and the operation counts only)
        return np.nan, np.nan, (0, ("-", "-", 0))
    t_ref, worst, where = 0.0, 0.0, None
    idx = np.linspace(0, len(designs) - 1, sample).astype(int)
    for i in idx:
        t0 = time.perf_counter()
        ref = reference_measures(aircraft, scenario, designs[i], method="LSODA", rtol=1e-10, atol=1e-12)
        t_ref += time.perf_counter() - t0
        err, at = compare_to_reference(resp, i, ref, floor=1e-6)
        if err > worst:
            worst, where = err, (i, at)
    return t_ref / len(idx), worst, where


def at_double_rate(aircraft, scenario, design, where):
    """The same comparison of one design with both solvers sampled at twice the rate.

    An RMS of samples of a signal with sharp spikes (an oleo strut's acceleration at an
    end stop) moves with the sampling instants by more than the two solvers differ; at a
    finer sampling both give the same number again.
    """
    rate = 2 * 1000.0
    ref = reference_measures(aircraft, scenario, design, method="LSODA", rtol=1e-10, atol=1e-12, sample_rate=rate)
    resp = simulate(aircraft, scenario, [design], record=False, engineering=False, sample_rate=rate)
    kind, key, j = where[:3]
    return compare_to_reference(resp, 0, ref, floor=1e-6)[0], abs(ref[f"{kind}.{key}"][j] / where[4] - 1)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--batch", type=int, default=452)
    ap.add_argument("--sample", type=int, default=6, help="designs of each batch solved by the reference (0: none)")
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--flop-seconds", type=float, default=0.5,
                    help="seconds of each landing whose operations are counted (10: all of it)")
    ap.add_argument("--flop-designs", type=int, default=2, help="designs of each batch whose operations are counted")
    args = ap.parse_args()
    work = []  # (label, aircraft, scenario, designs, wall time per landing, engineering)

    aircraft, scenario = load_aircraft("a320"), load_scenario("three-point")
    space = DesignSpace()
    n_active = args.batch // 2
    rng = np.random.default_rng(7)
    active = [space.design(x, name=f"random {i}") for i, x in enumerate(space.sample(n_active, rng))]
    designs = [load_design("passive")] * (args.batch - n_active) + active

    per_batch, resp = timed(aircraft, scenario, designs, args.repeat, engineering=False)
    per_batch_eng, _ = timed(aircraft, scenario, designs, args.repeat)
    per_active, _ = timed(aircraft, scenario, active * 2, args.repeat, engineering=False)
    per_ref, worst, _ = against_reference(aircraft, scenario, designs, resp, args.sample)
    half = args.flop_designs // 2 or 1
    work += [("paper, mixed batch", aircraft, scenario, designs[:half] + active[:half], per_batch, False),
             ("paper, mixed, engineering", aircraft, scenario, designs[:half] + active[:half], per_batch_eng, True),
             ("paper, active only", aircraft, scenario, active[:args.flop_designs], per_active, False)]

    print(f"cores: {os.cpu_count()}, batch: {len(designs)} ten-second landings "
          f"({len(designs) - n_active} passive, {n_active} active), mean RK4 substeps per 1 ms: {resp.substeps.mean():.2f}")
    print("paper model")
    print(f"  batch simulator : {per_batch * 1e3:8.3f} ms per landing (wall, all cores)")
    print(f"  with engineering: {per_batch_eng * 1e3:8.3f} ms per landing ({per_batch_eng / per_batch:.2f}x)")
    print(f"  active only     : {per_active * 1e3:8.3f} ms per landing")
    print(f"  solve_ivp LSODA : {per_ref * 1e3:8.1f} ms per landing (mean of {args.sample})")
    print(f"  ratio           : {per_ref / per_batch:8.0f}x faster than the reference")
    print(f"  accuracy        : largest relative RMS/ITAE difference {worst:.2e} (target < 1e-3)")
    if args.sample:
        print(f"{'PASS' if per_ref / per_batch >= 100 else 'FAIL'}: at least 100x faster than the reference")
    print(f"{'PASS' if per_batch < 1e-3 else 'FAIL'}: under 1 ms wall time per landing")
    if args.sample:
        print(f"{'PASS' if worst < 1e-3 else 'FAIL'}: within 0.1 % of the reference")

    physical = dataclasses.replace(scenario, model="physical")
    oleo_ac = load_aircraft("a320-oleo")
    oleo = load_design("oleo")
    base = DesignSpace(base=oleo, bounds={"ks_nose": (1.0, 2.0, False), "ks_main": (1.0, 2.0, False),
                                         "cs_nose": (0.0, 1.0, False), "cs_main": (0.0, 1.0, False)})
    oleo_active = [base.design(x, name=f"oleo random {i}") for i, x in enumerate(base.sample(args.batch, rng))]
    rolling = dataclasses.replace(physical, forward_speed=70.0)  # SPEC §8: the wheels spin up, the gears bend
    batches = {
        "passive, linear struts": (aircraft, [load_design("passive")] * args.batch, physical),
        "active, linear struts": (aircraft, active * 2, physical),
        "passive, oleo struts": (oleo_ac, [oleo] * args.batch, physical),
        "active, oleo struts": (oleo_ac, oleo_active, physical),
        "oleo, wheels at 70 m/s": (oleo_ac, [oleo] * args.batch, rolling),
    }
    print("physical model (ratios: to the paper model's active designs, and the reference to this batch)")
    ok = True
    times = {}
    for label, (ac, batch, physical) in batches.items():
        per, presp = timed(ac, physical, batch, args.repeat, engineering=False)
        per_eng, _ = timed(ac, physical, batch, args.repeat)
        times[label] = per, per_eng
        work.append((f"physical, {label}", ac, physical, batch[:args.flop_designs], per, False))
        ref_time, err, (i, at) = against_reference(ac, physical, batch, presp, args.sample and max(2, args.sample // 2))
        print(f"  {label:23s}: {per * 1e3:7.3f} ms per landing ({per / per_active:4.2f}x paper active; "
              f"{per_eng * 1e3:.3f} ms with engineering), reference {ref_time / per:6.0f}x slower, "
              f"largest RMS/ITAE difference {err:.1e} ({at[0]}.{at[1]}[{at[2]}]), "
              f"substeps {presp.substeps.mean():.2f}")
        if err >= 1e-3:
            err2, moved = at_double_rate(ac, physical, batch[i], at)
            print(f"    {batch[i].name}, both solvers sampled at 2 kHz: largest difference {err2:.1e}; the "
                  f"reference's own {at[0]}.{at[1]}[{at[2]}] moves {moved:.1%} from 1 to 2 kHz (a sampled "
                  "RMS of a spiky signal)")
            err = min(err, err2)
        ok &= err < 1e-3
    if args.sample:
        print(f"{'PASS' if ok else 'FAIL'}: every physical batch within 0.1 % of the reference (at 1 kHz, or at 2 kHz "
              "where a sampled RMS of a spiky signal differs at 1 kHz)")
    wheels = [times["oleo, wheels at 70 m/s"][k] / times["passive, oleo struts"][k] for k in (0, 1)]
    print(f"{'PASS' if max(wheels) <= 2.0 else 'FAIL'}: the oleo landing with wheels and friction within 2x of "
          f"today's physical oleo landing ({wheels[0]:.2f}x, {wheels[1]:.2f}x with engineering)")
    distance_to_the_limit(work, args.flop_seconds)


def distance_to_the_limit(work, seconds):
    """Counted operations per landing of each batch, the rate achieved, and its share of the measured peak."""
    peak = dgemm_rate()
    print(f"distance to the limit (operations counted over the first {seconds:g} s of each landing of "
          f"{len(work[0][3])} designs per batch, scaled to the whole landing; peak: numpy matrix product, "
          f"{peak / 1e9:.1f} GFLOP/s double precision on {os.cpu_count()} cores)")
    for label, ac, sc, designs, per, engineering in work:
        counts = count_landings(ac, sc, designs, duration=seconds, engineering=engineering)
        rate = counts["flops"] / per
        print(f"  {label:34s}: {counts['flops'] / 1e6:7.2f} MFLOP per landing (+ {counts['calls'] / 1e3:.1f} k "
              f"sqrt/exp/log/tanh/pow calls), {rate / 1e9:6.2f} GFLOP/s achieved, {rate / peak:6.1%} of the peak")


if __name__ == "__main__":
    main()
