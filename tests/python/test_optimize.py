"""dodeca.optimize against `dodeca optimize --json` on the same requests (iteration budgets, so
that the results do not depend on the machine), its progress reports and its errors."""
import json
import platform
import subprocess
import sys

import pytest

import dodeca
from conftest import assert_same, cli_error, cli_json, respelled


def cli_optimize(*args):
    return cli_json("optimize", "--quiet", *args)


@pytest.mark.parametrize("modules,dof,objective,seed,threads", [
    (4, 4, "torque", 3, 1), (6, 6, "torque", 5, 2), (8, 6, "thrust", 2, 2), (5, 4, "sigma1", 1, 1),
    (6, 4, "power", 4, 2), (8, 6, "ellipse", 6, 2)])
def test_search_is_the_clis(modules, dof, objective, seed, threads):
    ref = cli_optimize("--modules", modules, "--dof", dof, "--objective", objective, "--seed", seed,
                       "--threads", threads, "--iterations", 400)
    r = dodeca.optimize(modules, dof, objective, seed=seed, threads=threads, iterations=400)
    assert_same(r.json, ref)
    assert r.value == ref["value"] and r.status == ref["status"] and r.recheck == ref["recheck"]
    assert r.gap is None and r.bound is None  # the search proves no bound
    assert r.configuration.to_json() == dodeca.Configuration(**{k: ref["config"][k] for k in ("modules", "module", "name")}).to_json()
    assert len(r.configuration) == modules and dodeca.model(r.configuration).dof == dof


def test_constraints_reach_the_library(out_dir):
    start = dodeca.Configuration.builtin("hexarotor-6dof")
    path = out_dir / "optimize-start.json"
    start.save(str(path))
    ref = cli_optimize("--modules", 6, "--dof", 6, "--iterations", 300, "--threads", 1, "--seed", 2,
                       "--start", path, "--min-authority", "tz=0.5", "--min-authority", "fz=10", "--layers", 2,
                       "--no-wake")
    r = dodeca.optimize(6, 6, iterations=300, threads=1, seed=2, start=start, min_authority={"tz": 0.5, "fz": 10},
                        layers=2, wake=False)
    assert_same(r.json, ref)
    r2 = dodeca.optimize(6, 6, iterations=300, threads=1, seed=2, start=start, min_authority=["tz=0.5", "fz=10"],
                         layers=2, wake=False)
    assert_same(r2.json, r.json)
    ref = cli_optimize("--modules", 4, "--dof", 4, "--iterations", 300, "--threads", 1, "--hover-input", "uniform")
    assert_same(dodeca.optimize(4, 4, iterations=300, threads=1, hover="uniform").json, ref)
    wall = {"tube": {"wall_m": 0.0015}}
    ref = cli_optimize("--modules", 4, "--dof", 4, "--iterations", 200, "--threads", 1, "--max-hover-deflection", "0.5",
                       "--start", _saved(start_with(wall), out_dir))
    r = dodeca.optimize(4, 4, iterations=200, threads=1, max_hover_deflection=0.5, start=start_with(wall))
    assert_same(r.json, ref)
    assert r.configuration.module["tube"]["wall_m"] == 0.0015


def start_with(module):
    return dodeca.Configuration.builtin("quadrotor").with_module_params(module)


def _saved(c, out_dir):
    path = out_dir / "optimize-start-quad.json"
    c.save(str(path))
    return path


def test_mip_is_the_clis():
    ref = cli_optimize("--modules", 4, "--dof", 4, "--method", "mip", "--iterations", 300, "--time-limit", 120)
    r = dodeca.optimize(4, 4, method="mip", iterations=300, time_limit=120)
    assert ref["status"] == "optimal"  # finished before the limit, so independent of the machine
    assert_same(r.json, ref, skip={"seconds", "time_to_best_s", "warm_start"})
    assert r.bound == ref["bound"] and r.gap == ref["gap"] and r.json["nodes"] == ref["nodes"]


def test_rounds_follow_the_clis_rule():
    # rounds=R runs R rounds as --rounds R does; iterations alone is one round (reproducible);
    # neither is the anytime search, which runs until the time limit and ends with status "limit"
    # on any machine.
    ref = cli_optimize("--modules", 4, "--dof", 4, "--iterations", 300, "--threads", 1, "--rounds", 3)
    r = dodeca.optimize(4, 4, iterations=300, threads=1, rounds=3)
    assert_same(r.json, ref)
    assert r.json["rounds"] == 3
    assert dodeca.optimize(4, 4, iterations=300, threads=1).json["rounds"] == 1
    anytime = dodeca.optimize(4, 4, threads=1, time_limit=1.0)
    assert anytime.status == "limit" and anytime.seconds >= 1.0
    assert anytime.recheck["agrees"]


def test_mip_budgets_reach_the_library():
    # node_limit, start_samples and root_cut_passes as the CLI's flags: the same proven optimum
    # with the root cut loop off.
    ref = cli_optimize("--modules", 4, "--dof", 4, "--method", "mip", "--iterations", 300, "--time-limit", 120,
                       "--root-cut-passes", 0, "--start-samples", 1000)
    r = dodeca.optimize(4, 4, method="mip", iterations=300, time_limit=120, root_cut_passes=0, start_samples=1000)
    assert ref["status"] == "optimal" and ref["root_cut_passes"] == 0
    assert_same(r.json, ref, skip={"seconds", "seconds_spent", "time_to_best_s", "warm_start"})


def test_progress_has_the_cli_fields():
    reports = []
    r = dodeca.optimize(8, 6, iterations=3000, threads=2, progress=reports.append)
    assert r.status in ("feasible", "optimal")
    assert reports, "no progress report"
    for p in reports:
        assert set(p) == {"phase", "seconds", "incumbent", "bound", "gap", "evaluations"}
        assert p["phase"] == "search" and p["bound"] is None and p["gap"] is None
    values = [p["incumbent"] for p in reports if p["incumbent"] is not None]
    assert values == sorted(values)  # the incumbent of a maximisation only improves
    mip_reports = []
    dodeca.optimize(4, 4, method="mip", iterations=300, time_limit=120, progress=mip_reports.append)
    assert any(p["phase"] == "mip" and "nodes" in p for p in mip_reports)


def test_errors_are_the_clis():
    for args, kwargs in [(["--method", "annealing"], {"method": "annealing"}),
                         (["--objective", "speed"], {"objective": "speed"}),
                         (["--min-authority", "tq=1"], {"min_authority": {"tq": 1}}),
                         (["--threads", "0"], {"threads": 0}),
                         (["--time-limit", "-1"], {"time_limit": -1.0}),
                         (["--method", "mip", "--root-cut-passes", "-1"], {"method": "mip", "root_cut_passes": -1}),
                         (["--method", "mip", "--node-limit", "-1"], {"method": "mip", "node_limit": -1}),
                         (["--rounds", "-1"], {"rounds": -1})]:
        code, message = cli_error("optimize", "--modules", 6, "--dof", 6, *args)
        assert code == 2, args
        with pytest.raises(dodeca.InputError) as e:
            dodeca.optimize(6, 6, **kwargs)
        assert str(e.value) == respelled(message)
    code, message = cli_error("optimize", "--modules", 3, "--dof", 6)
    assert code == 3
    with pytest.raises(dodeca.Infeasible) as e:
        dodeca.optimize(3, 6)
    assert str(e.value) == message


def test_allocator_setting_changes_speed_not_results():
    # Process-wide, so it runs in a child interpreter; the certified 4-module optimum there (after
    # the setting) is this process's (without it), node for node (one thread: a shared incumbent
    # makes node counts depend on timing).
    child = ("import json, dodeca; ok = dodeca.tune_allocator_for_solvers(); "
             "r = dodeca.optimize(4, 4, method='certify', time_limit=120, warm_start=0, threads=1); "
             "print(json.dumps({'ok': ok, 'value': r.value, 'status': r.status, 'nodes': r.json['nodes']}))")
    out = subprocess.run([sys.executable, "-c", child], capture_output=True, text=True, check=True).stdout
    tuned = json.loads(out)
    here = dodeca.optimize(4, 4, method="certify", time_limit=120, warm_start=0, threads=1)
    assert tuned["ok"] == (platform.libc_ver()[0] == "glibc")
    assert tuned["status"] == here.status == "optimal"
    assert tuned["value"] == here.value and tuned["nodes"] == here.json["nodes"]
