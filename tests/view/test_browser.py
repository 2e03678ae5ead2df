"""The viewer page in a real browser (headless Chromium): docs/viewer.md, "Tests".

Usage: test_browser.py SORO_BINARY SOURCE_DIR WORK_DIR
Records three runs with `soro run --view` (the soro Diamond pulled by its north cable, quasi-static,
20 samples; CPCD for 0.3 s with control from 0.06 s; the double pendulum, rigid bodies only), opens their pages from disk and checks:
no console error, the canvas not blank, the number of frames and the time shown at a chosen frame
against the run, and the screenshot of a chosen frame (surfaces only, flat background, fixed
camera) against the silhouette of the robot at that frame projected independently from the
recording's node positions. Exit code 77 (ctest SKIP_RETURN_CODE) without /usr/bin/chromium.
"""
import os
import subprocess
import sys

import numpy as np

import browser

failures = []


def check(condition, what):
    print(("ok    " if condition else "FAIL  ") + what, flush=True)
    if not condition:
        failures.append(what)


def record(soro, scene, output, samples):
    run = subprocess.run([soro, "run", scene, "--samples", str(samples), "--output", output, "--view", "--quiet"],
                         capture_output=True, text=True)
    check(run.returncode == 0, "soro run %s --view exits 0 (%s)" % (os.path.basename(scene), run.stderr.strip()[-300:]))
    page = os.path.join(output, "view.html")
    check(os.path.exists(page), "the page %s is written" % page)
    return page


def main():
    if not os.path.exists(browser.CHROMIUM):
        print("skipped: no %s (Debian's chromium; ./setup.sh installs it)" % browser.CHROMIUM)
        return 77
    soro, source, work = sys.argv[1:4]
    os.makedirs(work, exist_ok=True)

    # The Diamond, 20 samples of the north cable's pull (frames 0 ... 20).
    diamond_dir = os.path.join(work, "diamond")
    page = record(soro, os.path.join(source, "scenes", "diamond", "diamond_direct.xml"), diamond_dir, 20)
    description, frames = browser.read_recording(diamond_dir)
    check(frames.shape[0] == 21, "the recording holds the 21 samples (%d)" % frames.shape[0])

    # The page as it opens: no error, 21 frames, the clock.
    shot_dir = os.environ.get("SORO_VIEWER_SHOTS", work)
    with browser.Page(browser.url(page, frame=12), (640, 480)) as opened:
        state = opened.status() or {}
        problems = opened.problems + browser.console_problems(opened.stderr)
        check(state.get("data-ready") == "1", "the page is ready after load (%s)" % state)
        check(state.get("data-errors") == "0" and not problems, "no console error (%s)" % (problems[:3] or state.get("data-errors")))
        check(state.get("data-frames") == "21", "21 frames shown (%s)" % state.get("data-frames"))
        check(state.get("data-frame") == "12", "frame=12 shows frame 12 (%s)" % state.get("data-frame"))
        shown_time = float(state.get("data-time", "nan"))
        check(abs(shown_time - 0.12) < 1e-6 and abs(shown_time - frames[12, 0]) < 1e-6,
              "the time shown at frame 12 is the run's t_12 = 12 dt = 0.12 s (%s)" % shown_time)
        check("t = 0.120 s" in state.get("text", "") and "frame 13 / 21" in state.get("text", ""),
              "the clock reads t = 0.120 s, frame 13 / 21 (%r)" % state.get("text"))
        # The default view is not blank: the robot, its cables and the overlay in many colours.
        image = opened.screenshot(os.path.join(shot_dir, "diamond_frame12.png"))
        check(image.shape == (480, 640, 3), "the screenshot is the window's size (%s)" % (image.shape,))
        background = np.array([0x1d, 0x23, 0x2b])
        drawn = np.abs(image.astype(int) - background).sum(axis=2) > 30
        colours = len(np.unique(image.reshape(-1, 3)[::7], axis=0))
        check(drawn.mean() > 0.05 and colours > 50, "the canvas is not blank (%.1f %% drawn, %d colours)" % (100 * drawn.mean(), colours))

    # The silhouette of frame 20 against the projection of the recorded surface at frame 20.
    eye, target, fov, size = (260.0, -380.0, 240.0), (0.0, 0.0, 60.0), 40.0, (480, 360)
    camera = ",".join("%g" % v for v in eye + target)
    with browser.Page(browser.url(page, frame=20, camera=camera, fov=fov, only="surface", bg="000000"), size) as opened:
        state = opened.status() or {}
        check(state.get("data-ready") == "1" and state.get("data-frame") == "20", "surfaces only: frame 20 shown (%s)" % state)
        image = opened.screenshot(os.path.join(shot_dir, "diamond_silhouette_20.png"))
    mask = image.sum(axis=2) > 3 * 60
    expected = browser.silhouette(description, frames, 20, eye, target, fov, *size)
    rest = browser.silhouette(description, frames, 0, eye, target, fov, *size)
    match, other = browser.iou(mask, expected), browser.iou(mask, rest)
    differ = np.logical_xor(mask, expected)
    check(match > 0.97, "frame 20 on screen matches its projected silhouette: IoU %.4f (%d pixels differ of %d)"
          % (match, differ.sum(), expected.sum()))
    check(other < match - 0.02, "... and less the rest shape's (frame 0): IoU %.4f" % other)
    near = browser.near_boundary(expected, 2)
    check(differ[~near].sum() <= 0.002 * expected.sum(),
          "the pixels that differ lie within 2 px of the projected outline (%d farther)" % differ[~near].sum())

    # A paper experiment, short: CPCD (plant and observer, eight cables, two effectors, the
    # controller's goal and measurement, the ball on its string) with control from t = 0.06 s.
    cpcd_dir = os.path.join(work, "cpcd")
    run = subprocess.run([soro, "run", os.path.join(source, "scenes", "paper", "cpcd.xml"), "--duration", "0.3", "--set",
                          "Control/controller.startTime=0.06", "--set", "Control/goal.startWindow=0.03", "--output", cpcd_dir,
                          "--view", "--quiet"], capture_output=True, text=True)
    check(run.returncode == 0, "soro run cpcd.xml --view exits 0 (%s)" % run.stderr.strip()[-300:])
    description, frames = browser.read_recording(cpcd_dir)
    check([len(description[k]) for k in ("bodies", "cables", "effectors", "goals", "balls")] == [2, 8, 2, 1, 1],
          "CPCD: 2 soft bodies, 8 cables, 2 effectors, 1 goal, 1 ball recorded")
    rest = frames[:, 1 + sum(4 * len(b["nodes"]) for b in description["bodies"]):]
    cables = sum(3 * c["points"] for c in description["cables"]) + sum(3 * e["points"] for e in description["effectors"])
    goal, measured, ball = rest[-1, cables:cables + 3], rest[-1, cables + 3:cables + 6], rest[-1, cables + 6:cables + 12]
    check(np.isnan(rest[0, cables]) and np.all(np.isfinite(goal)) and np.linalg.norm(goal - measured) < 40,
          "CPCD: no goal before control, then the goal and the measurement (%s, %s)" % (goal, measured))
    check(abs(np.linalg.norm(ball[3:] - ball[:3]) - 100) < 1, "CPCD: the ball 100 mm from its pivot (%.3f)" % np.linalg.norm(ball[3:] - ball[:3]))
    eye, target, size = (300.0, -420.0, 260.0), (0.0, 0.0, 60.0), (480, 360)
    camera = ",".join("%g" % v for v in eye + target)
    with browser.Page(browser.url(os.path.join(cpcd_dir, "view.html"), frame=30, camera=camera, ui=0, color="none"), size) as opened:
        state = opened.status() or {}
        problems = opened.problems + browser.console_problems(opened.stderr)
        check(state.get("data-ready") == "1" and state.get("data-errors") == "0" and not problems and state.get("data-frames") == "31",
              "CPCD: the page opens without error, 31 frames (%s)" % (problems[:3] or state))
        image = opened.screenshot(os.path.join(shot_dir, "cpcd_frame30.png")).astype(int)
    # The goal (green, drawn over the robot) where the camera projects it.
    x, y = browser.project(goal[None, :].astype(float), eye, target, description["up"], 40.0, *size)[0]
    patch = image[int(y) - 2:int(y) + 3, int(x) - 2:int(x) + 3].reshape(-1, 3).mean(axis=0)
    check(patch[1] > patch[0] + 40 and patch[1] > patch[2] + 20, "CPCD: the goal is drawn green at its projection (%d, %d): %s"
          % (x, y, patch.round()))

    # A run without soft bodies: the double pendulum's two rigid bodies.
    pendulum_dir = os.path.join(work, "pendulum")
    page = record(soro, os.path.join(source, "scenes", "double_pendulum.xml"), pendulum_dir, 50)
    _, frames = browser.read_recording(pendulum_dir)
    with browser.Page(browser.url(page, frame=50)) as opened:
        state = opened.status() or {}
        problems = opened.problems + browser.console_problems(opened.stderr)
    check(state.get("data-ready") == "1" and state.get("data-errors") == "0" and not problems,
          "rigid bodies only: the page opens without error (%s)" % (problems[:3] or state))
    check(state.get("data-frames") == "51" and abs(float(state.get("data-time", "nan")) - frames[50, 0]) < 1e-6,
          "rigid bodies only: 51 frames, the time of the last (%s, %s)" % (state.get("data-frames"), state.get("data-time")))
    return 0


if __name__ == "__main__":
    code = main()
    sys.exit(code if code else (1 if failures else 0))
