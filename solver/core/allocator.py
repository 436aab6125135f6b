"""Keep the pages of freed large arrays for the next step (glibc's malloc).

A step allocates its pair arrays afresh: at the paper's resolution about 3
million pairs, some 300 MB of kernel values, gradients and matrices. glibc's
malloc serves every allocation above its mmap threshold (at most 32 MB) with a
fresh mmap and returns it to the kernel on free, so each step faults those
pages in again, and the kernel zeroes each of them: in the headline run 9 % of
the CPU time was in the kernel (32,000 page faults a step), and the corrected
gradients took twice as long as with the pages kept (benchmarks/journal/2026-12-15-one-scan-pages-anderson.md).

``keep_freed_pages()`` tells malloc to serve large allocations from its heap
and to keep freed memory there (``mallopt``: no mmap allocations, a trim
threshold of 2 GiB). The peak memory is what it was; the resident memory
stays near the peak between steps. Elsewhere than glibc it does nothing.
"""
import ctypes
import ctypes.util

M_TRIM_THRESHOLD = -1  # glibc's mallopt parameter numbers (malloc.h)
M_MMAP_MAX = -4
TRIM_THRESHOLD = 2**31 - 1  # bytes of free heap top kept (mallopt takes an int)

_done = False


def keep_freed_pages():
    """Set malloc up once per process; returns whether it took effect (glibc only)."""
    global _done
    if _done:
        return True
    name = ctypes.util.find_library("c")
    try:
        libc = ctypes.CDLL(name)
        mallopt = libc.mallopt
    except (OSError, AttributeError, TypeError):
        return False
    mallopt.argtypes = (ctypes.c_int, ctypes.c_int)
    _done = bool(mallopt(M_MMAP_MAX, 0)) and bool(mallopt(M_TRIM_THRESHOLD, TRIM_THRESHOLD))
    return _done
