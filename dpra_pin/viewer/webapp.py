"""The HTTP server of ``dpra view --interactive``: the page and its JSON API, on 127.0.0.1.

One standard-library :class:`http.server.ThreadingHTTPServer` bound to the loopback
interface (``port=0``: a port the system chooses) serves, for an
:class:`~dpra_pin.viewer.interactive.InteractiveSession`:

* ``GET /``: the page (a meshcat scene and the panel, ``static/interactive.*``), with
  ``/interactive.js``, ``/interactive.css`` and ``/meshcat.js`` (meshcat's own viewer);
* ``GET /state``: the :class:`~dpra_pin.viewer.interactive.ViewerState` as JSON;
* ``GET /config``: the actuator names, strokes and the paper's load case;
* ``GET /scene?since=N``: the meshcat commands recorded after count ``N``, base64;
* ``POST /actuators`` ``{"actuators": [6]}`` and ``POST /pose``
  ``{"position": [3], "rpy": [3]}``: move, and answer the new state.

A refused request is answered with a 4xx status and ``{"error": message, "type": name}``
and changes nothing: 400 a body that is not JSON or not the expected object (keys,
shapes, finite numbers: the library's checks), 404/405 an unknown path or method, 411 no
``Content-Length``, 413 a body over :data:`MAX_BODY` bytes, 415 not
``application/json``, 421 a ``Host`` other than this server's (DNS rebinding), 422 what
the kinematics refuses (a stroke, an unreachable pose, no assembly). The page polls
``/state``, so every open tab follows the robot. docs/viewer.md documents the API.
"""

from __future__ import annotations

import base64
import contextlib
import errno
import json
import threading
import time
from http import HTTPStatus
from http.server import BaseHTTPRequestHandler, ThreadingHTTPServer
from importlib import resources
from typing import TYPE_CHECKING
from urllib.parse import parse_qs, urlsplit

from ..errors import DpraError, InputError, ViewerError
from ..validation import check_int

if TYPE_CHECKING:
    from .interactive import InteractiveSession

__all__ = ["LOOPBACK", "MAX_BODY", "MAX_PORT", "InteractiveServer"]

#: The only address the server listens on.
LOOPBACK = "127.0.0.1"
#: Largest request body accepted, bytes (a move is about 150).
MAX_BODY = 16_384
MAX_PORT = 65_535
#: The files of the page: URL path -> (package, file name, content type).
_FILES = {
    "/": ("dpra_pin.viewer", "static/interactive.html", "text/html; charset=utf-8"),
    "/interactive.js": ("dpra_pin.viewer", "static/interactive.js", "text/javascript"),
    "/interactive.css": ("dpra_pin.viewer", "static/interactive.css", "text/css"),
    "/meshcat.js": ("meshcat", "viewer/dist/main.min.js", "text/javascript"),
}
#: Errors of the request (not of the robot), by the status they get.
_CLIENT = (InputError,)


class _RefusedError(Exception):
    def __init__(self, status: HTTPStatus, message: str) -> None:
        super().__init__(message)
        self.status = status


def _read_file(package: str, name: str) -> bytes:
    return resources.files(package).joinpath(name).read_bytes()


class _Handler(BaseHTTPRequestHandler):
    server: _Server
    protocol_version = "HTTP/1.1"  # keep-alive: the page's moves reuse one connection
    server_version = "dpra-view"

    def log_message(self, format: str, *args: object) -> None:
        """Quiet: the command prints its URL and nothing per request."""

    # -- responses ------------------------------------------------------------------------

    def _send(self, status: int, body: bytes, content_type: str, headers=()) -> None:
        self.send_response(status)
        self.send_header("Content-Type", content_type)
        self.send_header("Content-Length", str(len(body)))
        self.send_header("Cache-Control", "no-store")
        self.send_header("X-Content-Type-Options", "nosniff")
        for key, value in headers:
            self.send_header(key, value)
        self.end_headers()
        if self.command != "HEAD":
            self.wfile.write(body)

    def _json(self, status: int, payload: object, headers=()) -> None:
        body = json.dumps(payload, allow_nan=False, separators=(",", ":")).encode()
        self._send(status, body, "application/json", headers)

    def _error(self, status: int, message: str, kind: str) -> None:
        self._json(status, {"error": message, "type": kind})

    # -- requests -------------------------------------------------------------------------

    def _check_host(self) -> None:
        host = self.headers.get("Host", "")
        if host not in self.server.hosts:
            raise _RefusedError(HTTPStatus.MISDIRECTED_REQUEST, f"unexpected Host header {host!r}")

    def do_GET(self) -> None:
        self._dispatch(self._get)

    def do_HEAD(self) -> None:
        self._dispatch(self._get)

    def do_POST(self) -> None:
        self._dispatch(self._post)

    def _dispatch(self, method) -> None:
        try:
            self._check_host()
            method(urlsplit(self.path))
        except _RefusedError as exc:
            self.close_connection = True
            self._error(exc.status, str(exc), "HTTPError")
        except _CLIENT as exc:
            self._error(HTTPStatus.BAD_REQUEST, " ".join(str(exc).split()), type(exc).__name__)
        except DpraError as exc:  # the kinematics refuses: a stroke, a pose out of reach
            status = HTTPStatus.UNPROCESSABLE_ENTITY
            self._error(status, " ".join(str(exc).split()), type(exc).__name__)
        except ConnectionError:
            self.close_connection = True
        except Exception as exc:  # a bug: answer it, keep serving
            self.close_connection = True
            self._error(HTTPStatus.INTERNAL_SERVER_ERROR, f"internal error: {exc}", "Error")

    def _get(self, url) -> None:
        session = self.server.session
        if url.path in _FILES:
            package, name, content_type = _FILES[url.path]
            self._send(HTTPStatus.OK, self.server.file(package, name), content_type)
        elif url.path == "/state":
            self._json(HTTPStatus.OK, session.state.as_json())
        elif url.path == "/config":
            self._json(HTTPStatus.OK, session.config())
        elif url.path == "/scene":
            since = parse_qs(url.query).get("since", ["0"])[-1]
            try:
                count = int(since)
            except ValueError:
                raise InputError("since", since, "must be an integer count") from None
            update = session.scene_since(check_int(count, "since", 0))
            commands = [base64.b64encode(c).decode("ascii") for c in update.commands]
            self._json(HTTPStatus.OK, {"count": update.count, "commands": commands})
        elif url.path in ("/actuators", "/pose"):
            raise _RefusedError(HTTPStatus.METHOD_NOT_ALLOWED, f"{url.path} takes POST")
        else:
            raise _RefusedError(HTTPStatus.NOT_FOUND, f"no such path {url.path!r}")

    def _post(self, url) -> None:
        if url.path not in ("/actuators", "/pose"):
            if url.path in _FILES or url.path in ("/state", "/config", "/scene"):
                raise _RefusedError(HTTPStatus.METHOD_NOT_ALLOWED, f"{url.path} takes GET")
            raise _RefusedError(HTTPStatus.NOT_FOUND, f"no such path {url.path!r}")
        body = self._body()
        start_cpu, start = time.thread_time(), time.perf_counter()
        state = self.server.session.apply(url.path, body)
        cpu, wall = time.thread_time() - start_cpu, time.perf_counter() - start
        timing = f"move;dur={wall * 1e3:.3f};desc=wall, cpu;dur={cpu * 1e3:.3f};desc=cpu"
        self._json(HTTPStatus.OK, state.as_json(), [("Server-Timing", timing)])

    def _body(self) -> object:
        """The request's JSON body (parsed, not yet checked)."""
        kind = self.headers.get("Content-Type", "").split(";", 1)[0].strip().lower()
        if kind != "application/json":
            raise _RefusedError(
                HTTPStatus.UNSUPPORTED_MEDIA_TYPE, "the body must be application/json"
            )
        length = self.headers.get("Content-Length")
        if length is None:
            raise _RefusedError(HTTPStatus.LENGTH_REQUIRED, "a Content-Length is required")
        try:
            n = int(length)
        except ValueError:
            raise _RefusedError(HTTPStatus.BAD_REQUEST, f"bad Content-Length {length!r}") from None
        if n < 0:
            raise _RefusedError(HTTPStatus.BAD_REQUEST, f"bad Content-Length {length!r}")
        if n > MAX_BODY:
            raise _RefusedError(
                HTTPStatus.REQUEST_ENTITY_TOO_LARGE, f"the body is {n} bytes, over {MAX_BODY}"
            )
        raw = self.rfile.read(n)
        try:
            return json.loads(raw.decode("utf-8"))
        except (UnicodeDecodeError, ValueError) as exc:
            text = raw[:80].decode("utf-8", "replace")
            raise InputError("body", text, f"not JSON: {exc}") from None


class _Server(ThreadingHTTPServer):
    daemon_threads = True  # a hanging client does not keep the command alive
    allow_reuse_address = False  # never share the port with another server

    def __init__(self, port: int, session: InteractiveSession) -> None:
        self.session = session
        self._files: dict[tuple[str, str], bytes] = {}
        super().__init__((LOOPBACK, port), _Handler)
        bound = self.server_address[1]
        self.hosts = frozenset({f"{LOOPBACK}:{bound}", f"localhost:{bound}"})

    def handle_error(self, request, client_address) -> None:
        """Quiet: a client that went away is no error of the server's."""

    def file(self, package: str, name: str) -> bytes:
        key = (package, name)
        if key not in self._files:
            self._files[key] = _read_file(package, name)
        return self._files[key]


class InteractiveServer:
    """The interactive viewer's HTTP server, listening on 127.0.0.1 only.

    Use :meth:`serve_forever` (the CLI: until Ctrl-C) or :meth:`start` (a background
    thread), then :meth:`close`; or ``with InteractiveServer(session) as server:``,
    which starts it.

    Args:
        session: The robot it serves.
        port: The TCP port, 0 to 65535 (0: a free port the system chooses).

    Raises:
        InputError: A bad port.
        ViewerError: The port cannot be bound (in use, not allowed).
    """

    def __init__(self, session: InteractiveSession, port: int = 0) -> None:
        from .interactive import InteractiveSession

        if not isinstance(session, InteractiveSession):
            raise InputError("session", session, "must be an InteractiveSession")
        port = check_int(port, "port", 0, MAX_PORT)
        try:
            self._server = _Server(port, session)
        except OSError as exc:
            reason = "in use" if exc.errno == errno.EADDRINUSE else (exc.strerror or str(exc))
            message = f"cannot listen on port {port}: {reason}"
            raise ViewerError("interactive viewer", message) from None
        self.session = session
        self.port: int = self._server.server_address[1]
        #: The page, ``http://127.0.0.1:PORT/``.
        self.url = f"http://{LOOPBACK}:{self.port}/"
        session.recorder.web_url = self.url
        self._thread: threading.Thread | None = None

    @property
    def address(self) -> tuple[str, int]:
        """The address listened on, ``("127.0.0.1", port)``."""
        host, port = self._server.server_address[:2]
        return str(host), int(port)

    def serve_forever(self) -> None:
        """Serve in this thread until :meth:`close` (from another thread) or Ctrl-C."""
        self._server.serve_forever(poll_interval=0.2)

    def start(self) -> InteractiveServer:
        """Serve in a background (daemon) thread."""
        if self._thread is None:
            self._thread = threading.Thread(
                target=self.serve_forever, name="dpra-view-interactive", daemon=True
            )
            self._thread.start()
        return self

    def close(self) -> None:
        """Stop serving and release the port (idempotent)."""
        if self._thread is not None:
            self._server.shutdown()
            self._thread.join()
            self._thread = None
        with contextlib.suppress(OSError):
            self._server.server_close()

    def __enter__(self) -> InteractiveServer:
        return self.start()

    def __exit__(self, *exc: object) -> None:
        self.close()

    def __repr__(self) -> str:
        return f"InteractiveServer(url={self.url!r})"
