"""`vmwbc bench`'s verdicts on made-up figures (the benchmark itself is run, not tested: no test
asserts a time)."""

from vmwbc.studies.bench import report, targets_met


def figures(fast_ms=0.25, speedup=8.0, tau=1e-8, without=3.0, with_recording=2.6,
            overhead=1.1, strict_tau=1e-9):
    phase = {"median_ms": 0.1, "p95_ms": 0.2}
    return {"scenario": "made_up", "weights": "variable", "steps": 10,
            "phases": {"model update": phase, "recording (mean)": {"median_ms": 0.1,
                                                                   "p95_ms": None}},
            "fast_control_step_ms": {"median": fast_ms, "p95": fast_ms * 1.2},
            "side_by_side_ms": {"fast control step": phase, "cvxpy control step": phase},
            "speedup": speedup, "tau_difference": tau,
            "strict_over_fast": 3.0, "strict_tau_difference": strict_tau,
            "real_time_factor": {"without_recording": without, "with_recording": with_recording},
            "recording_overhead": overhead}


def test_every_target_met():
    assert all(targets_met(figures()).values())
    assert "not met" not in report([figures()])


def test_each_target_missed_on_its_own():
    missed = {
        "fast control step median ≤ 0.3 ms": figures(fast_ms=0.31),
        "cvxpy / fast ≥ 6×": figures(speedup=5.9),
        "τ difference ≤ 1e-6 ‖τ‖": figures(tau=2e-6),
        "strict paths' τ difference ≤ 1e-6 ‖τ‖": figures(strict_tau=2e-6),
        "real time ≥ 2× with recording": figures(without=2.1, with_recording=1.9),
        "recording costs ≤ 1.25× the wall time": figures(overhead=1.3),
    }
    for name, result in missed.items():
        verdicts = targets_met(result)
        assert not verdicts[name] and all(v for k, v in verdicts.items() if k != name), name
        assert f"target {name}: **not met**" in report([result])
