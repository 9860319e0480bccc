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

# Whole processes on the same 200 frames (11 scene kinds, seeds 0..199):
# `perch detect` (all cores) against one Python process that decodes,
# binarizes and runs cv2.HoughLines with 201 angles on one thread.
FRAMES = 200
KINDS = ["clean", "noisy", "clutter", "two-bars", "specular", "trap", "near-vertical",
         "broken-inner", "outside", "clutter-only", "cables"]
with tempfile.TemporaryDirectory() as d:
    paths = []
    for i in range(FRAMES):
        path = os.path.join(d, f"{i:03d}.png")
        subprocess.run([perch, "scene", "--kind", KINDS[i % len(KINDS)], "--seed", str(i), "--out", path],
                       check=True, capture_output=True)
        paths.append(path)
    opencv = ("import cv2, sys\ncv2.setNumThreads(1)\n"
              "for p in sys.argv[1:]:\n"
              "    g = cv2.imread(p, cv2.IMREAD_GRAYSCALE)\n"
              "    cv2.HoughLines(((g < 80) * 255).astype('uint8'), 1, 3.141592653589793 / 201, 150)\n")
    def best_of(cmd, n=3):
        times = []
        for _ in range(n):
            t = time.perf_counter()
            subprocess.run(cmd, check=True, capture_output=True)
            times.append(time.perf_counter() - t)
        return min(times)
    t_cv = best_of(["python3", "-c", opencv] + paths)
    t_perch = best_of([perch, "detect", "--json"] + paths)
    t_seq = best_of([perch, "detect", "--json", "--sequence"] + paths)
    print(f"{FRAMES} frames, whole processes (best of 3): OpenCV {t_cv:.2f} s, "
          f"perch detect {t_perch:.2f} s ({t_perch / t_cv:.2f}x), --sequence {t_seq:.2f} s ({t_seq / t_cv:.2f}x)")
