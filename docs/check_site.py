"""Open the built site in headless Chromium and check it as a reader would.

Usage (after the build)::

    python docs/check_site.py [BUILD_DIR] [--page PATH ...] [--shots DIR] [--json]

``BUILD_DIR`` defaults to ``docs/_build/html``; the pages default to the home page and the
first course page. The site is served on 127.0.0.1 (a file:// page behaves differently), each
page is loaded in Debian's ``chromium`` (``apt-get install chromium``), driven over the
DevTools protocol on a pipe (no extra Python package), and the check fails on

* a console error, an uncaught exception or a resource that failed to load;
* an ``<img>`` that did not load (every image is forced to load, lazy or not).

A full-page screenshot of every page is saved in ``--shots`` (default: ``screenshots/``
beside the build directory). Exit code 0: all pages clean; 1: problems (listed); 2: no
Chromium or no build.
"""

from __future__ import annotations

import argparse
import base64
import contextlib
import functools
import http.server
import json
import os
import shutil
import sys
import tempfile
import threading
import time
from collections.abc import Iterator
from dataclasses import dataclass, field
from pathlib import Path

__all__ = ["PageReport", "find_chromium", "check_pages", "default_pages", "main"]

FLAGS = (
    "--headless",
    "--no-sandbox",
    "--disable-gpu",
    "--disable-quic",
    "--no-first-run",
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
    "--hide-scrollbars",
    "--remote-debugging-pipe",
)
WIDTH, HEIGHT = 1280, 900  # viewport [CSS px]
MAX_SHOT_HEIGHT = 12_000  # a screenshot taller than this is cut [CSS px]
TIMEOUT_S = 90.0  # per page load

# Loads every <img> eagerly, waits for each, and returns the sources of those that failed.
_IMAGES_JS = """
(async () => {
  const imgs = Array.from(document.images);
  imgs.forEach(img => { img.loading = "eager"; });
  await Promise.all(imgs.map(img => img.complete ? null : new Promise(done => {
    img.addEventListener("load", done, {once: true});
    img.addEventListener("error", done, {once: true});
  })));
  if (window.MathJax && MathJax.startup && MathJax.startup.promise) {
    await MathJax.startup.promise;
  }
  return JSON.stringify({
    total: imgs.length,
    broken: imgs.filter(img => !img.complete || img.naturalWidth === 0)
                .map(img => img.currentSrc || img.src),
  });
})()
"""


@dataclass
class PageReport:
    """What a reader would have met on one page."""

    path: str
    images: int = 0
    broken_images: list[str] = field(default_factory=list)
    errors: list[str] = field(default_factory=list)
    screenshot: str | None = None

    @property
    def ok(self) -> bool:
        """No broken image and no console error on the page."""
        return not self.broken_images and not self.errors

    def to_dict(self) -> dict[str, object]:
        """Return the page's findings as JSON-ready values."""
        return {
            "path": self.path,
            "ok": self.ok,
            "images": self.images,
            "broken_images": self.broken_images,
            "errors": self.errors,
            "screenshot": self.screenshot,
        }


def find_chromium() -> str | None:
    """Path of a Chromium executable, or None."""
    for name in ("chromium", "chromium-browser", "google-chrome", "chrome"):
        path = shutil.which(name)
        if path:
            return path
    return None


def default_pages(build: Path) -> list[str]:
    """List the home page and the first course page after the index."""
    pages = ["index.html"]
    course = sorted(p.name for p in (build / "course").glob("[0-9][0-9]-*.html"))
    course = [p for p in course if not p.startswith("00-")] or course
    if course:
        pages.append(f"course/{course[0]}")
    return pages


@contextlib.contextmanager
def _serve(root: Path) -> Iterator[str]:
    class Quiet(http.server.SimpleHTTPRequestHandler):
        def log_message(self, format: str, *args: object) -> None:
            pass

    handler = functools.partial(Quiet, directory=str(root))
    server = http.server.ThreadingHTTPServer(("127.0.0.1", 0), handler)
    thread = threading.Thread(target=server.serve_forever, daemon=True)
    thread.start()
    try:
        yield f"http://127.0.0.1:{server.server_address[1]}/"
    finally:
        server.shutdown()
        server.server_close()


class _Browser:
    """Chromium over ``--remote-debugging-pipe``: JSON messages, NUL-terminated, fds 3/4."""

    def __init__(self, executable: str, profile: str) -> None:
        cmd_r, self._cmd_w = os.pipe()
        self._resp_r, resp_w = os.pipe()
        argv = [executable, *FLAGS, f"--user-data-dir={profile}", "about:blank"]
        devnull = os.open(os.devnull, os.O_RDWR)
        actions = [
            (os.POSIX_SPAWN_DUP2, devnull, 0),
            (os.POSIX_SPAWN_DUP2, devnull, 1),
            (os.POSIX_SPAWN_DUP2, devnull, 2),
            (os.POSIX_SPAWN_DUP2, cmd_r, 3),
            (os.POSIX_SPAWN_DUP2, resp_w, 4),
        ]
        self.pid = os.posix_spawn(executable, argv, os.environ, file_actions=actions)
        for fd in (cmd_r, resp_w, devnull):
            os.close(fd)
        self._buffer = b""
        self._next_id = 0
        self.events: list[dict] = []

    def _read_message(self, deadline: float) -> dict:
        while b"\0" not in self._buffer:
            if time.monotonic() > deadline:
                raise TimeoutError("Chromium did not answer in time")
            chunk = os.read(self._resp_r, 1 << 16)
            if not chunk:
                raise RuntimeError("Chromium closed its DevTools pipe (did it start?)")
            self._buffer += chunk
        raw, _, self._buffer = self._buffer.partition(b"\0")
        return json.loads(raw)

    def call(self, method: str, params: dict | None = None, session: str | None = None) -> dict:
        """Send one command and return its result (events meanwhile go to ``events``)."""
        self._next_id += 1
        msg: dict[str, object] = {"id": self._next_id, "method": method, "params": params or {}}
        if session:
            msg["sessionId"] = session
        os.write(self._cmd_w, json.dumps(msg).encode() + b"\0")
        deadline = time.monotonic() + TIMEOUT_S
        while True:
            reply = self._read_message(deadline)
            if reply.get("id") == self._next_id:
                if "error" in reply:
                    raise RuntimeError(f"{method}: {reply['error'].get('message')}")
                return reply.get("result", {})
            self.events.append(reply)

    def wait_for(self, method: str, session: str) -> None:
        """Wait for an event (it may already have arrived)."""
        deadline = time.monotonic() + TIMEOUT_S
        seen = lambda e: e.get("method") == method and e.get("sessionId") == session  # noqa: E731
        while not any(seen(e) for e in self.events):
            self.events.append(self._read_message(deadline))

    def close(self) -> None:
        with contextlib.suppress(Exception):
            self.call("Browser.close")
        os.close(self._cmd_w)
        os.close(self._resp_r)
        deadline = time.monotonic() + 10.0
        while time.monotonic() < deadline:
            if os.waitpid(self.pid, os.WNOHANG)[0]:
                return
            time.sleep(0.1)
        os.kill(self.pid, 9)
        os.waitpid(self.pid, 0)


def _problems(events: list[dict], session: str) -> list[str]:
    out = []
    for e in events:
        if e.get("sessionId") != session:
            continue
        method, p = e.get("method"), e.get("params", {})
        if method == "Runtime.exceptionThrown":
            d = p.get("exceptionDetails", {})
            desc = d.get("exception", {}).get("description") or d.get("text", "")
            out.append(f"uncaught exception: {desc.splitlines()[0] if desc else '?'}")
        elif method == "Runtime.consoleAPICalled" and p.get("type") in ("error", "assert"):
            text = " ".join(str(a.get("value", a.get("description", ""))) for a in p["args"])
            out.append(f"console.{p['type']}: {text}")
        elif method == "Log.entryAdded" and p.get("entry", {}).get("level") == "error":
            entry = p["entry"]
            out.append(f"{entry.get('source', 'log')}: {entry.get('text')} {entry.get('url', '')}")
        elif method == "Network.loadingFailed" and not p.get("canceled"):
            out.append(f"failed to load ({p.get('errorText')}): request {p.get('requestId')}")
    return out


def _check_page(browser: _Browser, url: str, path: str, shots: Path) -> PageReport:
    report = PageReport(path)
    target = browser.call("Target.createTarget", {"url": "about:blank"})["targetId"]
    session = browser.call("Target.attachToTarget", {"targetId": target, "flatten": True})[
        "sessionId"
    ]
    for domain in ("Page", "Runtime", "Log", "Network"):
        browser.call(f"{domain}.enable", session=session)
    browser.call(
        "Emulation.setDeviceMetricsOverride",
        {"width": WIDTH, "height": HEIGHT, "deviceScaleFactor": 1, "mobile": False},
        session=session,
    )
    browser.call("Page.navigate", {"url": url + path}, session=session)
    browser.wait_for("Page.loadEventFired", session)
    result = browser.call(
        "Runtime.evaluate",
        {"expression": _IMAGES_JS, "awaitPromise": True, "returnByValue": True},
        session=session,
    )
    if "exceptionDetails" in result:
        report.errors.append(f"image check failed: {result['exceptionDetails'].get('text')}")
    else:
        images = json.loads(result["result"]["value"])
        report.images, report.broken_images = images["total"], images["broken"]
    size = browser.call("Page.getLayoutMetrics", session=session)["cssContentSize"]
    clip = {
        "x": 0,
        "y": 0,
        "width": WIDTH,
        "height": min(size["height"], MAX_SHOT_HEIGHT),
        "scale": 1,
    }
    shot = browser.call(
        "Page.captureScreenshot",
        {"format": "png", "captureBeyondViewport": True, "clip": clip},
        session=session,
    )
    shots.mkdir(parents=True, exist_ok=True)
    file = shots / (path.replace("/", "_").removesuffix(".html") + ".png")
    file.write_bytes(base64.b64decode(shot["data"]))
    report.screenshot = str(file)
    report.errors += _problems(browser.events, session)
    browser.call("Target.closeTarget", {"targetId": target})
    return report


def check_pages(build: Path, pages: list[str], shots: Path, chromium: str) -> list[PageReport]:
    """Serve ``build``, load each page in Chromium and report what a reader would meet."""
    missing = [p for p in pages if not (build / p).is_file()]
    if missing:
        raise FileNotFoundError(f"not in the build {build}: {', '.join(missing)}")
    with tempfile.TemporaryDirectory(prefix="fdlab-chromium-") as profile, _serve(build) as url:
        browser = _Browser(chromium, profile)
        try:
            return [_check_page(browser, url, p, shots) for p in pages]
        finally:
            browser.close()


def main(argv: list[str] | None = None) -> int:
    """Check the built pages and print a report; exit code 0 (all ok), 1 (not) or 2 (usage)."""
    here = Path(__file__).resolve().parent
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("build", nargs="?", default=str(here / "_build" / "html"))
    parser.add_argument("--page", action="append", help="page to check (relative to BUILD)")
    parser.add_argument("--shots", help="folder for the screenshots")
    parser.add_argument("--json", action="store_true", help="print the reports as JSON")
    args = parser.parse_args(argv)
    build = Path(args.build).resolve()
    chromium = find_chromium()
    if chromium is None:
        print("check_site: no Chromium found (Debian: apt-get install chromium)", file=sys.stderr)
        return 2
    if not (build / "index.html").is_file():
        print(f"check_site: no built site in {build}", file=sys.stderr)
        return 2
    shots = Path(args.shots) if args.shots else build.parent / "screenshots"
    reports = check_pages(build, args.page or default_pages(build), shots, chromium)
    if args.json:
        print(json.dumps([r.to_dict() for r in reports], indent=2))
    else:
        for r in reports:
            verdict = "ok  " if r.ok else "FAIL"
            print(f"{verdict} {r.path}: {r.images} images, screenshot {r.screenshot}")
            for problem in r.broken_images:
                print(f"     image did not load: {problem}")
            for problem in r.errors:
                print(f"     {problem}")
    return 0 if all(r.ok for r in reports) else 1


if __name__ == "__main__":
    sys.exit(main())
