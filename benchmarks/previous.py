"""The previous estimators (laban and smooth as they were before issue 8), built from the
repository's history so that `make bench` can print their figures beside today's on the
same trials in the same run, without keeping their code in the tree.

The C core of PREVIOUS_COMMIT is read with `git show`, compiled with the host's gcc into
a temporary shared library and called through ctypes with each trial's arrays (float32,
as the core takes them). Without git history (a source archive) the section says so.
"""

from __future__ import annotations

import ctypes
import subprocess
import tempfile
from collections.abc import Callable
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
#: The last commit with the previous estimator (LabanAhrs, LabanSmooth), defaults as they were.
PREVIOUS_COMMIT = "2a2e06b"

_SHIM = r"""
#include <stdlib.h>
#include "LabanAhrs.h"
#include "LabanSmooth.h"
void PreviousLaban(const float *g, const float *a, const float *m, const float *dt, size_t n, float *q) {
    LabanAhrs state;
    LabanAhrsInitialise(&state, &LabanAhrsDefaultSettings);
    LabanAhrsRun(&state, g, a, m, dt, 1, n, q);
}
void PreviousLabanStates(const float *g, const float *a, const float *m, const float *dt, size_t n, float *q,
                         float *states) {
    /* Per sample: the push weight (the share of the tilt gain kept) and the field weight. */
    LabanAhrs state;
    LabanAhrsInitialise(&state, &LabanAhrsDefaultSettings);
    for (size_t k = 0; k < n; k++) {
        LabanAhrsRun(&state, &g[3 * k], &a[3 * k], &m[3 * k], &dt[k], 1, 1, &q[4 * k]);
        states[2 * k] = state.pushWeight;
        states[2 * k + 1] = state.fieldWeight;
    }
}
int PreviousSmooth(const float *g, const float *a, const float *m, const float *dt, size_t n, float *q) {
    float *work = malloc(sizeof(float) * LabanSmoothWorkspaceSize(n));
    if (work == NULL) return 0;
    LabanSmoothRun(&LabanSmoothDefaultSettings, g, a, m, dt, 1, n, q, work);
    free(work);
    return 1;
}
"""

#: (gyroscope rad/s, accelerometer m/s², magnetometer µT with NaN rows, dt s per sample) → (N, 4) body → NWU
Estimator = Callable[[np.ndarray, np.ndarray, np.ndarray, np.ndarray], np.ndarray]


def _git(*args: str) -> str:
    return subprocess.run(["git", *args], cwd=ROOT, check=True, capture_output=True, text=True).stdout


def build(workdir: Path) -> ctypes.CDLL:
    """Compiles PREVIOUS_COMMIT's src/core with the shim into workdir; raises RuntimeError
    (the cause and the fix) when git or gcc cannot."""
    try:
        files = _git("ls-tree", "--name-only", f"{PREVIOUS_COMMIT}:src/core").split()
    except (subprocess.CalledProcessError, FileNotFoundError) as error:
        raise RuntimeError(
            f"the previous estimator is built from commit {PREVIOUS_COMMIT} of this repository's history, which "
            f"git cannot read here ({error}); run the benchmark in a clone with its history"
        ) from error
    for name in files:
        (workdir / name).write_text(_git("show", f"{PREVIOUS_COMMIT}:src/core/{name}"), encoding="utf-8")
    (workdir / "shim.c").write_text(_SHIM, encoding="utf-8")
    sources = [str(workdir / name) for name in files if name.endswith(".c")] + [str(workdir / "shim.c")]
    library = workdir / "libprevious.so"
    command = ["gcc", "-O2", "-std=c99", "-fPIC", "-shared", "-fno-math-errno", f"-I{workdir}", *sources,
               "-o", str(library), "-lm"]  # fmt: skip
    result = subprocess.run(command, capture_output=True, text=True)
    if result.returncode != 0:
        raise RuntimeError(f"building the previous estimator failed:\n{result.stderr}")
    return ctypes.CDLL(str(library))


def _caller(function: Callable[..., int | None]) -> Estimator:
    floats = ctypes.POINTER(ctypes.c_float)

    def run(gyr: np.ndarray, acc: np.ndarray, mag: np.ndarray, dt: np.ndarray) -> np.ndarray:
        arrays = [np.ascontiguousarray(x, dtype=np.float32) for x in (gyr, acc, mag, dt)]
        out = np.zeros((len(arrays[0]), 4), dtype=np.float32)
        function(*[a.ctypes.data_as(floats) for a in arrays], ctypes.c_size_t(len(out)), out.ctypes.data_as(floats))
        return out.astype(np.float64)

    return run


def laban_states(
    library: ctypes.CDLL, gyr: np.ndarray, acc: np.ndarray, mag: np.ndarray, dt: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """The previous laban's quaternions (N, 4) and, per sample, its push weight and its
    field weight (N, 2): the states that the diagnosis plots show."""
    floats = ctypes.POINTER(ctypes.c_float)
    arrays = [np.ascontiguousarray(x, dtype=np.float32) for x in (gyr, acc, mag, dt)]
    out = np.zeros((len(arrays[0]), 4), dtype=np.float32)
    states = np.zeros((len(arrays[0]), 2), dtype=np.float32)
    library.PreviousLabanStates(
        *[a.ctypes.data_as(floats) for a in arrays],
        ctypes.c_size_t(len(out)),
        out.ctypes.data_as(floats),
        states.ctypes.data_as(floats),
    )
    return out.astype(np.float64), states.astype(np.float64)


def estimators() -> tuple[dict[str, Estimator], tempfile.TemporaryDirectory[str]]:
    """The previous laban and smooth by the names the tables use; keep the returned
    directory alive while they are used (the library lives there)."""
    directory = tempfile.TemporaryDirectory(prefix="laban-previous-")
    library = build(Path(directory.name))
    return {
        f"laban (before, {PREVIOUS_COMMIT})": _caller(library.PreviousLaban),
        f"smooth (before, {PREVIOUS_COMMIT})": _caller(library.PreviousSmooth),
    }, directory
