"""Screenshot a live page in headless Chromium after opening Meshcat's control panel.

How docs/operator_panel.png was made (Debian's `chromium`; the Chrome DevTools protocol over a
minimal stdlib websocket, so nothing else is installed):

    python run_scenario.py --robot proactive --human operator --meshcat --tasks 1 &   # prints its URL
    python tools/screenshot_page.py http://localhost:7000 docs/operator_panel.png

    python run_scenario.py --robot proactive --tasks 3 --meshcat --wait-s 0 --realtime-rate 2 &
    sleep 30; python tools/screenshot_page.py http://localhost:7000 docs/cell.png --closed   # the board, mid-task

The named folders of the control panel are opened too (e.g. ``Animations``). docs/live_replay.png
shows the replay controls of a run's recording (``--record``), opened by a script in the page:
the same Animations controls a live run publishes to its page when it ends.
"""

from __future__ import annotations

import base64
import json
import os
import socket
import struct
import subprocess
import sys
import tempfile
import time
import urllib.request
from urllib.parse import urlparse


class _WebSocket:
    """Just enough of RFC 6455 for the DevTools protocol: text frames, client-masked."""

    def __init__(self, url: str):
        u = urlparse(url)
        self.sock = socket.create_connection((u.hostname, u.port), timeout=30)
        key = base64.b64encode(os.urandom(16)).decode()
        self.sock.sendall((f"GET {u.path} HTTP/1.1\r\nHost: {u.hostname}:{u.port}\r\nUpgrade: websocket\r\n"
                           f"Connection: Upgrade\r\nSec-WebSocket-Key: {key}\r\nSec-WebSocket-Version: 13\r\n\r\n")
                          .encode())
        response = b""
        while b"\r\n\r\n" not in response:
            response += self.sock.recv(4096)
        if b" 101 " not in response.split(b"\r\n")[0]:
            raise RuntimeError(f"websocket handshake failed: {response[:200]!r}")
        self.buffer = response.split(b"\r\n\r\n", 1)[1]

    def send(self, text: str) -> None:
        data, mask = text.encode(), os.urandom(4)
        n = len(data)
        head = bytes([0x81]) + (bytes([0x80 | n]) if n < 126 else bytes([0x80 | 126]) + struct.pack(">H", n)
                                 if n < 65536 else bytes([0x80 | 127]) + struct.pack(">Q", n))
        self.sock.sendall(head + mask + bytes(b ^ mask[i % 4] for i, b in enumerate(data)))

    def _read(self, n: int) -> bytes:
        while len(self.buffer) < n:
            self.buffer += self.sock.recv(65536)
        out, self.buffer = self.buffer[:n], self.buffer[n:]
        return out

    def recv(self) -> str:
        first, second = self._read(2)
        n = second & 0x7F
        if n == 126:
            n = struct.unpack(">H", self._read(2))[0]
        elif n == 127:
            n = struct.unpack(">Q", self._read(8))[0]
        payload = self._read(n)
        return payload.decode() if first & 0x0F == 1 else self.recv()


def screenshot(url: str, path: str, size=(1280, 800), port: int = 9333, open_folders=(), controls: bool = True,
               settle_s: float = 4.0, click: str | None = None) -> None:
    """Open ``url``, open the control panel (and the folders named) unless not ``controls``, save a
    PNG to ``path``."""
    browser = subprocess.Popen(["chromium", "--headless", "--no-sandbox", "--use-angle=swiftshader",
                                "--enable-unsafe-swiftshader", "--disable-background-networking", "--no-first-run",
                                f"--user-data-dir={tempfile.mkdtemp()}", f"--remote-debugging-port={port}",
                                f"--window-size={size[0]},{size[1]}", url],
                               stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    try:
        for _ in range(100):
            try:
                pages = json.loads(urllib.request.urlopen(f"http://127.0.0.1:{port}/json").read())
                page = next(p for p in pages if p.get("type") == "page")
                break
            except (OSError, StopIteration):
                time.sleep(0.2)
        ws = _WebSocket(page["webSocketDebuggerUrl"])
        calls = iter(range(1, 100))

        def call(method, **params):
            n = next(calls)
            ws.send(json.dumps({"id": n, "method": method, "params": params}))
            while True:
                reply = json.loads(ws.recv())
                if reply.get("id") == n:
                    return reply.get("result", {})
        time.sleep(settle_s)  # let the page connect and draw (longer on a busy machine)
        if controls:
            call("Runtime.evaluate", expression="document.querySelector('.dg.main .close-button').click()")
        for name in open_folders:  # dat.gui folder titles
            call("Runtime.evaluate", expression=f"[...document.querySelectorAll('.dg li.title')].filter(e => "
                                                f"e.textContent.trim() == {json.dumps(name)}).forEach(e => e.click())")
        if click:  # a control panel button, by its label (e.g. a camera button)
            call("Runtime.evaluate", expression=f"[...document.querySelectorAll('.dg li.function')].filter(e => "
                                                f"e.textContent.trim() == {json.dumps(click)}).forEach(e => "
                                                f"e.querySelector('.property-name').click())")
        time.sleep(2)
        shot = call("Page.captureScreenshot", format="png")
        with open(path, "wb") as f:
            f.write(base64.b64decode(shot["data"]))
    finally:
        browser.terminate()


if __name__ == "__main__":
    args = sys.argv[1:]
    closed = "--closed" in args  # the view alone, the control panel left shut (docs/cell.png)
    settle = next((float(a.split("=", 1)[1]) for a in args if a.startswith("--settle=")), 4.0)
    click = next((a.split("=", 1)[1] for a in args if a.startswith("--click=")), None)
    args = [a for a in args if a != "--closed" and not a.startswith(("--settle=", "--click="))]
    screenshot(args[0], args[1], open_folders=args[2:], controls=not closed, settle_s=settle, click=click)
