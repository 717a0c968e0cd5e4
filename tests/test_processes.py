"""Worker processes (wheelvib/processes.py): ``run_tasks`` with the caller as a worker."""

from __future__ import annotations

import math
import os

import pytest

from wheelvib.processes import run_tasks, watched_process_pool


def test_caller_works_beside_the_pool_in_order_with_progress():
    """``caller=True``: the results are in task order whoever ran them (this process or
    the pool's worker), progress counts every task once, and an error of a task is
    raised in the caller."""
    seen = []
    tasks = [(float(i),) for i in range(12)]
    with watched_process_pool(1) as pool:
        out = run_tasks(math.sqrt, tasks, pool, caller=True,
                        progress=lambda d, t: seen.append((d, t)))  # fmt: skip
        assert out == [math.sqrt(i) for i in range(12)]
        assert seen == [(d, 12) for d in range(1, 13)]
        # the caller runs the first task itself, at once
        pids = run_tasks(os.getpid, [()] * 2, pool, caller=True)
        assert pids[0] == os.getpid()
        with pytest.raises(ValueError):
            run_tasks(math.sqrt, [(1.0,), (-1.0,), (4.0,)], pool, caller=True)
