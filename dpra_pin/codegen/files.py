"""Writing the kernel of a design into a folder (``dpra codegen -o DIR``)."""

from __future__ import annotations

import os
import subprocess
from dataclasses import dataclass
from pathlib import Path

from ..files import atomic_write, check_output_dir
from ..params import Params
from ..validation import check_bool, check_params
from .build import COMPILE_FLAGS, compile_c
from .kernel import SOURCE, GeneratedKernel, generate_kernel
from .selftest import SELF_TEST, self_test_program

__all__ = ["SelfTestResult", "run_self_test", "write_kernel"]

#: Seconds the self-test program may run.
_TIMEOUT = 120


def write_kernel(
    params: Params, folder: os.PathLike | str, *, self_test: bool = True
) -> tuple[GeneratedKernel, list[Path]]:
    """Generate the kernel of a design and write it into ``folder`` (atomically).

    Args:
        params: The design.
        folder: The folder (created if missing).
        self_test: Also write ``dpra_kernel_test.c`` (:mod:`.selftest`).

    Returns:
        The kernel and the paths written (``dpra_kernel.h``, ``dpra_kernel.c``, then the
        self-test).

    Raises:
        InputError: ``folder`` is not a writable folder.
        ParameterError: A design whose kinematics do not exist.
        SamplingError: A design with no workspace to sample the self-test's cases from.
    """
    check_params(params)
    self_test = check_bool(self_test, "self_test")
    out = check_output_dir(folder, "output folder")
    kernel = generate_kernel(params)
    texts = dict(kernel.files)
    if self_test:
        texts[SELF_TEST] = self_test_program(params)
    return kernel, [atomic_write(out / name, text, "output folder") for name, text in texts.items()]


@dataclass(frozen=True)
class SelfTestResult:
    """The outcome of the compiled self-test.

    Attributes:
        passed: Whether it exited with status 0.
        output: What it printed.
        program: The compiled program.
    """

    passed: bool
    output: str
    program: Path


def run_self_test(folder: os.PathLike | str) -> SelfTestResult:
    """Compile the kernel and its self-test in ``folder`` (written by :func:`write_kernel`)
    with the system's compiler and :data:`~.build.COMPILE_FLAGS`, and run it.

    Raises:
        CompilerError: No compiler, or the files do not compile warning-free.
    """
    folder = Path(folder)
    program = compile_c(
        [folder / SELF_TEST, folder / SOURCE],
        folder / "dpra_kernel_test",
        shared=False,
        flags=[*COMPILE_FLAGS, f"-I{folder}"],
    )
    done = subprocess.run(
        [str(program)], capture_output=True, text=True, timeout=_TIMEOUT, check=False
    )
    return SelfTestResult(done.returncode == 0, done.stdout + done.stderr, program)
