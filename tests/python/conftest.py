"""Set-up of the Python tests, before numpy and soro load OpenBLAS.

The laws written in Python compute what the C++ laws compute bit for bit when numpy's products add
up in the order Eigen's do (docs/python.md). OpenBLAS picks its kernels by CPU: on a CPU with
AVX-512 it takes its SkylakeX kernels, whose matrix-vector products add up in another order (the
last bit differs, about 1e-16 relative). The tests check the bit-for-bit claim on any machine, so
on such a CPU they ask OpenBLAS for its AVX2 (Haswell) kernels, which every AVX-512 CPU also runs;
the soro processes the tests start inherit the setting."""
import os


def _cpu_flags():
    try:
        with open("/proc/cpuinfo") as info:
            for line in info:
                if line.startswith("flags"):
                    return set(line.split(":", 1)[1].split())
    except OSError:
        pass
    return set()


if "OPENBLAS_CORETYPE" not in os.environ and {"avx512f", "avx2"} <= _cpu_flags():
    os.environ["OPENBLAS_CORETYPE"] = "Haswell"
