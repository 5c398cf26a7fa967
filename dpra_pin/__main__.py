"""The ``dpra`` executable and ``python -m dpra_pin``: SIGINT and SIGTERM handled from the
first instruction.

Only the standard library's ``signal`` is imported before the handlers below are in
place; they record what arrives while the package (numpy, argparse, the command's
module) is imported, and :mod:`dpra_pin.cli.signals` takes the record over when
:func:`run` starts the command line.
"""

import signal

early_signals: list[int] = []


def _record(signum, frame) -> None:
    early_signals.append(signum)


for _signum in (signal.SIGINT, signal.SIGTERM):
    signal.signal(_signum, _record)


def run() -> None:
    """Run ``dpra`` with ``sys.argv`` and exit with its status."""
    import sys

    from .cli import signals

    signals.adopt(early_signals)
    from .cli.main import main

    status = main()
    for signum in (signal.SIGINT, signal.SIGTERM):  # the work is done: exit with its status
        signal.signal(signum, signal.SIG_IGN)
    sys.exit(status)


if __name__ == "__main__":
    run()
