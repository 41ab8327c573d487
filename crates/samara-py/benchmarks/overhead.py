"""Speed of the Python layer, measured in one process.

1. Overhead of ``samara.run`` on one 20-s baseline flight with output off
   (``run.output_interval_s = 0``) against the same call in Rust alone
   (``samara._samara.time_rust``), in interleaved pairs, each timed in the calling thread's
   CPU time (both run on it; the load of other processes barely moves it); the median of
   the pair ratios.
2. ``run_batch`` of 200 flights on 1 and on 2 threads (best of 3, alternating).
3. With ``--clusters``: the same 200 flights as a study on a local Dask cluster (2 workers,
   1 thread each) and on local Ray (2 CPUs), against ``run_batch`` on 2 threads.

Run: python crates/samara-py/benchmarks/overhead.py [--pairs 40] [--clusters]
Wall-clock numbers move with the machine's load; the ratios are taken side by side.
"""

import argparse
import statistics
import time

import samara


def overhead(pairs: int) -> None:
    s = samara.Scenario.preset("baseline").set("run.output_interval_s", 0.0)
    samara.run(s)  # warm up
    # CPU time of this thread (both calls run on it): other processes' load barely moves it
    clock = time.thread_time
    rust, py = [], []
    for _ in range(pairs):
        start = clock()
        samara._samara.time_rust(s, 1)
        middle = clock()
        samara.run(s)
        rust.append(middle - start)
        py.append(clock() - middle)
    ratios = [p / r for p, r in zip(py, rust)]
    med = statistics.median(ratios)
    print(f"one 20-s baseline flight, output off ({pairs} interleaved pairs, thread CPU time):")
    print(f"  Rust alone   median {statistics.median(rust) * 1e3:.3f} ms")
    print(f"  samara.run   median {statistics.median(py) * 1e3:.3f} ms")
    print(f"  overhead     median of pair ratios {100 * (med - 1):+.2f} %, "
          f"of medians {100 * (statistics.median(py) / statistics.median(rust) - 1):+.2f} %")


BATCH = """
name = "bench-200"
preset = "case2"
set = ["run.output_interval_s=0", "integrator.rtol=1e-8", "integrator.atol=1e-8"]
[[sweep]]
key = "actuator.t1_s"
values = [{values}]
"""


def batch_study() -> str:
    return BATCH.format(values=", ".join(f"{3.0 + 0.01 * i:.2f}" for i in range(200)))


def scaling() -> float:
    study = samara.Study.from_toml(batch_study())
    best = {1: float("inf"), 2: float("inf")}
    cpu = {1: float("inf"), 2: float("inf")}
    for _ in range(3):
        for threads in (1, 2):
            start, start_cpu = time.perf_counter(), time.process_time()
            samara.run_batch(study, threads=threads)
            best[threads] = min(best[threads], time.perf_counter() - start)
            cpu[threads] = min(cpu[threads], time.process_time() - start_cpu)
    print("run_batch of 200 20-s Case 2 flights (best of 3):")
    print(f"  wall: 1 thread {best[1]:.3f} s, 2 threads {best[2]:.3f} s, speed-up {best[1] / best[2]:.2f}x")
    # CPU seconds spent, all threads: equal at 1 and 2 threads means the threads do not get
    # in each other's way; the wall-clock speed-up then depends on two free cores
    print(f"  CPU:  1 thread {cpu[1]:.3f} s, 2 threads {cpu[2]:.3f} s, ratio {cpu[2] / cpu[1]:.3f}")
    return best[2]


def clusters(reference: float) -> None:
    from dask.distributed import Client, LocalCluster

    import samara.dask
    import samara.ray

    text = batch_study()
    with LocalCluster(n_workers=2, threads_per_worker=1, dashboard_address=None) as cluster, Client(cluster) as client:
        samara.dask.run_study(text, client, chunk=10)  # warm the workers
        start = time.perf_counter()
        samara.dask.run_study(text, client)
        dask_s = time.perf_counter() - start
    import ray

    ray.init(num_cpus=2, include_dashboard=False, log_to_driver=False)
    try:
        samara.ray.run_study(text, chunk=10)  # warm the workers
        start = time.perf_counter()
        samara.ray.run_study(text)
        ray_s = time.perf_counter() - start
    finally:
        ray.shutdown()
    print("the same 200 flights as a study on 2 local workers (efficiency = run_batch time / time):")
    print(f"  Dask {dask_s:.3f} s ({100 * reference / dask_s:.0f} %)   Ray {ray_s:.3f} s ({100 * reference / ray_s:.0f} %)")


def main() -> None:
    parser = argparse.ArgumentParser()
    parser.add_argument("--pairs", type=int, default=40)
    parser.add_argument("--clusters", action="store_true")
    args = parser.parse_args()
    overhead(args.pairs)
    reference = scaling()
    if args.clusters:
        clusters(reference)


if __name__ == "__main__":
    main()
