#!/usr/bin/env python3
"""Time OpenCV's standard Hough transform on the same synthesized frames the
model's benchmark uses (for the comparison in docs/figures.md; not part of the test suite).

    pip install opencv-python-headless
    cargo build --release -p perch
    python3 scripts/opencv_compare.py

Each frame is binarized with the same static threshold (Y8 < 80) and given to
cv2.HoughLines at 1 px and 1 degree (180 angles, the whole rho range), on one core.
"""
import subprocess, tempfile, time, os
import cv2

cv2.setNumThreads(1)
perch = os.path.join(os.path.dirname(__file__), "..", "target", "release", "perch")
with tempfile.TemporaryDirectory() as d:
    for kind in ["clean", "clutter", "trap", "clutter-only"]:
        path = os.path.join(d, kind + ".png")
        subprocess.run([perch, "scene", "--kind", kind, "--seed", "1", "--out", path], check=True, capture_output=True)
        grey = cv2.imread(path, cv2.IMREAD_GRAYSCALE)
        binary = ((grey < 80) * 255).astype("uint8")
        runs = 50
        t = time.perf_counter()
        for _ in range(runs):
            cv2.HoughLines(binary, 1, 3.141592653589793 / 180, 150)
        ms = (time.perf_counter() - t) / runs * 1000
        print(f"{kind:14s} {int((binary > 0).sum()):6d} object pixels  {ms:6.2f} ms per frame")
