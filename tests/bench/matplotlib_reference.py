#!/usr/bin/env python3
"""The reference scene of tests/bench/reference.toml drawn with matplotlib, for the speed comparison.

2000 jittered points coloured by their uniforms move square -> concentric disk -> polar disk:
hold 0.5 s, move 1.25 s, hold 0.5 s, move 1.25 s, hold 0.5 s (4 s), eased with Perlin's
smootherstep as warpreel eases. FuncAnimation drives a scatter plot; matplotlib's FFMpegWriter
pipes the frames to ffmpeg with the same encoder settings as warpreel's default:
libx264, crf 23, preset medium, yuv420p.

    python3 matplotlib_reference.py --size 854x480 --fps 15 -o out.mp4
"""
import argparse

import matplotlib

matplotlib.use("Agg")  # no display: render straight into the writer
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.animation import FFMpegWriter, FuncAnimation  # noqa: E402

COUNT = 2000
HOLD, MOVE = 0.5, 1.25


def jittered(count, rng):
    """One uniform point in each cell of a ceil(sqrt(N))^2 grid, the first N cells."""
    n = int(np.ceil(np.sqrt(count)))
    i = np.arange(count)
    return np.stack([(i % n + rng.random(count)) / n, (i // n + rng.random(count)) / n], axis=1)


def square(u):
    return 2 * u - 1


def disk_concentric(u):
    """Shirley-Chiu, as warpreel's uniform_disk_concentric."""
    o = 2 * u - 1
    x, y = o[:, 0], o[:, 1]
    big_x = np.abs(x) > np.abs(y)
    safe_x = np.where(x == 0, 1, x)
    safe_y = np.where(y == 0, 1, y)
    r = np.where(big_x, x, y)
    theta = np.where(big_x, np.pi / 4 * (y / safe_x), np.pi / 2 - np.pi / 4 * (x / safe_y))
    return np.stack([r * np.cos(theta), r * np.sin(theta)], axis=1)


def disk_polar(u):
    r, phi = np.sqrt(u[:, 0]), 2 * np.pi * u[:, 1]
    return np.stack([r * np.cos(phi), r * np.sin(phi)], axis=1)


def smootherstep(s):
    return s * s * s * (s * (6 * s - 15) + 10)


def colours(u):
    """A hue sweep in u1 and lightness in u2 (close to warpreel's OKLab map, in HSV)."""
    hsv = np.stack([0.08 + 0.83 * u[:, 0], np.full(len(u), 0.55), 0.6 + 0.35 * u[:, 1]], axis=1)
    return matplotlib.colors.hsv_to_rgb(hsv % 1.0)


def positions(stages, t):
    """Where the points are at time t: holding a stage, or eased between two."""
    spans = [HOLD] + [MOVE + HOLD] * (len(stages) - 1)
    start = 0.0
    for k, span in enumerate(spans):
        if t < start + span or k == len(spans) - 1:
            local = t - start
            if k == 0 or local >= MOVE:
                return stages[k]
            s = smootherstep(local / MOVE)
            return stages[k - 1] + (stages[k] - stages[k - 1]) * s
        start += span
    return stages[-1]


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--size", default="854x480")
    parser.add_argument("--fps", type=int, default=15)
    parser.add_argument("-o", "--output", default="matplotlib_reference.mp4")
    args = parser.parse_args()
    width, height = (int(v) for v in args.size.split("x"))
    duration = HOLD + 2 * (MOVE + HOLD)
    frames = round(duration * args.fps)

    u = jittered(COUNT, np.random.default_rng(1))
    stages = [square(u), disk_concentric(u), disk_polar(u)]
    labels = ["square", "disk", "disk, polar map"]

    dpi = 100
    # A hair over the size, so that matplotlib's truncation to whole pixels lands on it exactly
    fig = plt.figure(figsize=((width + 0.01) / dpi, (height + 0.01) / dpi), dpi=dpi, facecolor="#121419")
    ax = fig.add_axes([0, 0, 1, 1], facecolor="#121419")
    aspect = width / height
    # warpreel's camera: 0.34 frame heights per world unit
    half = 0.5 / 0.34
    ax.set_xlim(-half * aspect, half * aspect)
    ax.set_ylim(-half, half)
    ax.set_axis_off()
    # warpreel's dot radius in px; a marker's size is its diameter in points, squared
    radius = max(2.2, 4.6 * (1024 / COUNT) ** 0.25 * height / 1080)
    dot = (2 * radius * 72 / dpi) ** 2
    scatter = ax.scatter(stages[0][:, 0], stages[0][:, 1], s=dot, c=colours(u), edgecolors=(0, 0, 0, 0.6),
                         linewidths=0.5)
    label = ax.text(0, -1.35, labels[0], color="#eef0f5", ha="center", fontsize=32 * height / 1080 * 72 / dpi)

    def update(frame):
        t = frame / args.fps
        scatter.set_offsets(positions(stages, t))
        k = min(int(max(t - HOLD, 0) // (MOVE + HOLD)) + (t >= HOLD), len(labels) - 1)
        label.set_text(labels[k])
        return scatter, label

    animation = FuncAnimation(fig, update, frames=frames, blit=False)
    writer = FFMpegWriter(fps=args.fps, codec="libx264",
                          extra_args=["-crf", "23", "-preset", "medium", "-pix_fmt", "yuv420p"])
    animation.save(args.output, writer=writer, dpi=dpi)


if __name__ == "__main__":
    main()
