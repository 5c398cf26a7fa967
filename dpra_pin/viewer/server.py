"""A meshcat server of its own, bound to the loopback interface on free ports.

meshcat's own launcher binds its web server to every interface and probes the fixed ports
6000/7000; :func:`start_server` runs meshcat's ZMQ/WebSocket bridge in a subprocess bound
to ``127.0.0.1`` on ports the system chooses, which exits by itself when this process
dies (its stdin closes).
"""

from __future__ import annotations

import contextlib
import io
import os
import select
import subprocess
import sys
import tempfile
import time
from dataclasses import dataclass
from pathlib import Path

import meshcat

from ..errors import ViewerError

__all__ = ["MeshcatServer", "connect", "serve", "start_server", "stop_process"]


@dataclass(frozen=True, eq=False)
class MeshcatServer:
    """A meshcat server subprocess started by :func:`start_server`.

    Attributes:
        process: The server process.
        zmq_url: Where meshcat clients send commands (``tcp://127.0.0.1:<port>``).
        web_url: The viewer page (``http://127.0.0.1:<port>/static/``).
    """

    process: subprocess.Popen
    zmq_url: str
    web_url: str

    def stop(self, timeout: float = 5.0) -> None:
        """Shut the server down (idempotent)."""
        stop_process(self.process, timeout)


def stop_process(proc: subprocess.Popen, timeout: float = 5.0) -> None:
    if proc.poll() is None:
        with contextlib.suppress(OSError):
            proc.stdin.close()  # the server exits when its stdin closes
        proc.terminate()
        try:
            proc.wait(timeout)
        except subprocess.TimeoutExpired:
            proc.kill()
            proc.wait(timeout)
    for stream in (proc.stdin, proc.stdout, proc.stderr):
        if stream is not None:
            with contextlib.suppress(OSError):
                stream.close()


def start_server(timeout: float = 30.0) -> MeshcatServer:
    """Start a meshcat server listening on 127.0.0.1 only, on ports the OS chooses.

    meshcat's own launcher binds the web server to every interface and probes fixed
    ports from 6000/7000; this one binds the loopback interface on free ports, and the
    server exits by itself when this process dies (its stdin closes).

    Raises:
        ViewerError: The server did not start within ``timeout`` seconds.
    """
    package_root = str(Path(__file__).resolve().parent.parent)
    env = dict(os.environ)
    env["PYTHONPATH"] = os.pathsep.join(filter(None, [package_root, env.get("PYTHONPATH")]))
    with tempfile.TemporaryFile() as errors:
        proc = subprocess.Popen(
            [sys.executable, "-u", "-c", "from dpra_pin.viewer.server import serve; serve()"],
            stdin=subprocess.PIPE,
            stdout=subprocess.PIPE,
            stderr=errors,
            env=env,
            start_new_session=True,
        )
        urls = _read_urls(proc, timeout)
        if len(urls) < 2:
            stop_process(proc)
            errors.seek(0)
            tail = errors.read().decode("utf-8", "replace").strip().splitlines()[-3:]
            detail = "; ".join(tail) or f"no URL within {timeout:g} s"
            raise ViewerError("meshcat server", f"did not start ({detail})")
    return MeshcatServer(process=proc, zmq_url=urls["zmq_url"], web_url=urls["web_url"])


def _read_urls(proc: subprocess.Popen, timeout: float) -> dict[str, str]:
    urls: dict[str, str] = {}
    deadline = time.monotonic() + timeout
    while len(urls) < 2:
        left = deadline - time.monotonic()
        if left <= 0 or proc.poll() is not None:
            break
        ready, _, _ = select.select([proc.stdout], [], [], left)
        if not ready:
            continue
        line = proc.stdout.readline().decode("utf-8", "replace").strip()
        key, _, value = line.partition("=")
        if key in ("zmq_url", "web_url"):
            urls[key] = value
        elif not line and proc.poll() is not None:
            break
    return urls


def serve() -> None:  # pragma: no cover - runs in the server subprocess
    """Entry point of the server subprocess started by :func:`start_server`."""
    import threading

    import tornado.httpserver
    import tornado.netutil
    import tornado.web
    import zmq
    from meshcat.servers import zmqserver as zs

    class _LoopbackApp(tornado.web.Application):
        bound_port = 0

        def listen(self, port: int, address: str = "", **kwargs: object):  # type: ignore[override]
            sockets = tornado.netutil.bind_sockets(port, address="127.0.0.1")
            server = tornado.httpserver.HTTPServer(self, **kwargs)
            server.add_sockets(sockets)
            self.bound_port = sockets[0].getsockname()[1]
            return server

    class _LoopbackBridge(zs.ZMQWebSocketBridge):
        def make_app(self):
            return _LoopbackApp(
                [
                    (
                        r"/static/(.*)",
                        zs.StaticFileHandlerNoCache,
                        {"path": zs.VIEWER_ROOT, "default_filename": zs.VIEWER_HTML},
                    ),
                    (r"/", zs.WebSocketHandler, {"bridge": self}),
                ]
            )

        def setup_zmq(self, url):
            sock, stream, _ = super().setup_zmq(url)
            return sock, stream, sock.getsockopt_string(zmq.LAST_ENDPOINT)

    bridge = _LoopbackBridge(zmq_url="tcp://127.0.0.1:*", host="127.0.0.1", port=0)
    bridge.fileserver_port = bridge.app.bound_port
    bridge.web_url = f"http://127.0.0.1:{bridge.fileserver_port}/static/"
    out = sys.stdout
    out.write(f"zmq_url={bridge.zmq_url}\nweb_url={bridge.web_url}\n")
    out.flush()
    devnull = os.open(os.devnull, os.O_WRONLY)
    os.dup2(devnull, 1)

    def _exit_on_eof() -> None:
        sys.stdin.buffer.read()
        os._exit(0)

    threading.Thread(target=_exit_on_eof, daemon=True).start()
    with contextlib.suppress(KeyboardInterrupt):
        bridge.run()


def connect(zmq_url: str) -> meshcat.Visualizer:
    with contextlib.redirect_stdout(io.StringIO()):  # meshcat prints the URL
        return meshcat.Visualizer(zmq_url=zmq_url)
