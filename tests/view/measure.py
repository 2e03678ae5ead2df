"""Load time and frame rate of viewer pages in headless Chromium (docs/viewer.md, "Measured").

Usage: measure.py PAGE [PAGE ...]  [--runs N] [--seconds S] [--window WxH] [--unthrottled] [--query K=V&...]
Per page: its size, the load time (navigation start to the first frame on screen, the page's
data-load-ms, with its parse / decode / build / present parts) as the median of N openings, and the frame
rate while it plays every frame in turn for S seconds (measure=S: each requestAnimationFrame
draws the next frame; data-fps), with the script's time per frame (data-update-ms).
--unthrottled plays with Chromium's frame clock off (--disable-gpu-vsync --disable-frame-rate-limit):
how many frames per second the page and SwiftShader can draw at all. --query adds the page's own
parameters (e.g. ui=0&only=surface, viewer.js's header).
"""
import argparse
import os
import statistics
import time

import browser


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("pages", nargs="+")
    parser.add_argument("--runs", type=int, default=3)
    parser.add_argument("--seconds", type=float, default=5)
    parser.add_argument("--window", default="960x640")
    parser.add_argument("--unthrottled", action="store_true")
    parser.add_argument("--query", default="")
    args = parser.parse_args()
    window = tuple(int(v) for v in args.window.split("x"))
    query = dict(item.split("=", 1) for item in args.query.split("&") if item)
    for page in args.pages:
        loads = []
        for _ in range(args.runs):
            with browser.Page(browser.url(page, frame=0, **query), window) as opened:
                s = opened.status()
                loads.append((int(s["data-load-ms"]), s["data-parse-ms"], s["data-decode-ms"], s["data-build-ms"], s.get("data-present-ms"),
                              s["data-errors"]))
        loads.sort()
        median = loads[len(loads) // 2]
        flags = (("--disable-gpu-vsync", "--disable-frame-rate-limit") if args.unthrottled else ())
        with browser.Page(browser.url(page, measure=args.seconds, **query), window, flags=flags) as opened:
            time.sleep(args.seconds + 1.5)
            s = opened.status()
        print("%s: %.1f MB, %s frames; load %d ms (median of %d: parse %s, decode %s, build %s, present %s ms; all %s); "
              "%s fps playing%s at %s, %s ms of script per frame; errors %s"
              % (page, os.path.getsize(page) / 1e6, s["data-frames"], median[0], args.runs, median[1], median[2], median[3], median[4],
                 [l[0] for l in loads], s.get("data-fps"), " unthrottled" if args.unthrottled else "", args.window, s.get("data-update-ms"), s["data-errors"]), flush=True)


if __name__ == "__main__":
    main()
