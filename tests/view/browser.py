"""Headless Chromium for the viewer's tests and measurements (tests/view, docs/viewer.md).

Runs Debian's /usr/bin/chromium on a page from disk (file://) with software WebGL (SwiftShader):
dump_dom() returns the page's DOM after load and its console output, screenshot() a PNG. Also the
independent silhouette of a recorded run: the projection of its soft bodies' surface triangles at
one frame, read from the recording files (view/recording.json, view/frames.f32), with the camera
matrices of three.js's PerspectiveCamera.lookAt.
"""
import json
import math
import os
import re
import subprocess
import tempfile

import numpy as np
from PIL import Image, ImageDraw

CHROMIUM = os.environ.get("SORO_CHROMIUM", "/usr/bin/chromium")


def _chromium(args, timeout=120):
    with tempfile.TemporaryDirectory(prefix="soro-chromium-", ignore_cleanup_errors=True) as profile:
        command = [CHROMIUM, "--headless", "--no-sandbox", "--disable-gpu", "--use-angle=swiftshader",
                   "--enable-unsafe-swiftshader", "--disable-quic", "--no-first-run", "--disable-background-networking",
                   "--disable-component-update", "--disable-sync", "--disable-extensions", "--mute-audio",
                   "--user-data-dir=" + profile, "--enable-logging=stderr", "--v=0"] + args
        return subprocess.run(command, capture_output=True, text=True, timeout=timeout)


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


def dump_dom(page_url, window=(960, 640), extra=()):
    result = _chromium(["--window-size=%d,%d" % window, "--dump-dom"] + list(extra) + [page_url])
    return result.stdout, result.stderr


def status(dom):
    """The attributes of the page's #soro-status element and its text."""
    match = re.search(r'<div id="soro-status"([^>]*)>([^<]*)</div>', dom)
    if not match:
        return None
    attributes = dict(re.findall(r'(data-[a-z-]+)="([^"]*)"', match.group(1)))
    attributes["text"] = match.group(2)
    return attributes


def screenshot(page_url, path, window=(480, 360)):
    result = _chromium(["--window-size=%d,%d" % window, "--screenshot=" + path, page_url])
    if not os.path.exists(path):
        raise RuntimeError("chromium wrote no screenshot: " + result.stderr[-2000:])
    return np.asarray(Image.open(path).convert("RGB")), result.stderr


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


def evaluate_after(page_url, seconds, expression, window=(960, 640)):
    """Opens the page in headless Chromium, waits `seconds` of wall time and returns the value of
    the JavaScript `expression` (through the DevTools protocol on a pipe, --remote-debugging-pipe),
    e.g. the frames drawn while the page plays: a measurement of wall-clock rates, which
    --dump-dom (right after load) cannot give."""
    import time
    read_fd, chromium_write = os.pipe()
    chromium_read, write_fd = os.pipe()
    with tempfile.TemporaryDirectory(prefix="soro-chromium-", ignore_cleanup_errors=True) as profile:
        command = [CHROMIUM, "--headless", "--no-sandbox", "--disable-gpu", "--use-angle=swiftshader",
                   "--enable-unsafe-swiftshader", "--no-first-run", "--disable-background-networking",
                   "--disable-component-update", "--disable-sync", "--mute-audio", "--user-data-dir=" + profile,
                   "--remote-debugging-pipe", "--window-size=%d,%d" % window, page_url]
        def pipe_fds():  # in the child: the protocol's fds 3 (Chromium reads) and 4 (it writes)
            r, w = os.dup(chromium_read), os.dup(chromium_write)
            os.dup2(r, 3)
            os.dup2(w, 4)

        process = subprocess.Popen(command, pass_fds=(3, 4), stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
                                   preexec_fn=pipe_fds, start_new_session=True)
        os.close(chromium_read)
        os.close(chromium_write)
        buffer = b""
        next_id = [0]

        def call(method, params=None, session=None):
            next_id[0] += 1
            message = {"id": next_id[0], "method": method, "params": params or {}}
            if session:
                message["sessionId"] = session
            os.write(write_fd, json.dumps(message).encode() + b"\0")
            nonlocal buffer
            while True:
                while b"\0" not in buffer:
                    chunk = os.read(read_fd, 1 << 20)
                    if not chunk:
                        raise RuntimeError("chromium closed the DevTools pipe")
                    buffer += chunk
                line, buffer = buffer.split(b"\0", 1)
                reply = json.loads(line)
                if reply.get("id") == next_id[0]:
                    return reply

        try:
            start = time.time()
            targets = []
            while not targets and time.time() - start < 30:
                targets = [t for t in call("Target.getTargets")["result"]["targetInfos"] if t["type"] == "page"]
            session = call("Target.attachToTarget", {"targetId": targets[0]["targetId"], "flatten": True})["result"]["sessionId"]
            time.sleep(seconds)
            reply = call("Runtime.evaluate", {"expression": expression, "returnByValue": True}, session)
            return reply["result"]["result"].get("value")
        finally:
            os.killpg(process.pid, 9)  # the browser and its helper processes (its own session)
            process.wait()
            os.close(read_fd)
            os.close(write_fd)
