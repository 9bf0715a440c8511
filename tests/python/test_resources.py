"""Resources: nothing leaks across 1,000 calls (resident memory stays flat),
and the GIL is released while the library works."""
import os
import threading
import time
import tracemalloc
import warnings

import numpy as np

import subshade


def rss_bytes():
    with open("/proc/self/statm") as f:
        return int(f.read().split()[1]) * os.sysconf("SC_PAGE_SIZE")


def test_no_leak_across_1000_calls(tmp_path, default_mesh):
    p = np.full(default_mesh.num_vertices, 0.5)
    png = tmp_path / "x.png"

    def calls():
        s = subshade.shade(default_mesh, fields="all", levels=2, p=p, weights_level="auto")
        subshade.subdivide(default_mesh, levels=2, limit=True)
        subshade.render(s, "A4", size=(24, 16), samples=1, threads=1).save(png)
        default_mesh.info()
        subshade.eigen("loop", 5, p=1.0)
        try:
            subshade.shade(default_mesh, fields=("A3",), weights_level=0)  # an error path too
        except subshade.Error:
            pass

    with warnings.catch_warnings():
        warnings.simplefilter("ignore", subshade.SubshadeWarning)
        for _ in range(100):  # warm up: allocator pools, the thread pool, the font
            calls()
        tracemalloc.start()
        try:
            before, traced = rss_bytes(), tracemalloc.get_traced_memory()[0]
            for _ in range(1000):
                calls()
            grown, traced = rss_bytes() - before, tracemalloc.get_traced_memory()[0] - traced
        finally:
            tracemalloc.stop()
    # One round allocates about 1.5 MB in the library (resident memory) and numpy arrays
    # and dicts in Python (traced): a lost buffer shows in the first, one lost Python
    # object per call (28 bytes or more) as 28 KB in the second.
    assert grown < 1 << 20, f"resident memory grew by {grown / 1024:.0f} KiB over 1000 rounds"
    assert traced < 16 << 10, f"Python objects grew by {traced / 1024:.1f} KiB over 1000 rounds"


def test_gil_is_released_during_a_long_shade(default_mesh):
    """A pure-Python loop in the main thread keeps running while another thread shades."""
    done = threading.Event()
    result = {}

    def work():
        t = time.perf_counter()
        result["shade"] = subshade.shade(default_mesh, fields=("A4",), levels=8)
        result["seconds"] = time.perf_counter() - t
        done.set()

    th = threading.Thread(target=work)
    ticks, gap, last = 0, 0.0, time.perf_counter()
    th.start()
    while not done.is_set():  # runs only while the other thread does not hold the GIL
        now = time.perf_counter()
        gap, last = max(gap, now - last), now
        ticks += 1
    th.join()
    # Holding the GIL through the call would stop this loop for the whole run: one gap as
    # long as the call.  Released, the loop only waits for switch intervals (5 ms).
    assert result["seconds"] > 0.1, "the shading run is too short to tell"
    assert gap < result["seconds"] / 4, f"the main loop stalled {gap:.3f} s of a {result['seconds']:.3f} s run"
    assert ticks > 1000
