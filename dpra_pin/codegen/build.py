"""Compiling the generated kernel with the system's C compiler and calling it from Python.

Nothing here is needed to install or use the package: the tests, ``dpra bench`` and the
checks of :mod:`dpra_pin.codegen` use it where a compiler is present (:func:`find_compiler`:
``$CC``, else ``cc``, ``gcc`` or ``clang`` on ``PATH``). :class:`CompiledKernel` loads the
shared library through :mod:`ctypes`, one call per configuration (the per-call overhead of
ctypes is microseconds: timings are taken in C, :mod:`dpra_pin.benchmark.compiled`).
"""

from __future__ import annotations

import ctypes
import os
import shutil
import subprocess
import tempfile
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import ClassVar

import numpy as np

from ..errors import CompilerError
from ..params import Params
from .kernel import GeneratedKernel, generate_kernel

__all__ = [
    "COMPILE_FLAGS",
    "CompiledKernel",
    "KernelCall",
    "build_kernel",
    "compile_c",
    "find_compiler",
    "write_sources",
]

#: The flags the kernel must compile with, warning-free.
COMPILE_FLAGS: tuple[str, ...] = ("-std=c99", "-Wall", "-Wextra", "-Werror", "-O2")
_DOUBLE_P = ctypes.POINTER(ctypes.c_double)
#: Seconds a compilation may take.
_TIMEOUT = 300


def find_compiler() -> str | None:
    """The C compiler: ``$CC`` if set, else the first of ``cc``, ``gcc``, ``clang`` on
    ``PATH``; ``None`` if there is none."""
    names = [os.environ["CC"]] if os.environ.get("CC") else ["cc", "gcc", "clang"]
    for name in names:
        path = shutil.which(name)
        if path:
            return path
    return None


def compile_c(
    sources: Sequence[os.PathLike | str],
    output: os.PathLike | str,
    *,
    shared: bool,
    flags: Sequence[str] = COMPILE_FLAGS,
    compiler: str | None = None,
) -> Path:
    """Compile C sources into a program or (``shared``) a shared library.

    Returns:
        The path of the output.

    Raises:
        CompilerError: No compiler, or the compilation failed (its messages).
    """
    cc = compiler or find_compiler()
    if cc is None:
        raise CompilerError(None, "no C compiler found (set CC, or install gcc)")
    cmd = [cc, *flags, *(("-shared", "-fPIC") if shared else ()), "-o", str(output)]
    cmd += [str(s) for s in sources] + ["-lm"]
    try:
        done = subprocess.run(cmd, capture_output=True, text=True, timeout=_TIMEOUT, check=False)
    except (OSError, subprocess.TimeoutExpired) as exc:
        raise CompilerError(cc, str(exc)) from None
    if done.returncode != 0:
        lines = (done.stderr or done.stdout).strip().splitlines()
        raise CompilerError(cc, "; ".join(lines[:8]) or f"exit status {done.returncode}")
    return Path(output)


def write_sources(kernel: GeneratedKernel, folder: os.PathLike | str) -> list[Path]:
    """Write the kernel's files into ``folder`` (plain writes: a scratch folder)."""
    out = []
    for name, text in kernel.files.items():
        path = Path(folder) / name
        path.write_text(text, encoding="utf-8")
        out.append(path)
    return out


def build_kernel(
    params: Params | GeneratedKernel,
    folder: os.PathLike | str | None = None,
    *,
    extra_sources: Sequence[os.PathLike | str] = (),
    flags: Sequence[str] = COMPILE_FLAGS,
) -> CompiledKernel:
    """Generate (if given parameters), compile and load the kernel of a design.

    Args:
        params: The design, or its generated kernel.
        folder: Where to write the sources and the library (default: a new temporary
            folder, left for the library's lifetime).
        extra_sources: More C files compiled into the library (e.g. a timing harness).
        flags: Compiler flags.

    Raises:
        CompilerError: No compiler, or the compilation failed.
    """
    kernel = params if isinstance(params, GeneratedKernel) else generate_kernel(params)
    folder = Path(folder) if folder is not None else Path(tempfile.mkdtemp(prefix="dpra-kernel-"))
    folder.mkdir(parents=True, exist_ok=True)
    source = write_sources(kernel, folder)[1]
    lib = compile_c(
        [source, *extra_sources],
        folder / "libdpra_kernel.so",
        shared=True,
        flags=[*flags, f"-I{folder}"],
    )
    return CompiledKernel(lib, kernel)


@dataclass(frozen=True)
class KernelCall:
    """What one call of the kernel returned.

    Attributes:
        status: The status code (``dpra_kernel.h``).
        T: The tool pose (4, 4) (``dpra_direct_kinematics``), or ``None``.
        theta: The central joints (6,), or ``None``.
        J: The Jacobian (6, 6) (``dpra_jacobian``), or ``None``.
        da: The actuator rates (6,) (``dpra_control_cycle``), or ``None``.
    """

    status: int
    T: np.ndarray | None = None
    theta: np.ndarray | None = None
    J: np.ndarray | None = None
    da: np.ndarray | None = None


def _ptr(x: np.ndarray):
    return x.ctypes.data_as(_DOUBLE_P)


def _buffer(values, n: int) -> np.ndarray:
    """A C-contiguous float64 copy of ``n`` values (the kernel reads exactly ``n``)."""
    out = np.ascontiguousarray(values, dtype=np.float64).reshape(-1)
    if out.size != n:
        raise ValueError(f"expected {n} values, got {out.size}")
    return out.copy()


class CompiledKernel:
    """The compiled kernel of one design, loaded through :mod:`ctypes`.

    Attributes:
        path: The shared library.
        kernel: Its sources.
        lib: The :class:`ctypes.CDLL`.
    """

    #: The API: ``{function: number of array arguments}``.
    SIGNATURES: ClassVar[dict[str, int]] = {
        "dpra_direct_kinematics": 3,
        "dpra_direct_kinematics_warm": 4,
        "dpra_jacobian": 2,
        "dpra_control_cycle": 3,
        "dpra_control_cycle_warm": 4,
    }

    def __init__(self, path: os.PathLike | str, kernel: GeneratedKernel) -> None:
        self.path, self.kernel = Path(path), kernel
        self.lib = ctypes.CDLL(str(self.path))
        for name, n in self.SIGNATURES.items():
            fn = getattr(self.lib, name)
            fn.restype, fn.argtypes = ctypes.c_int, [_DOUBLE_P] * n
        self.lib.dpra_status_message.restype = ctypes.c_char_p
        self.lib.dpra_status_message.argtypes = [ctypes.c_int]

    def direct_kinematics(self, a, theta_prev=None) -> KernelCall:
        """``dpra_direct_kinematics`` (or ``_warm`` from ``theta_prev``) of six actuators."""
        a = _buffer(a, 6)
        T, theta = np.full(16, np.nan), np.full(6, np.nan)
        if theta_prev is None:
            s = self.lib.dpra_direct_kinematics(_ptr(a), _ptr(T), _ptr(theta))
        else:
            w = _buffer(theta_prev, 6)
            s = self.lib.dpra_direct_kinematics_warm(_ptr(a), _ptr(w), _ptr(T), _ptr(theta))
        return KernelCall(s, T=T.reshape(4, 4), theta=theta)

    def jacobian(self, a) -> KernelCall:
        """``dpra_jacobian`` of six actuators."""
        a, J = _buffer(a, 6), np.full(36, np.nan)
        return KernelCall(self.lib.dpra_jacobian(_ptr(a), _ptr(J)), J=J.reshape(6, 6))

    def control_cycle(self, a, twist, theta=None) -> KernelCall:
        """``dpra_control_cycle`` (or ``_warm``, ``theta`` the previous joints: the
        returned ``theta`` is the new one)."""
        a, v, da = _buffer(a, 6), _buffer(twist, 6), np.full(6, np.nan)
        if theta is None:
            return KernelCall(self.lib.dpra_control_cycle(_ptr(a), _ptr(v), _ptr(da)), da=da)
        th = _buffer(theta, 6)
        s = self.lib.dpra_control_cycle_warm(_ptr(a), _ptr(v), _ptr(th), _ptr(da))
        return KernelCall(s, theta=th, da=da)

    def status_message(self, status: int) -> str:
        """``dpra_status_message``."""
        return self.lib.dpra_status_message(int(status)).decode()
