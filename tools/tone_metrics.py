#!/usr/bin/python3
"""Tone measures of issue 19, read from the buffers `siv render ... --dump-buffers DIR` writes.

  flat shadow: the share of the drawn figure (hit pixels) whose light lies within one 8-bit step of the
               darkest light level (a dead flat shadow plateau shows as a large share; the issue asks <= 3 %)
  halo area:   the page area, mm^2, where the blurred light differs from the unblurred by more than 0.1
               (the blur carrying tone across occlusions; the issue asks <= 10 mm^2)

Usage: /usr/bin/python3 tools/tone_metrics.py DIR [--mm-per-px MM] [--drawing-mm 110] [--json]
The page scale defaults to the default preset's drawing area (120 mm page, 5 mm margins: 110 mm over the
G-buffer's longer side). Needs numpy and PIL (Debian's /usr/bin/python3 has them).
"""
import argparse
import json
import os
import sys

import numpy as np
from PIL import Image


def load_grey(path):
    return np.asarray(Image.open(path).convert("L"), dtype=np.int32)


def measure(folder, mm_per_px=None, drawing_mm=110.0):
    light = load_grey(os.path.join(folder, "light.png"))
    blurred = load_grey(os.path.join(folder, "light_blurred.png"))
    h, w = light.shape
    # labels.png carries a legend strip below the image; a hit is any non-black label pixel.
    labels = np.asarray(Image.open(os.path.join(folder, "labels.png")).convert("RGB"), dtype=np.int32)[:h, :w]
    hit = labels.sum(axis=2) > 0
    if mm_per_px is None:
        mm_per_px = drawing_mm / max(w, h)
    px_area_mm2 = mm_per_px * mm_per_px
    n_hit = int(hit.sum())
    if n_hit == 0:
        raise SystemExit(f"{folder}: no hit pixels")

    # Flat shadow: light within one 8-bit step of its darkest level over the figure.
    darkest = int(light[hit].min())
    flat = int((light[hit] <= darkest + 1).sum())

    # Halo: |blurred - raw| > 0.1 (in 0..1 light; 8-bit values, so > 25.5 steps).
    diff = np.abs(blurred - light) / 255.0
    halo = hit & (diff > 0.1)
    return {
        "folder": folder,
        "size_px": [w, h],
        "mm_per_px": mm_per_px,
        "figure_px": n_hit,
        "darkest_light_8bit": darkest,
        "flat_shadow_fraction": flat / n_hit,
        "halo_area_mm2": float(halo.sum()) * px_area_mm2,
        "mean_abs_blur_shift": float(diff[hit].mean()),
        "light_levels_used": int(np.unique(light[hit]).size),
    }


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("dirs", nargs="+", help="folders written by --dump-buffers")
    ap.add_argument("--mm-per-px", type=float, default=None, help="page mm per G-buffer px")
    ap.add_argument("--drawing-mm", type=float, default=110.0, help="drawing area's longer side, mm (default 110)")
    ap.add_argument("--json", action="store_true", help="print JSON")
    a = ap.parse_args()
    results = [measure(d, a.mm_per_px, a.drawing_mm) for d in a.dirs]
    if a.json:
        json.dump(results, sys.stdout, indent=2)
        print()
        return
    for r in results:
        print(f"{r['folder']}: {r['size_px'][0]}x{r['size_px'][1]} px, {r['mm_per_px']:.5f} mm/px, "
              f"figure {r['figure_px']} px")
        print(f"  flat shadow (within 1/255 of darkest light {r['darkest_light_8bit']}): "
              f"{100 * r['flat_shadow_fraction']:.1f} %   (target <= 3 %)")
        print(f"  halo area (|blurred - raw| > 0.1): {r['halo_area_mm2']:.1f} mm^2   (target <= 10 mm^2)")
        print(f"  mean |blurred - raw| {r['mean_abs_blur_shift']:.4f}; light levels used {r['light_levels_used']}")


if __name__ == "__main__":
    main()
