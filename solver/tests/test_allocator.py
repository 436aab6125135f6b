"""solver.core.allocator: a large array freed and allocated again is not faulted in again (glibc)."""
import resource

import numpy as np
import pytest

from solver.core import allocator

WORDS = 2**24  # 128 MiB of float64, far above glibc's largest mmap threshold (32 MiB)
HUGE_PAGES = WORDS * 8 // 2**21  # a fresh mapping faults in at least one per 2 MiB huge page (64), 4 KiB pages 32,768


def _faults_of_a_reallocation():
    a = np.ones(WORDS)
    del a
    before = resource.getrusage(resource.RUSAGE_SELF).ru_minflt
    b = np.ones(WORDS)  # writes every page
    faults = resource.getrusage(resource.RUSAGE_SELF).ru_minflt - before
    assert b.sum() == WORDS
    return faults


def test_a_freed_large_array_keeps_its_pages_for_the_next_one():
    if not allocator.keep_freed_pages():
        pytest.skip("not glibc: mallopt is not there")
    # the fewest of three tries: faults the kernel takes for its own reasons on a loaded machine
    # (193 once, in a clean-clone CI run beside another simulation) only add to the count
    faults = min(_faults_of_a_reallocation() for _ in range(3))
    # reused pages fault none in (a quarter of the fewest a fresh mapping takes: the interpreter's own)
    assert faults < HUGE_PAGES / 4, f"{faults} page faults, where a fresh mapping takes at least {HUGE_PAGES}"
