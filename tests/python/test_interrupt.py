"""optimize releases the GIL while it runs; Ctrl-C (KeyboardInterrupt) and CancelToken stop it
with the best configuration so far. No wall-clock limits decide: the runs have budgets that would
last hours, so only the interruption can end them (a failure shows as status "limit" after the
time limit, or as a hang)."""
import _thread
import threading
import time

import pytest

import dodeca

HUGE = 10 ** 10          # annealing iterations: only an interruption ends the run
LIMIT = 900.0            # seconds: the fallback end of a run that was not interrupted


def interrupt_when(event):
    """A thread that sends KeyboardInterrupt to the main thread once `event` is set."""
    def run():
        event.wait()
        _thread.interrupt_main()
    t = threading.Thread(target=run, daemon=True)
    t.start()
    return t


def test_keyboard_interrupt_returns_the_best_so_far():
    found = threading.Event()

    def progress(p):
        if p["incumbent"] is not None:
            found.set()

    t = interrupt_when(found)
    r = dodeca.optimize(12, 6, iterations=HUGE, time_limit=LIMIT, progress=progress)
    t.join()
    assert r.status == "interrupted"
    assert r.configuration is not None and len(r.configuration) == 12
    assert r.recheck["valid"] and r.recheck["dof"] == 6 and r.recheck["agrees"]
    assert dodeca.model(r.configuration).dof == 6


def test_keyboard_interrupt_with_nothing_found_is_raised():
    # The MIP without a warm start reports its root bound before it has any configuration: that
    # first report sends Ctrl-C and holds the solver until the run has taken it.
    token = dodeca.CancelToken()
    seen = []

    def progress(p):
        if not seen:
            seen.append(p)
            _thread.interrupt_main()
            while not token.requested:
                time.sleep(0.001)

    with pytest.raises(KeyboardInterrupt):
        dodeca.optimize(4, 4, method="mip", warm_start=0, time_limit=LIMIT, cancel=token, progress=progress)
    assert seen[0]["incumbent"] is None and seen[0]["phase"] == "mip"


def test_gil_is_released_while_optimize_runs():
    token = dodeca.CancelToken()
    started = threading.Event()
    counted = []

    def python_work():
        started.wait()  # optimize is running
        n = 0
        while n < 200000:  # pure Python: runs only while optimize does not hold the GIL
            n += 1
        counted.append(n)
        token.request()

    t = threading.Thread(target=python_work)
    t.start()
    r = dodeca.optimize(12, 6, iterations=HUGE, time_limit=LIMIT, cancel=token, progress=lambda p: started.set())
    t.join()
    assert counted == [200000]
    assert token.requested
    assert r.status == "interrupted" and r.configuration is not None


def test_progress_exception_stops_the_run_and_is_raised():
    class Stop(Exception):
        pass

    def progress(p):
        raise Stop(p["phase"])

    with pytest.raises(Stop, match="search"):
        dodeca.optimize(12, 6, iterations=HUGE, time_limit=LIMIT, progress=progress)
