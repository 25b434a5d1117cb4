#!/usr/bin/python3
"""Tone measures of issue 19, read from the buffers `siv render ... --dump-buffers DIR` writes and, for the
line and dot techniques, from the rasterised output (the PNG `siv render -o x.png` writes).

From the buffers alone:
  flat shadow: the share of the drawn figure (hit pixels) whose light lies within one 8-bit step of the
               darkest light level (a dead flat shadow plateau shows as a large share; the issue asks <= 3 %)
  halo area:   the page area, mm^2, where the blurred light differs from the unblurred by more than 0.1
               (the blur carrying tone across occlusions; the issue asks <= 10 mm^2)
  AO:          with ao.png (ambient occlusion on): the mean occlusion over the figure and the share of the
               figure it darkens by more than 0.1
With --render PNG (the same render's raster output, the page as the style has it):
  tile ink:    the page is cut into 2 mm tiles (--tile-mm); tiles lying wholly on the figure (>= 95 % hit
               pixels) are kept; a tile's ink is the mean of 1 - grey / 255 over its raster pixels, its
               darkness the mean of 1 - blurred light over its hit pixels. Reported: the 95th percentile of
               tile ink (the issue asks >= 0.7 for stipple, hatching and copperplate), the Spearman rank
               correlation of tile ink against darkness (>= 0.9), the mean ink of the highlight tiles (light
               >= --highlight, paper-white asks about 0), and the mean ink in ten darkness bins, with whether
               it never falls as the darkness grows (monotone in the light).

Usage: /usr/bin/python3 tools/tone_metrics.py DIR [--render PNG] [--page-mm 120] [--margin-mm 5]
       [--mm-per-px MM] [--drawing-mm 110] [--tile-mm 2] [--json]
The page scale defaults to the default preset's drawing area (120 mm page, 5 mm margins: 110 mm over the
G-buffer's longer side). Needs numpy and PIL (Debian's /usr/bin/python3 has them).
"""
import argparse
import json
import os
import sys

import numpy as np
from PIL import Image

Image.MAX_IMAGE_PIXELS = None


def load_grey(path):
    return np.asarray(Image.open(path).convert("L"), dtype=np.int32)


def ranks(a):
    """Ranks 1..n with ties given their mean rank."""
    order = np.argsort(a, kind="mergesort")
    r = np.empty(len(a), dtype=np.float64)
    sorted_a = a[order]
    i = 0
    while i < len(a):
        j = i
        while j + 1 < len(a) and sorted_a[j + 1] == sorted_a[i]:
            j += 1
        r[order[i:j + 1]] = 0.5 * (i + j) + 1
        i = j + 1
    return r


def spearman(a, b):
    ra, rb = ranks(np.asarray(a, float)), ranks(np.asarray(b, float))
    ra -= ra.mean()
    rb -= rb.mean()
    den = np.sqrt((ra * ra).sum() * (rb * rb).sum())
    return float((ra * rb).sum() / den) if den > 0 else float("nan")


def tile_measures(render_png, hit, light01, page_mm, margin_mm, tile_mm, highlight):
    """Tile ink against darkness on the page (see the module's doc)."""
    h, w = hit.shape
    ink = 1.0 - load_grey(render_png) / 255.0
    png_h, png_w = ink.shape
    px_per_mm_x, px_per_mm_y = png_w / page_mm[0], png_h / page_mm[1]
    # The image fitted inside the drawing area, centred, aspect kept (illustrate's page_from_image).
    area_w, area_h = page_mm[0] - 2 * margin_mm, page_mm[1] - 2 * margin_mm
    mm_per_px = min(area_w / w, area_h / h)
    x0_mm = margin_mm + 0.5 * (area_w - w * mm_per_px)
    y0_mm = margin_mm + 0.5 * (area_h - h * mm_per_px)
    tiles_x, tiles_y = int(w * mm_per_px / tile_mm), int(h * mm_per_px / tile_mm)
    rows = []
    for ty in range(tiles_y):
        for tx in range(tiles_x):
            gx0, gx1 = int(round(tx * tile_mm / mm_per_px)), int(round((tx + 1) * tile_mm / mm_per_px))
            gy0, gy1 = int(round(ty * tile_mm / mm_per_px)), int(round((ty + 1) * tile_mm / mm_per_px))
            tile_hit = hit[gy0:gy1, gx0:gx1]
            if tile_hit.size == 0 or tile_hit.mean() < 0.95:
                continue
            darkness = float(1.0 - light01[gy0:gy1, gx0:gx1][tile_hit].mean())
            px0 = int(round((x0_mm + tx * tile_mm) * px_per_mm_x))
            px1 = int(round((x0_mm + (tx + 1) * tile_mm) * px_per_mm_x))
            py0 = int(round((y0_mm + ty * tile_mm) * px_per_mm_y))
            py1 = int(round((y0_mm + (ty + 1) * tile_mm) * px_per_mm_y))
            rows.append((darkness, float(ink[py0:py1, px0:px1].mean())))
    if len(rows) < 10:
        raise SystemExit(f"{render_png}: only {len(rows)} tiles lie on the figure")
    d = np.array([r[0] for r in rows])
    k = np.array([r[1] for r in rows])
    bins = []
    edges = np.quantile(d, np.linspace(0, 1, 11))
    for i in range(10):
        sel = (d >= edges[i]) & ((d < edges[i + 1]) if i < 9 else (d <= edges[i + 1]))
        if sel.any():
            bins.append([float(d[sel].mean()), float(k[sel].mean())])
    bin_ink = [b[1] for b in bins]
    highlight_sel = d <= 1.0 - highlight
    return {
        "tiles": len(rows),
        "tile_mm": tile_mm,
        "ink_p95": float(np.percentile(k, 95)),
        "ink_max_tile": float(k.max()),
        "spearman_ink_darkness": spearman(k, d),
        "highlight_light": highlight,
        "highlight_tiles": int(highlight_sel.sum()),
        "highlight_ink_mean": float(k[highlight_sel].mean()) if highlight_sel.any() else None,
        "ink_by_darkness_decile": bins,
        "ink_monotone_in_darkness": bool(all(b2 >= b1 - 0.01 for b1, b2 in zip(bin_ink, bin_ink[1:]))),
    }


def measure(folder, mm_per_px=None, drawing_mm=110.0, render=None, page_mm=(120.0, 120.0), margin_mm=5.0,
            tile_mm=2.0, highlight=0.9):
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
    out = {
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
    ao_path = os.path.join(folder, "ao.png")
    if os.path.exists(ao_path):
        occlusion = 1.0 - load_grey(ao_path)[:h, :w] / 255.0  # ao.png: white = open, darker = occluded
        out["ao_mean_occlusion"] = float(occlusion[hit].mean())
        out["ao_share_above_0.1"] = float((occlusion[hit] > 0.1).mean())
    if render:
        out["render"] = render
        out.update(tile_measures(render, hit, blurred / 255.0, page_mm, margin_mm, tile_mm, highlight))
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("dirs", nargs="+", help="folders written by --dump-buffers")
    ap.add_argument("--render", action="append", default=None,
                    help="the same render's PNG output (once per folder, in order): tile ink measures")
    ap.add_argument("--page-mm", type=float, nargs=2, default=(120.0, 120.0), help="page width and height, mm")
    ap.add_argument("--margin-mm", type=float, default=5.0, help="page margin, mm (default 5)")
    ap.add_argument("--tile-mm", type=float, default=2.0, help="tile side on the page, mm (default 2)")
    ap.add_argument("--highlight", type=float, default=0.9, help="highlight tiles: mean light >= this (0.9)")
    ap.add_argument("--mm-per-px", type=float, default=None, help="page mm per G-buffer px")
    ap.add_argument("--drawing-mm", type=float, default=110.0, help="drawing area's longer side, mm (default 110)")
    ap.add_argument("--json", action="store_true", help="print JSON")
    a = ap.parse_args()
    renders = a.render or []
    if renders and len(renders) != len(a.dirs):
        raise SystemExit("give one --render per folder")
    results = [measure(d, a.mm_per_px, a.drawing_mm, renders[i] if renders else None, tuple(a.page_mm),
                       a.margin_mm, a.tile_mm, a.highlight) for i, d in enumerate(a.dirs)]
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
        if "ao_mean_occlusion" in r:
            print(f"  AO: mean occlusion {r['ao_mean_occlusion']:.3f}, figure darkened > 0.1: "
                  f"{100 * r['ao_share_above_0.1']:.1f} %")
        if "render" in r:
            print(f"  {r['render']}: {r['tiles']} tiles of {r['tile_mm']} mm on the figure")
            print(f"    ink p95 {r['ink_p95']:.3f} (target >= 0.7), darkest tile {r['ink_max_tile']:.3f}")
            print(f"    Spearman(tile ink, darkness) {r['spearman_ink_darkness']:.3f} (target >= 0.9)")
            hl = r["highlight_ink_mean"]
            print(f"    highlight tiles (light >= {r['highlight_light']}): {r['highlight_tiles']}, mean ink "
                  + ("-" if hl is None else f"{hl:.3f}"))
            print("    ink by darkness decile: " + " ".join(f"{b[1]:.2f}" for b in r["ink_by_darkness_decile"])
                  + ("  (monotone)" if r["ink_monotone_in_darkness"] else "  (NOT monotone)"))


if __name__ == "__main__":
    main()
