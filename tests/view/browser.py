"""Headless Chromium for the viewer's tests and measurements (tests/view, docs/viewer.md).

Runs Debian's /usr/bin/chromium on a page from disk (file://) with software WebGL (SwiftShader)
and drives it through the DevTools protocol (Page). Also the independent silhouette of a recorded run: the projection of its soft bodies' surface triangles at
one frame, read from the recording files (view/recording.json, view/frames.f32), with the camera
matrices of three.js's PerspectiveCamera.lookAt.
"""
import json
import math
import os
import subprocess
import tempfile

import numpy as np
from PIL import Image, ImageDraw

CHROMIUM = os.environ.get("SORO_CHROMIUM", "/usr/bin/chromium")


def url(page, **params):
    query = "&".join("%s=%s" % (k, v) for k, v in params.items())
    return "file://" + os.path.abspath(page) + ("?" + query if query else "")


def console_problems(stderr):
    """Console lines of the page that are errors: uncaught exceptions, failed loads."""
    problems = []
    for line in stderr.splitlines():
        if "CONSOLE" in line and ("Uncaught" in line or "Error" in line) and "GL Driver Message" not in line:
            problems.append(line)
        if "net::ERR_" in line:
            problems.append(line)
    return problems


def read_recording(output_dir):
    """The recording of a run, independently of the page: its description and frames (float32)."""
    with open(os.path.join(output_dir, "view", "recording.json")) as f:
        description = json.load(f)
    frames = np.fromfile(os.path.join(output_dir, "view", "frames.f32"), dtype="<f4")
    n = description["frameFloats"]
    frames = frames[: (frames.size // n) * n].reshape(-1, n)
    return description, frames


def surface_positions(description, frames, k):
    """[(positions (m x 3), triangles (t x 3))] of each soft body at frame k."""
    out, offset = [], 1
    for body in description["bodies"]:
        m = len(body["nodes"])
        positions = frames[k, offset: offset + 3 * m].reshape(m, 3).astype(float)
        out.append((positions, np.asarray(body["triangles"]).reshape(-1, 3)))
        offset += 4 * m
    return out


def project(points, eye, target, up, fov_deg, width, height):
    """Pixel coordinates of World points through three.js's PerspectiveCamera(fov, w/h) at eye
    looking at target (Matrix4.lookAt: z = eye - target, x = up x z, y = z x x)."""
    eye, target, up = (np.asarray(v, float) for v in (eye, target, up))
    z = eye - target
    z /= np.linalg.norm(z)
    x = np.cross(up, z)
    x /= np.linalg.norm(x)
    y = np.cross(z, x)
    d = points - eye
    xc, yc, zc = d @ x, d @ y, d @ z
    f = 1.0 / math.tan(math.radians(fov_deg) / 2)
    aspect = width / height
    ndc_x = f / aspect * xc / -zc
    ndc_y = f * yc / -zc
    return np.stack([(ndc_x + 1) / 2 * width, (1 - ndc_y) / 2 * height], axis=1)


def silhouette(description, frames, k, eye, target, fov_deg, width, height):
    """Boolean mask (height x width) of the projected surface triangles of every soft body at frame k."""
    image = Image.new("L", (width, height), 0)
    draw = ImageDraw.Draw(image)
    for positions, triangles in surface_positions(description, frames, k):
        pixels = project(positions, eye, target, description["up"], fov_deg, width, height)
        for t in triangles:
            draw.polygon([tuple(pixels[i]) for i in t], fill=255)
    return np.asarray(image) > 0


def iou(a, b):
    union = np.logical_or(a, b).sum()
    return np.logical_and(a, b).sum() / union if union else 1.0


def near_boundary(mask, radius):
    """Pixels within `radius` px (Chebyshev) of the boundary of a mask (inside or out)."""
    padded = np.pad(mask, 1, mode="edge")
    eroded = padded[1:-1, 1:-1] & padded[:-2, 1:-1] & padded[2:, 1:-1] & padded[1:-1, :-2] & padded[1:-1, 2:]
    boundary = mask & ~eroded
    out = boundary.copy()
    h, w = mask.shape
    for dy in range(-radius - 1, radius + 2):
        for dx in range(-radius - 1, radius + 2):
            shifted = np.zeros_like(boundary)
            shifted[max(0, dy): h + min(0, dy), max(0, dx): w + min(0, dx)] = \
                boundary[max(0, -dy): h + min(0, -dy), max(0, -dx): w + min(0, -dx)]
            out |= shifted
    return out


class Page:
    """A page open in headless Chromium, driven through the DevTools protocol on a pipe
    (--remote-debugging-pipe: JSON messages ending in NUL on fds 3 and 4): waits until the viewer
    is ready (its #soro-status data-ready, after its data is decoded), evaluates expressions, takes
    screenshots (Page.captureScreenshot, the viewport of --window-size). Console errors and
    uncaught exceptions reported after attaching are collected in `problems`; the page itself
    counts those from its first script on (data-errors); Chromium's stderr is kept in `stderr`."""

    def __init__(self, page_url, window=(960, 640), timeout=90, flags=()):
        import time
        self.profile = tempfile.TemporaryDirectory(prefix="soro-chromium-", ignore_cleanup_errors=True)
        self.log = tempfile.TemporaryFile(mode="w+")
        self.problems = []
        self.buffer = b""
        self.next_id = 0
        chromium_read, self.write_fd = os.pipe()
        self.read_fd, chromium_write = os.pipe()

        def pipe_fds():  # in the child: the protocol's fds 3 (Chromium reads) and 4 (it writes)
            r, w = os.dup(chromium_read), os.dup(chromium_write)
            os.dup2(r, 3)
            os.dup2(w, 4)

        command = [CHROMIUM, "--headless", "--no-sandbox", "--disable-gpu", "--use-angle=swiftshader",
                   "--enable-unsafe-swiftshader", "--disable-quic", "--no-first-run", "--disable-background-networking",
                   "--disable-component-update", "--disable-sync", "--disable-extensions", "--mute-audio",
                   "--user-data-dir=" + self.profile.name, "--enable-logging=stderr", "--v=0", "--remote-debugging-pipe",
                   "--window-size=%d,%d" % window, *flags, "about:blank"]
        self.process = subprocess.Popen(command, pass_fds=(3, 4), stdout=subprocess.DEVNULL, stderr=self.log,
                                        preexec_fn=pipe_fds, start_new_session=True)
        os.close(chromium_read)
        os.close(chromium_write)
        try:
            start = time.time()
            targets = []
            while not targets and time.time() - start < timeout:
                targets = [t for t in self.call("Target.getTargets")["targetInfos"] if t["type"] == "page"]
            self.session = self.call("Target.attachToTarget", {"targetId": targets[0]["targetId"], "flatten": True})["sessionId"]
            self.call("Runtime.enable", session=True)
            # The viewport exactly window (CSS px, device pixel ratio 1), then the page.
            self.call("Emulation.setDeviceMetricsOverride",
                      {"width": window[0], "height": window[1], "deviceScaleFactor": 1, "mobile": False}, session=True)
            self.call("Page.navigate", {"url": page_url}, session=True)
            time.sleep(0.2)
            while time.time() - start < timeout:
                state = self.status()
                if state and (state.get("data-ready") == "1" or state.get("data-errors", "0") != "0"):
                    break
                time.sleep(0.05)
        except Exception:
            self.close()
            raise

    def call(self, method, params=None, session=False):
        self.next_id += 1
        message = {"id": self.next_id, "method": method, "params": params or {}}
        if session:
            message["sessionId"] = self.session
        os.write(self.write_fd, json.dumps(message).encode() + b"\0")
        while True:
            while b"\0" not in self.buffer:
                chunk = os.read(self.read_fd, 1 << 20)
                if not chunk:
                    raise RuntimeError("chromium closed the DevTools pipe")
                self.buffer += chunk
            line, self.buffer = self.buffer.split(b"\0", 1)
            reply = json.loads(line)
            if reply.get("method") == "Runtime.exceptionThrown":
                self.problems.append(reply["params"]["exceptionDetails"].get("text", "exception"))
            elif reply.get("method") == "Runtime.consoleAPICalled" and reply["params"]["type"] in ("error", "assert"):
                self.problems.append(" ".join(str(a.get("value", a.get("description", ""))) for a in reply["params"]["args"]))
            if reply.get("id") == self.next_id:
                if "error" in reply:
                    raise RuntimeError("%s: %s" % (method, reply["error"]))
                return reply["result"]

    def evaluate(self, expression):
        return self.call("Runtime.evaluate", {"expression": expression, "returnByValue": True}, session=True)["result"].get("value")

    def status(self):
        """The data- attributes of #soro-status and its text (None before it exists)."""
        value = self.evaluate("(function () { var s = document.getElementById('soro-status'); if (!s) return null;"
                              " var out = {text: s.textContent}; for (var i = 0; i < s.attributes.length; ++i)"
                              " out[s.attributes[i].name] = s.attributes[i].value; return JSON.stringify(out); })()")
        return json.loads(value) if value else None

    def screenshot(self, path):
        import base64
        data = self.call("Page.captureScreenshot", {"format": "png"}, session=True)["data"]
        with open(path, "wb") as f:
            f.write(base64.b64decode(data))
        return np.asarray(Image.open(path).convert("RGB"))

    @property
    def stderr(self):
        self.log.seek(0)
        return self.log.read()

    def close(self):
        if self.process.poll() is None:
            os.killpg(self.process.pid, 9)  # the browser and its helper processes (its own session)
        self.process.wait()
        for fd in (self.read_fd, self.write_fd):
            try:
                os.close(fd)
            except OSError:
                pass
        self.profile.cleanup()

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()
