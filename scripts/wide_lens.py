"""A wide lens for the rendered scenes (issue 39): OpenCV's two camera
models, written out here from OpenCV's documentation (numpy only, no code of
perch's), so frames can be rendered through a known lens:

- "pinhole": x_d = x (1 + k1 r² + k2 r⁴ + k3 r⁶) + 2 p1 x y + p2 (r² + 2x²),
  y_d likewise, r² = x² + y², on normalized coordinates x = X/Z, y = Y/Z;
- "fisheye": θ_d = θ (1 + k1 θ² + k2 θ⁴ + k3 θ⁶ + k4 θ⁸), θ the ray's angle
  off the axis, the point at θ_d/r·(x, y);

then u = fx·x_d + cx, v = fy·y_d + cy (OpenCV's pixels: the first pixel's
centre is 0,0). A distorted frame is made backwards: each of its pixels'
ray (the undistortion, iterated) looks up an equidistant fisheye render
(Cycles' FISHEYE_EQUIDISTANT panorama: a pixel d px from the centre of an
N x N image sees the ray d·fov/N off the axis).

`python3 scripts/wide_lens.py CONFIG.toml` prints the undistorted positions
of a grid of pixels as JSON (checked against cv2.undistortPoints by
gen/tests/lens.rs).
"""
import json
import math
import sys
import tomllib

import numpy as np


class Lens:
    def __init__(self, model, fx, fy, cx, cy, dist):
        if model not in ("pinhole", "fisheye"):
            raise ValueError(f"[lens] model = {model!r}: a wide lens is \"pinhole\" or \"fisheye\"")
        want = 5 if model == "pinhole" else 4
        if len(dist) != want:
            raise ValueError(f"[lens] dist: the {model} model has {want} coefficients, not {len(dist)}")
        self.model, self.fx, self.fy, self.cx, self.cy = model, fx, fy, cx, cy
        self.dist = [float(d) for d in dist]

    @staticmethod
    def from_config(path):
        """The [lens] section of a perch configuration (`perch config`)."""
        with open(path, "rb") as f:
            lens = tomllib.load(f).get("lens")
        if lens is None:
            raise ValueError(f"{path}: no [lens] section")
        keys = ("model", "fx", "fy", "cx", "cy", "dist")
        missing = [k for k in keys if k not in lens]
        if missing:
            raise ValueError(f"{path}: [lens] lacks {', '.join(missing)}")
        return Lens(*(lens[k] for k in keys))

    def as_json(self):
        return {"model": self.model, "fx": self.fx, "fy": self.fy, "cx": self.cx, "cy": self.cy,
                "dist": self.dist}

    def rays(self, u, v):
        """The angle off the axis and the azimuth (image x right, y down) of
        the rays that land at distorted pixel positions u, v (arrays)."""
        xd, yd = (u - self.cx) / self.fx, (v - self.cy) / self.fy
        if self.model == "fisheye":
            theta_d = np.hypot(xd, yd)
            theta = self._fisheye_theta(theta_d)
            return theta, np.arctan2(yd, xd)
        x, y = self._pinhole_undistort(xd, yd)
        return np.arctan(np.hypot(x, y)), np.arctan2(y, x)

    def undistort_px(self, u, v):
        """Where the pinhole view with the same fx, fy, cx, cy sees them."""
        theta, phi = self.rays(u, v)
        r = np.tan(theta)
        return self.fx * r * np.cos(phi) + self.cx, self.fy * r * np.sin(phi) + self.cy

    def _pinhole_distort(self, x, y):
        k1, k2, p1, p2, k3 = self.dist
        r2 = x * x + y * y
        radial = 1 + r2 * (k1 + r2 * (k2 + r2 * k3))
        return (x * radial + 2 * p1 * x * y + p2 * (r2 + 2 * x * x),
                y * radial + p1 * (r2 + 2 * y * y) + 2 * p2 * x * y)

    def _pinhole_undistort(self, xd, yd):
        # OpenCV's fixed-point iteration, then Newton steps on the residual
        # (a numeric Jacobian), until the distortion lands within 1e-12.
        k1, k2, p1, p2, k3 = self.dist
        x, y = xd.copy(), yd.copy()
        for _ in range(20):
            r2 = x * x + y * y
            radial = 1 + r2 * (k1 + r2 * (k2 + r2 * k3))
            dx = 2 * p1 * x * y + p2 * (r2 + 2 * x * x)
            dy = p1 * (r2 + 2 * y * y) + 2 * p2 * x * y
            x, y = (xd - dx) / radial, (yd - dy) / radial
        h = 1e-7
        for _ in range(30):
            fx_, fy_ = self._pinhole_distort(x, y)
            ex, ey = fx_ - xd, fy_ - yd
            if max(np.abs(ex).max(), np.abs(ey).max()) < 1e-12:
                return x, y
            ax, ay = self._pinhole_distort(x + h, y)
            bx, by = self._pinhole_distort(x, y + h)
            j11, j21 = (ax - fx_) / h, (ay - fy_) / h
            j12, j22 = (bx - fx_) / h, (by - fy_) / h
            det = j11 * j22 - j12 * j21
            x, y = x - (j22 * ex - j12 * ey) / det, y - (j11 * ey - j21 * ex) / det
        raise ValueError("the pinhole lens does not undistort over the frame (it folds)")

    def _fisheye_theta(self, theta_d):
        k1, k2, k3, k4 = self.dist
        theta = theta_d.copy()
        for _ in range(50):
            t2 = theta * theta
            f = theta * (1 + t2 * (k1 + t2 * (k2 + t2 * (k3 + t2 * k4)))) - theta_d
            df = 1 + t2 * (3 * k1 + t2 * (5 * k2 + t2 * (7 * k3 + t2 * 9 * k4)))
            theta = theta - f / df
            if np.abs(f).max() < 1e-13:
                break
        if (theta >= math.pi / 2).any():
            raise ValueError("the fisheye lens sees 90 degrees off its axis inside the frame")
        return theta

    def widest_angle(self, w, h):
        """The largest angle off the axis any pixel of a w x h frame sees."""
        edge = np.concatenate([
            np.stack([np.arange(w) - 0.5, np.full(w, -0.5)], 1),
            np.stack([np.arange(w) + 0.5, np.full(w, h - 0.5)], 1),
            np.stack([np.full(h, -0.5), np.arange(h) - 0.5], 1),
            np.stack([np.full(h, w - 0.5), np.arange(h) + 0.5], 1),
        ])
        theta, _ = self.rays(edge[:, 0], edge[:, 1])
        return float(theta.max())


def source_size(lens, w, h):
    """The equidistant render that covers the frame with some room: its
    field (radians across) and its side N, at 1.2 times the lens's focal
    length in pixels a radian (the frame's centre sampled finer than its
    pixels)."""
    fov = 2 * (lens.widest_angle(w, h) + math.radians(2))
    n = int(math.ceil(1.2 * max(lens.fx, lens.fy) * fov / 2)) * 2
    return fov, n


def warp(src, fov, lens, w, h, sub=3):
    """The w x h frame the lens makes of the equidistant render `src` (N x N
    x channels, top row first): each pixel the mean of sub x sub rays, each
    sampled bilinearly."""
    n = src.shape[0]
    offs = (np.arange(sub) + 0.5) / sub - 0.5
    cols, rows = np.meshgrid(np.arange(w, dtype=np.float64), np.arange(h, dtype=np.float64))
    out = np.zeros((h, w, src.shape[2]), dtype=np.float64)
    for dv in offs:
        for du in offs:
            theta, phi = lens.rays(cols + du, rows + dv)
            d = theta * n / fov
            sc = n / 2 - 0.5 + d * np.cos(phi)
            sr = n / 2 - 0.5 + d * np.sin(phi)
            out += bilinear(src, sc, sr)
    return out / (sub * sub)


def bilinear(src, c, r):
    n = src.shape[0]
    c = np.clip(c, 0, n - 1.000001)
    r = np.clip(r, 0, n - 1.000001)
    c0, r0 = np.floor(c).astype(int), np.floor(r).astype(int)
    a, b = (c - c0)[..., None], (r - r0)[..., None]
    top = src[r0, c0] * (1 - a) + src[r0, c0 + 1] * a
    bottom = src[r0 + 1, c0] * (1 - a) + src[r0 + 1, c0 + 1] * a
    return top * (1 - b) + bottom * b


def main():
    if len(sys.argv) != 2:
        sys.exit("usage: wide_lens.py CONFIG.toml")
    try:
        lens = Lens.from_config(sys.argv[1])
    except (OSError, ValueError, tomllib.TOMLDecodeError) as e:
        sys.exit(f"wide_lens.py: {e}")
    u, v = np.meshgrid(np.arange(0, 640, 8.0), np.arange(0, 480, 8.0))
    x, y = lens.undistort_px(u.ravel(), v.ravel())
    json.dump({"distorted": np.stack([u.ravel(), v.ravel()], 1).tolist(),
               "undistorted": np.stack([x, y], 1).tolist()}, sys.stdout)


if __name__ == "__main__":
    main()
