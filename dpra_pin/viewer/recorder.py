"""A meshcat scene kept in memory: the commands a browser replays to draw it.

:class:`SceneRecorder` stands in for meshcat's ZMQ window (``meshcat.Visualizer(window=
SceneRecorder())``): every ``set_object`` / ``set_transform`` / ``set_property`` /
``delete`` that :class:`~dpra_pin.viewer.scene.DpraViewer` (and Pinocchio's visualizer)
sends is packed with msgpack, exactly as meshcat's server would forward it to a browser,
and kept, the latest command per (type, path, property) replacing the previous one;
replaying what is kept, in the order of the last sends, draws the scene as it is.
Each command is stamped with a running count, so a page that has drawn the scene up to
count ``n`` asks for :meth:`SceneRecorder.since` ``(n)`` and replays only what changed
(meshcat's ``viewer.handle_command_bytearray``).
"""

from __future__ import annotations

import threading
from dataclasses import dataclass

import umsgpack

__all__ = ["SceneRecorder", "SceneUpdate"]


@dataclass(frozen=True)
class SceneUpdate:
    """The commands recorded after a count.

    Attributes:
        count: The recorder's count now (the next ``since``).
        commands: The msgpack-packed meshcat commands stamped after the requested count,
            in the order they were first recorded.
    """

    count: int
    commands: tuple[bytes, ...]


class SceneRecorder:
    """A meshcat window that records the scene instead of sending it to a server.

    Attributes:
        web_url: What ``meshcat.Visualizer.url()`` returns (set by the server that
            serves the scene; empty until then).
    """

    def __init__(self) -> None:
        self.web_url = ""
        self._lock = threading.Lock()
        self._count = 0
        self._commands: dict[tuple[str, str, str], tuple[int, bytes]] = {}

    @property
    def count(self) -> int:
        """How many commands have been recorded so far."""
        return self._count

    def send(self, command: object) -> None:
        """Record one meshcat command (an object with ``lower()``, as meshcat sends)."""
        data = command.lower()  # type: ignore[attr-defined]
        kind, path = str(data.get("type", "")), str(data.get("path", ""))
        packed = umsgpack.packb(data)
        with self._lock:
            self._count += 1
            if kind == "delete":  # the node and everything under it go
                prefix = path.rstrip("/") + "/"
                for key in [k for k in self._commands if k[1] == path or k[1].startswith(prefix)]:
                    del self._commands[key]
            elif kind == "set_object":  # a new object drops the old one's properties
                for key in [k for k in self._commands if k[0] == "set_property" and k[1] == path]:
                    del self._commands[key]
            key = (kind, path, str(data.get("property", "")))
            self._commands.pop(key, None)  # to the end: the order of the last sends
            self._commands[key] = (self._count, packed)

    def since(self, count: int = 0) -> SceneUpdate:
        """The commands recorded after ``count`` (``0``: the whole scene).

        A ``delete`` is kept (after it the commands under its path are dropped), so
        replaying from any count gives the scene as it is.
        """
        with self._lock:
            return SceneUpdate(
                self._count, tuple(p for stamp, p in self._commands.values() if stamp > count)
            )

    def close(self) -> None:
        """Nothing to close (meshcat's window API)."""
