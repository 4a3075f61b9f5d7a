"""The view's web server (aiohttp): the page and its bundle from static/, and one
WebSocket (/ws) per page over which the source's messages go out and the page's
requests come in. Bound to 127.0.0.1 unless told otherwise.

    server = ViewServer(BoardSource("sim"))
    server.start()            # in a thread; server.url is the page
    ...
    server.stop()
"""

from __future__ import annotations

import asyncio
import contextlib
import json
import threading
from importlib import resources
from pathlib import Path

from aiohttp import WSMsgType, web

from .messages import Message, board, parse_request
from .sources import Source

#: Messages kept for a page that connects later (the last of each of these types).
KEPT = ("hello", "calibration", "field", "upload", "end")
#: Messages queued per page before the oldest are dropped (a slow page skips, the
#: source never waits for it).
QUEUE = 2000


class BundleMissingError(FileNotFoundError):
    """The page's bundle was not built."""


def static_dir() -> Path:
    """The folder of the page and its bundle (index.html, view.js, style.css)."""
    folder = Path(str(resources.files("laban.view") / "static"))
    if not (folder / "view.js").is_file() or not (folder / "index.html").is_file():
        raise BundleMissingError(
            f"the page's bundle is missing in {folder}: build it with `make setup` "
            "(npm ci and the bundle in web/, then pip install .)"
        )
    return folder


class Hub:
    """Hands each message to every connected page (one queue each)."""

    def __init__(self, loop: asyncio.AbstractEventLoop) -> None:
        self.loop = loop
        self.pages: set[asyncio.Queue[str]] = set()
        self.kept: dict[str, str] = {}

    def emit(self, message: Message) -> None:
        """From any thread."""
        text = json.dumps(message, separators=(",", ":"), allow_nan=False)
        self.loop.call_soon_threadsafe(self._put, str(message["type"]), text)

    def _put(self, kind: str, text: str) -> None:
        if kind in KEPT:
            self.kept[kind] = text
        for page in self.pages:
            if page.full():
                with contextlib.suppress(asyncio.QueueEmpty):
                    page.get_nowait()
            page.put_nowait(text)

    def join(self) -> asyncio.Queue[str]:
        page: asyncio.Queue[str] = asyncio.Queue(QUEUE)
        for kind in KEPT:
            if kind in self.kept:
                page.put_nowait(self.kept[kind])
        self.pages.add(page)
        return page


class ViewServer:
    """The server and the source, each in its own thread.

    Args:
        source: what to show.
        host: the address to listen on (127.0.0.1: this machine only).
        port: the HTTP port (0: any free one; `port` holds it once started).
    """

    def __init__(self, source: Source, host: str = "127.0.0.1", port: int = 8765) -> None:
        self.source = source
        self.host = host
        self.port = port
        self.static = static_dir()
        self._loop = asyncio.new_event_loop()
        self.hub = Hub(self._loop)
        self._ready = threading.Event()
        self._thread: threading.Thread | None = None
        self._source_thread: threading.Thread | None = None
        self._runner: web.AppRunner | None = None
        self.error: BaseException | None = None

    @property
    def url(self) -> str:
        host = f"[{self.host}]" if ":" in self.host else self.host
        return f"http://{host}:{self.port}/"

    def app(self) -> web.Application:
        app = web.Application()
        app.router.add_get("/", self._index)
        app.router.add_get("/ws", self._socket)
        app.router.add_static("/static/", self.static, show_index=False)
        return app

    async def _index(self, request: web.Request) -> web.StreamResponse:
        return web.FileResponse(self.static / "index.html", headers={"Cache-Control": "no-cache"})

    async def _socket(self, request: web.Request) -> web.StreamResponse:
        socket = web.WebSocketResponse(heartbeat=20.0)
        await socket.prepare(request)
        page = self.hub.join()
        sender = asyncio.ensure_future(self._send(socket, page))
        try:
            async for message in socket:
                if message.type != WSMsgType.TEXT:
                    continue
                try:
                    self.source.requests.put(parse_request(json.loads(message.data)))
                except ValueError as error:  # json.JSONDecodeError is one
                    await socket.send_str(json.dumps(board("err", f"request refused: {error}")))
        finally:
            sender.cancel()
            self.hub.pages.discard(page)
        return socket

    async def _send(self, socket: web.WebSocketResponse, page: asyncio.Queue[str]) -> None:
        with contextlib.suppress(ConnectionError, RuntimeError):
            while not socket.closed:
                await socket.send_str(await page.get())

    async def _serve(self) -> None:
        self._runner = web.AppRunner(self.app(), access_log=None)
        await self._runner.setup()
        site = web.TCPSite(self._runner, self.host, self.port)
        await site.start()
        self.port = int(self._runner.addresses[0][1])  # the one chosen for port 0

    def _main(self) -> None:
        asyncio.set_event_loop(self._loop)
        try:
            self._loop.run_until_complete(self._serve())
        except BaseException as error:  # the caller sees it in start()
            self.error = error
            if self._runner is not None:
                self._loop.run_until_complete(self._runner.cleanup())
            self._loop.close()
            self._ready.set()
            return
        self._ready.set()
        self._loop.run_forever()
        assert self._runner is not None
        self._loop.run_until_complete(self._runner.cleanup())
        self._loop.close()

    def start(self) -> ViewServer:
        """Listens and starts the source; raises OSError when the port is taken."""
        self._thread = threading.Thread(target=self._main, name="laban-view-server", daemon=True)
        self._thread.start()
        self._ready.wait()
        if self.error is not None:
            raise self.error
        self._source_thread = threading.Thread(
            target=self.source.run, args=(self.hub.emit,), name="laban-view-source", daemon=True
        )
        self._source_thread.start()
        return self

    def wait(self, timeout: float | None = None) -> bool:
        """Waits for the source to end; True when it has."""
        assert self._source_thread is not None
        self._source_thread.join(timeout)
        return not self._source_thread.is_alive()

    def stop(self) -> None:
        self.source.stop()
        if self._source_thread is not None:
            self._source_thread.join(timeout=15.0)
        if self._thread is not None and self._loop.is_running():
            self._loop.call_soon_threadsafe(self._loop.stop)
            self._thread.join(timeout=10.0)
        elif self._thread is None and not self._loop.is_closed():
            self._loop.close()  # never started

    def __enter__(self) -> ViewServer:
        return self.start()

    def __exit__(self, *exc: object) -> None:
        self.stop()
