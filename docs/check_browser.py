"""Open pages of the built site in headless Chromium and fail on any failed request.

Usage (from the repository root, after ``sphinx-build``)::

    python docs/check_browser.py docs/_build/html [PAGE ...]

``PAGE`` is a path inside the site (default: ``index.html`` and a few pages that load
MathJax, the gallery's figures and a generated table). Chromium is driven through its
DevTools protocol over ``--remote-debugging-pipe`` (file descriptors 3 and 4, one JSON
message per NUL-terminated line), so nothing but the standard library and the system
Chromium is needed. A page fails when any request it makes fails
(``Network.loadingFailed``: a missing file, a refused or blocked host), answers an HTTP
status of 400 or more, or the page throws an uncaught JavaScript exception. Every
request to a host other than the page's own (a ``file://`` site has none) is routed to
a closed local port, so a page that needs the network fails here as it would offline.

Exit status: 0 all pages loaded, 1 a failed request or exception (each printed), 2 bad
arguments or no Chromium.
"""

from __future__ import annotations

import argparse
import json
import os
import shutil
import socket
import subprocess
import sys
import tempfile
import time
from pathlib import Path

#: Pages checked by default: the index, a theory page (MathJax), a gallery page (figures),
#: a generated reference (tables) and the API index.
DEFAULT_PAGES = ("index.html", "theory/hydrodynamics.html", "auto_examples/records/plot_01_regular_wave.html",
                 "generated/configuration-keys.html", "generated/api/index.html")
#: Seconds to wait after the load event for requests made late (MathJax's fonts, scripts).
SETTLE = 2.0
TIMEOUT = 60.0


class Pipe:
    """DevTools protocol client over Chromium's ``--remote-debugging-pipe``."""

    def __init__(self, chromium: str, profile: str):
        to_child_r, self._w = os.pipe()
        self._r, from_child_w = os.pipe()
        closed = socket.socket()
        closed.bind(("127.0.0.1", 0))  # bound, never listening: every proxied request is refused
        self._closed = closed
        cmd = [chromium, "--headless", "--no-sandbox", "--disable-gpu", "--no-first-run", "--disable-sync",
               "--disable-background-networking", "--disable-component-update", "--no-pings",
               "--disable-features=NetworkTimeServiceQuerying,OptimizationHints,Translate,MediaRouter",
               f"--user-data-dir={profile}", f"--proxy-server=127.0.0.1:{closed.getsockname()[1]}",
               "--remote-debugging-pipe", "about:blank"]

        def fds():
            os.dup2(to_child_r, 3)
            os.dup2(from_child_w, 4)

        self.proc = subprocess.Popen(cmd, stdin=subprocess.DEVNULL, stdout=subprocess.DEVNULL,
                                     stderr=subprocess.DEVNULL, preexec_fn=fds, pass_fds=(3, 4))  # kept: dup2 targets
        os.close(to_child_r)
        os.close(from_child_w)
        self._buf = b""
        self._id = 0
        self.events: list[dict] = []

    def send(self, method: str, params: dict | None = None, session: str | None = None) -> dict:
        """Send one command and return its result (events that arrive meanwhile are kept)."""
        self._id += 1
        msg = {"id": self._id, "method": method, "params": params or {}}
        if session:
            msg["sessionId"] = session
        os.write(self._w, json.dumps(msg).encode() + b"\0")
        while True:
            m = self._read(TIMEOUT)
            if m is None:
                raise TimeoutError(f"Chromium did not answer {method}")
            if m.get("id") == self._id:
                if "error" in m:
                    raise RuntimeError(f"{method}: {m['error']}")
                return m.get("result", {})
            self.events.append(m)

    def _read(self, timeout: float) -> dict | None:
        import select

        end = time.monotonic() + timeout
        while b"\0" not in self._buf:
            left = end - time.monotonic()
            if left <= 0 or not select.select([self._r], [], [], left)[0]:
                return None
            chunk = os.read(self._r, 1 << 16)
            if not chunk:
                return None
            self._buf += chunk
        line, self._buf = self._buf.split(b"\0", 1)
        return json.loads(line)

    def wait(self, seconds: float) -> None:
        """Collect events for ``seconds``."""
        end = time.monotonic() + seconds
        while (left := end - time.monotonic()) > 0:
            m = self._read(left)
            if m is not None:
                self.events.append(m)

    def wait_for(self, method: str, session: str, timeout: float) -> bool:
        end = time.monotonic() + timeout
        while True:
            if any(e.get("method") == method and e.get("sessionId") == session for e in self.events):
                return True
            left = end - time.monotonic()
            if left <= 0:
                return False
            m = self._read(left)
            if m is not None:
                self.events.append(m)

    def close(self) -> None:
        try:
            self.send("Browser.close")
        except (OSError, RuntimeError, TimeoutError):
            pass
        try:
            self.proc.wait(10)
        except subprocess.TimeoutExpired:
            self.proc.kill()
        self._closed.close()


def check_page(browser: Pipe, url: str) -> list[str]:
    """The failures of one page: failed requests, HTTP errors, uncaught exceptions."""
    target = browser.send("Target.createTarget", {"url": "about:blank"})["targetId"]
    session = browser.send("Target.attachToTarget", {"targetId": target, "flatten": True})["sessionId"]
    browser.events.clear()
    for domain in ("Network", "Page", "Runtime"):
        browser.send(f"{domain}.enable", session=session)
    browser.send("Page.navigate", {"url": url}, session=session)
    if not browser.wait_for("Page.loadEventFired", session, TIMEOUT):
        return [f"{url}: no load event within {TIMEOUT:.0f} s"]
    browser.wait(SETTLE)
    urls: dict[str, str] = {}
    problems = []
    n_requests = 0
    for e in browser.events:
        if e.get("sessionId") != session:
            continue
        p = e.get("params", {})
        if e["method"] == "Network.requestWillBeSent":
            urls[p["requestId"]] = p["request"]["url"]
            n_requests += 1
        elif e["method"] == "Network.loadingFailed" and not p.get("canceled"):
            problems.append(f"{url}: request failed ({p.get('errorText')}): {urls.get(p['requestId'], '?')}")
        elif e["method"] == "Network.responseReceived" and p["response"].get("status", 0) >= 400:
            problems.append(f"{url}: HTTP {p['response']['status']}: {p['response']['url']}")
        elif e["method"] == "Runtime.exceptionThrown":
            d = p.get("exceptionDetails", {})
            problems.append(f"{url}: JavaScript exception: {d.get('exception', {}).get('description') or d.get('text')}")
    browser.send("Target.closeTarget", {"targetId": target})
    if n_requests == 0:
        problems.append(f"{url}: the page made no request at all (not loaded?)")
    return problems


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("site", help="the built site (the folder of index.html)")
    parser.add_argument("pages", nargs="*", help=f"pages inside the site (default: {', '.join(DEFAULT_PAGES)})")
    parser.add_argument("--chromium", default=shutil.which("chromium") or shutil.which("chromium-browser"),
                        help="the Chromium executable (default: chromium on PATH)")
    args = parser.parse_args(argv)
    site = Path(args.site).resolve()
    pages = args.pages or list(DEFAULT_PAGES)
    missing = [p for p in pages if not (site / p).is_file()]
    if missing or not args.chromium:
        print(f"check_browser: {'no Chromium' if not args.chromium else 'no page ' + ', '.join(missing)}",
              file=sys.stderr)
        return 2
    with tempfile.TemporaryDirectory() as profile:
        browser = Pipe(args.chromium, profile)
        try:
            problems = []
            for page in pages:
                found = check_page(browser, (site / page).as_uri())
                print(f"check_browser: {page}: {'ok' if not found else f'{len(found)} failure(s)'}")
                problems += found
        finally:
            browser.close()
    for p in problems:
        print(p, file=sys.stderr)
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
