#!/usr/bin/python3
"""Line metrics of an outline drawing (issue 17), measured on the page as a reader sees it.

Reads a PDF (rasterised here with `pdftoppm -r DPI -gray`) or an already rasterised grey PGM/PNG, and prints:
  pieces         connected ink components (8-connected, ink = grey < 128) and how many are shorter than 1 and
                 2 mm; a piece's length is max(bounding-box diagonal, skeleton pixels x pixel size)
  small_loops    pieces under 3 mm across (bounding-box diagonal) that enclose paper: tiny closed contours
  near_misses    line ends (skeleton end points) whose stroke end lies within 0.4 mm (edge to edge: distance to
                 the other piece's ink minus the end's own half width) of another piece that it does not touch
  silhouette     the outer edge of the ink against the outer paper (the paper reached from the page border),
                 traced sub-pixel by marching squares on the grey image, resampled every 10 um and smoothed along
                 itself with a Gaussian of sigma = 1 mm (arc length, closed): rms of the normal deviation from
                 that smoothed course over oblique stretches (smoothed tangent 20..70 degrees from the page axes:
                 the slices of an axial CT run horizontally in anterior and lateral views, in runs of at least 5 mm
                 whose smoothed course bends at a radius over 8 mm, so real corners do not count) and over all of
                 it. The smoothed course is 2 G p - G G p (Tukey's twicing of the sigma = 1 mm Gaussian G), which
                 removes the plain Gaussian's shrinkage of sigma^2 curvature / 2 (25 um at a 20 mm radius, a floor
                 under any real line); `rms_plain_oblique_um` is the same against the plain Gaussian, and
                 `plain_floor_oblique_um` what a lump-free line of the same course would score there
  width_ratio    the silhouette stroke's width (inward from its outer edge to the paper, every 0.1 mm along it)
                 over the median width of every other line (2 x erosion depth on the skeleton): median, 5th
                 percentile and minimum along the silhouette

Usage: tools/line_metrics.py FILE.pdf|FILE.pgm|FILE.png [--dpi 600] [--json] [--seal-bottom]
  --dpi  the rasterisation resolution (for a PDF: passed to pdftoppm; for an image: what it was made at)
  --json print one JSON object instead of text
  --seal-bottom  the figure is open at the bottom, where the volume's end cuts it and the lines stop (cut style
         "none"): for the silhouette figures only, a seal is drawn along the ink's lowest row and down from each
         column's lowest ink in the 3 mm above it, so the outer paper does not flood the figure; the silhouette
         within those 3 mm is not measured
Examples (the issue's figures):
  siv render --session demo/cranium.session.json --style outline --view anterior --size 2048 -o a.pdf
  tools/line_metrics.py a.pdf --dpi 600      # pieces, loops, gaps
  tools/line_metrics.py a.pdf --dpi 1200     # silhouette rms, width ratio
Needs numpy and PIL (/usr/bin/python3 on Debian). Deterministic: the same file gives the same figures.
"""
import argparse
import json
import math
import os
import subprocess
import sys
import tempfile

import numpy as np
from PIL import Image


def load(path, dpi):
    if path.lower().endswith(".pdf"):
        with tempfile.TemporaryDirectory() as tmp:
            out = os.path.join(tmp, "page.pgm")
            with open(out, "wb") as f:
                subprocess.run(["pdftoppm", "-r", str(dpi), "-gray", "-singlefile", path], stdout=f, check=True)
            return np.asarray(Image.open(out).convert("L"), dtype=np.uint8)
    return np.asarray(Image.open(path).convert("L"), dtype=np.uint8)


# Connected components by runs: each row's runs of True, unioned with the overlapping runs of the row above.
def label_runs(mask, eight):
    h, w = mask.shape
    padded = np.zeros((h, w + 2), dtype=np.int8)
    padded[:, 1:-1] = mask
    d = np.diff(padded, axis=1)
    ys_s, xs_s = np.nonzero(d == 1)
    ys_e, xs_e = np.nonzero(d == -1)
    order_s = np.lexsort((xs_s, ys_s))
    order_e = np.lexsort((xs_e, ys_e))
    ry, rs, re = ys_s[order_s], xs_s[order_s], xs_e[order_e]  # run [rs, re) in row ry
    n = len(ry)
    parent = list(range(n))

    def find(a):
        while parent[a] != a:
            parent[a] = parent[parent[a]]
            a = parent[a]
        return a

    row_first = np.searchsorted(ry, np.arange(h + 1))
    slack = 1 if eight else 0
    for y in range(1, h):
        a0, a1 = row_first[y - 1], row_first[y]
        b0, b1 = row_first[y], row_first[y + 1]
        i, j = a0, b0
        while i < a1 and j < b1:
            if rs[i] < re[j] + slack and rs[j] < re[i] + slack:
                pa, pb = find(i), find(j)
                if pa != pb:
                    parent[max(pa, pb)] = min(pa, pb)
            if re[i] < re[j]:
                i += 1
            else:
                j += 1
    roots = np.array([find(k) for k in range(n)], dtype=np.int64)
    _, comp = np.unique(roots, return_inverse=True)
    return ry, rs, re, comp


def label_image(shape, runs):
    ry, rs, re, comp = runs
    img = np.zeros(shape, dtype=np.int32)
    for y, s, e, c in zip(ry.tolist(), rs.tolist(), re.tolist(), comp.tolist()):
        img[y, s:e] = c + 1
    return img


# Zhang-Suen thinning, vectorised.
def skeleton(mask):
    img = np.pad(mask.astype(np.uint8), 1)
    while True:
        changed = False
        for step in range(2):
            p = img
            n = [p[:-2, 1:-1], p[:-2, 2:], p[1:-1, 2:], p[2:, 2:], p[2:, 1:-1], p[2:, :-2], p[1:-1, :-2], p[:-2, :-2]]
            c = p[1:-1, 1:-1]
            b = sum(x.astype(np.int32) for x in n)
            a = sum(((n[k] == 0) & (n[(k + 1) % 8] == 1)).astype(np.int32) for k in range(8))
            if step == 0:
                m1 = (n[0] * n[2] * n[4]) == 0
                m2 = (n[2] * n[4] * n[6]) == 0
            else:
                m1 = (n[0] * n[2] * n[6]) == 0
                m2 = (n[0] * n[4] * n[6]) == 0
            rem = (c == 1) & (b >= 2) & (b <= 6) & (a == 1) & m1 & m2
            if rem.any():
                changed = True
                img[1:-1, 1:-1][rem] = 0
        if not changed:
            return img[1:-1, 1:-1].astype(bool)


def neighbours(mask):
    p = np.pad(mask.astype(np.int32), 1)
    return sum(p[1 + dy:p.shape[0] - 1 + dy, 1 + dx:p.shape[1] - 1 + dx]
               for dy in (-1, 0, 1) for dx in (-1, 0, 1) if dy or dx)


# Erosion depth (octagonal: alternating 4- and 8-neighbourhood), in px: a pixel's distance to the paper.
def erosion_depth(mask):
    depth = np.zeros(mask.shape, dtype=np.float32)
    cur = mask.copy()
    k = 0
    while cur.any():
        depth[cur] += 1
        p = np.pad(cur, 1)
        nxt = cur & p[:-2, 1:-1] & p[2:, 1:-1] & p[1:-1, :-2] & p[1:-1, 2:]
        if k % 2:
            nxt &= p[:-2, :-2] & p[:-2, 2:] & p[2:, :-2] & p[2:, 2:]
        cur = nxt
        k += 1
    return depth


def gauss_circular(v, sigma_samples):
    r = int(math.ceil(4 * sigma_samples))
    k = np.exp(-0.5 * (np.arange(-r, r + 1) / sigma_samples) ** 2)
    k /= k.sum()
    n = len(v)
    reps = (r // n) + 1
    ext = np.tile(v, 2 * reps + 1)
    full = np.convolve(ext, k, mode="same")
    return full[reps * n:(reps + 1) * n]


# The outer edge: marching squares at grey 128 on the image where every pixel not of the outer paper that is not
# next to it reads as ink; the longest closed contour, in px.
def outer_contour(grey, outer):
    f = grey.astype(np.float64)
    near = outer.copy()
    for dy in (-1, 0, 1):
        for dx in (-1, 0, 1):
            near |= np.roll(np.roll(outer, dy, 0), dx, 1)
    f = np.where(near, f, 0.0)
    f = np.pad(f, 1, constant_values=255.0)
    inside = f < 128  # ink
    h, w = inside.shape
    # Edge crossings, keyed by edge id: horizontal edges (y, x)-(y, x+1), vertical (y, x)-(y+1, x).
    hx = np.nonzero(inside[:, :-1] != inside[:, 1:])
    vx = np.nonzero(inside[:-1, :] != inside[1:, :])
    pts = {}
    for y, x in zip(*hx):
        a, b = f[y, x], f[y, x + 1]
        pts[("h", y, x)] = (x + (128 - a) / (b - a), y)
    for y, x in zip(*vx):
        a, b = f[y, x], f[y + 1, x]
        pts[("v", y, x)] = (x, y + (128 - a) / (b - a))
    # Cells: link the crossings on each cell's edges (saddles split by the cell mean).
    adj = {}
    ys, xs = np.nonzero((inside[:-1, :-1] != inside[:-1, 1:]) | (inside[:-1, :-1] != inside[1:, :-1]) |
                        (inside[1:, 1:] != inside[:-1, 1:]) | (inside[1:, 1:] != inside[1:, :-1]))
    for y, x in zip(ys.tolist(), xs.tolist()):
        e = [k for k in (("h", y, x), ("v", y, x + 1), ("h", y + 1, x), ("v", y, x)) if k in pts]
        if len(e) == 2:
            pairs = [(e[0], e[1])]
        elif len(e) == 4:
            mean_in = (f[y, x] + f[y, x + 1] + f[y + 1, x] + f[y + 1, x + 1]) / 4 < 128
            tl_in = inside[y, x]
            if tl_in == mean_in:  # the top-left corner joins the bottom-right: cut off the other two corners
                pairs = [(e[0], e[1]), (e[2], e[3])]
            else:
                pairs = [(e[3], e[0]), (e[1], e[2])]
        else:
            continue
        for a, b in pairs:
            adj.setdefault(a, []).append(b)
            adj.setdefault(b, []).append(a)
    seen, best = set(), []
    for start in sorted(adj):
        if start in seen:
            continue
        loop, prev, cur = [start], None, start
        seen.add(start)
        while True:
            nxt = [q for q in adj[cur] if q != prev and q not in seen]
            if not nxt:
                break
            prev, cur = cur, nxt[0]
            seen.add(cur)
            loop.append(cur)
        if len(loop) > len(best):
            best = loop
    return np.array([pts[k] for k in best], dtype=np.float64) - 1.0  # undo the padding


def resample_closed(p, step):
    q = np.vstack([p, p[:1]])
    seg = np.linalg.norm(np.diff(q, axis=0), axis=1)
    s = np.concatenate([[0], np.cumsum(seg)])
    total = s[-1]
    t = np.arange(0, total, step)
    return np.stack([np.interp(t, s, q[:, 0]), np.interp(t, s, q[:, 1])], axis=1)


def seal_bottom(ink, mm_px, band_mm=3.0):
    """The ink closed along its lowest row (see --seal-bottom), and the top row of the unmeasured band."""
    ys, xs = np.nonzero(ink)
    yb, x0, x1 = int(ys.max()), int(xs.min()), int(xs.max())
    top = max(0, yb - int(round(band_mm / mm_px)))
    sealed = ink.copy()
    sealed[max(0, yb - 1):yb + 1, x0:x1 + 1] = True
    band = ink[top:yb + 1, x0:x1 + 1]
    has = band.any(axis=0)
    lowest = top + (band.shape[0] - 1 - np.argmax(band[::-1, :], axis=0))
    rows = np.arange(ink.shape[0])[:, None]
    cols = (rows >= lowest[None, :]) & (rows <= yb) & has[None, :]
    sealed[:, x0:x1 + 1] |= cols
    return sealed, top


def silhouette_metrics(grey, ink, outer, mm_px, sigma_mm=1.0, unmeasured_from_row=None):
    c = outer_contour(grey, outer)
    if len(c) < 10:
        return None
    step_px = 0.01 / mm_px
    p = resample_closed(c, step_px)
    sig = sigma_mm / 0.01
    g1 = np.stack([gauss_circular(p[:, 0], sig), gauss_circular(p[:, 1], sig)], axis=1)
    g2 = np.stack([gauss_circular(g1[:, 0], sig), gauss_circular(g1[:, 1], sig)], axis=1)
    ps = 2 * g1 - g2  # the smoothed course without the Gaussian's shrinkage (sigma^2 curvature / 2): twicing
    t = np.gradient(np.vstack([ps[-2:], ps, ps[:2]]), axis=0)[2:-2]
    t /= np.linalg.norm(t, axis=1, keepdims=True) + 1e-12
    nrm = np.stack([-t[:, 1], t[:, 0]], axis=1)
    dev_mm = np.sum((p - ps) * nrm, axis=1) * mm_px
    dev_plain_mm = np.sum((p - g1) * nrm, axis=1) * mm_px
    # What a line without lumps would score against the plain Gaussian: the twiced course measured the same way.
    f1 = np.stack([gauss_circular(ps[:, 0], sig), gauss_circular(ps[:, 1], sig)], axis=1)
    floor_mm = np.sum((ps - f1) * nrm, axis=1) * mm_px
    ang = np.degrees(np.arctan2(np.abs(t[:, 1]), np.abs(t[:, 0])))  # 0 = horizontal, 90 = vertical
    # Stretches: runs at least 5 mm long where the smoothed course is oblique and gently curved (radius over
    # 8 mm, so real features such as a jaw's angle or the corner where the silhouette meets a cut face, which
    # the 1 mm smoothing rounds, are not counted; lumps of 2-4 mm and 70 um bend it to a radius of ~30 mm).
    d1 = np.gradient(np.vstack([ps[-2:], ps, ps[:2]]), axis=0)
    d2 = np.gradient(d1, axis=0)[2:-2]
    d1 = d1[2:-2]
    curv = np.abs(d1[:, 0] * d2[:, 1] - d1[:, 1] * d2[:, 0]) / (np.linalg.norm(d1, axis=1) ** 3 + 1e-12) / mm_px
    gentle = curv < 1 / 8.0
    oblique = (ang >= 20) & (ang <= 70)
    # Exclude the page border and cut faces: samples on the image frame.
    h, w = grey.shape
    inner = (p[:, 0] > 3) & (p[:, 0] < w - 4) & (p[:, 1] > 3) & (p[:, 1] < h - 4)
    if unmeasured_from_row is not None:
        inner &= p[:, 1] < unmeasured_from_row
    ok = oblique & inner & gentle
    sel = np.zeros_like(ok)
    k = 0
    n_p = len(ok)
    while k < n_p:
        if not ok[k]:
            k += 1
            continue
        j = k
        while j < n_p and ok[j]:
            j += 1
        if (j - k) * 0.01 >= 5.0:
            sel[k:j] = True
        k = j

    def rms(v):
        return float(np.sqrt(np.mean(v ** 2))) * 1000 if len(v) else float("nan")

    # Widths: inward along the normal from the outer edge until the grey is paper again, every 0.1 mm.
    area_sign = np.sign(np.sum(p[:, 0] * np.roll(p[:, 1], -1) - np.roll(p[:, 0], -1) * p[:, 1]))
    widths = []
    for k in range(0, len(p), 10):
        # inward = towards the ink: try both normal directions, take the one that starts in ink
        if not inner[k]:
            continue
        for sgn in (1.0, -1.0):
            d = nrm[k] * sgn
            q0 = p[k] + d * 1.5
            x0, y0 = int(q0[0]), int(q0[1])
            if 0 <= x0 < w and 0 <= y0 < h and ink[y0, x0]:
                break
        else:
            continue
        run = 0.0
        for i in range(4, int(4.0 / mm_px)):
            q = p[k] + d * (i * 0.5)
            x, y = int(q[0]), int(q[1])
            if not (0 <= x < w and 0 <= y < h):
                break
            if grey[y, x] >= 128:
                run = i * 0.5
                break
        if run > 0:
            widths.append(run * mm_px)
    return {
        "length_mm": float(len(p) * 0.01),
        "oblique_fraction": float(np.mean(sel)),
        "oblique_stretches_mm": float(np.sum(sel) * 0.01),
        "rms_oblique_um": rms(dev_mm[sel]),
        "rms_all_um": rms(dev_mm[inner]),
        "rms_plain_oblique_um": rms(dev_plain_mm[sel]),
        "plain_floor_oblique_um": rms(floor_mm[sel]),
        "over_25um_oblique_fraction": float(np.mean(np.abs(dev_mm[sel]) > 0.025)) if sel.any() else float("nan"),
        "widths_mm": np.array(widths),
    }, area_sign


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("file")
    ap.add_argument("--dpi", type=float, default=600)
    ap.add_argument("--json", action="store_true")
    ap.add_argument("--seal-bottom", action="store_true")
    a = ap.parse_args()
    grey = load(a.file, int(a.dpi))
    mm_px = 25.4 / a.dpi
    ink = grey < 128
    h, w = grey.shape

    # Pieces.
    runs = label_runs(ink, eight=True)
    labels = label_image(ink.shape, runs)
    n = int(labels.max())
    ry, rs, re, comp = runs
    bx0 = np.full(n, w); bx1 = np.full(n, -1); by0 = np.full(n, h); by1 = np.full(n, -1)
    np.minimum.at(bx0, comp, rs); np.maximum.at(bx1, comp, re); np.minimum.at(by0, comp, ry); np.maximum.at(by1, comp, ry + 1)
    extent_mm = np.hypot(bx1 - bx0, by1 - by0) * mm_px
    skel = skeleton(ink)
    skel_count = np.bincount(labels[skel], minlength=n + 1)[1:]
    length_mm = np.maximum(extent_mm, skel_count * mm_px)

    # Paper: the outer paper reaches the page border; the rest are holes enclosed by ink.
    paper = label_runs(~ink, eight=False)
    plabels = label_image(ink.shape, paper)
    border = np.unique(np.concatenate([plabels[0], plabels[-1], plabels[:, 0], plabels[:, -1]]))
    border = border[border > 0]
    outer = np.isin(plabels, border)
    # The ink piece enclosing each hole: the ink just left of the hole's first run.
    pry, prs, pre, pcomp = paper
    has_hole = np.zeros(n + 1, dtype=bool)
    border_set = set((border - 1).tolist())
    first = {}
    for y, s, c in zip(pry.tolist(), prs.tolist(), pcomp.tolist()):
        if c not in border_set and c not in first and s > 0:
            first[c] = labels[y, s - 1]
    for c, l in first.items():
        has_hole[l] = True
    small_loops = int(np.sum(has_hole[1:] & (extent_mm < 3.0)))

    # Near misses: skeleton end points near another piece's ink.
    ends = skel & (neighbours(skel) == 1)
    eys, exs = np.nonzero(ends)
    gap_mm = 0.4
    r = int(math.ceil((gap_mm + 1.0) / mm_px))
    near_misses = 0
    for y, x in zip(eys.tolist(), exs.tolist()):
        own = labels[y, x]
        y0, y1, x0, x1 = max(0, y - r), min(h, y + r + 1), max(0, x - r), min(w, x + r + 1)
        win = labels[y0:y1, x0:x1]
        yy, xx = np.mgrid[y0:y1, x0:x1]
        dist = np.hypot(yy - y, xx - x)
        other = (win > 0) & (win != own)
        if not other.any():
            continue
        half = dist[win == 0].min() if (win == 0).any() else 0.0
        if (dist[other].min() - half) * mm_px < gap_mm:
            near_misses += 1

    out = {
        "file": a.file, "dpi": a.dpi,
        "pieces": n,
        "pieces_under_1mm": int(np.sum(length_mm < 1.0)),
        "pieces_under_2mm": int(np.sum(length_mm < 2.0)),
        "small_loops_under_3mm": small_loops,
        "line_ends": int(len(eys)),
        "near_misses_under_0.4mm": near_misses,
    }
    # The silhouette figures, on the sealed figure where it is open at a cut.
    sil_grey, sil_ink, sil_outer, unmeasured = grey, ink, outer, None
    if a.seal_bottom and ink.any():
        sil_ink, unmeasured = seal_bottom(ink, mm_px)
        sil_grey = np.where(sil_ink & ~ink, 0, grey).astype(np.uint8)
        sp = label_runs(~sil_ink, eight=False)
        spl = label_image(ink.shape, sp)
        sb = np.unique(np.concatenate([spl[0], spl[-1], spl[:, 0], spl[:, -1]]))
        sil_outer = np.isin(spl, sb[sb > 0])
    sm = silhouette_metrics(sil_grey, sil_ink, sil_outer, mm_px, unmeasured_from_row=unmeasured)
    if sm:
        s, _ = sm
        widths = s.pop("widths_mm")
        out["silhouette"] = s
        # Other lines: skeleton pixels farther than the silhouette's width from the outer paper.
        depth = erosion_depth(ink)
        sil_band = np.zeros_like(ink)
        band = int(math.ceil((np.median(widths) if len(widths) else 0.5) / mm_px)) + 2
        o = sil_outer.copy()
        for _ in range(band):
            p = np.pad(o, 1)
            o = o | p[:-2, 1:-1] | p[2:, 1:-1] | p[1:-1, :-2] | p[1:-1, 2:]
        inner_skel = skel & ~o
        inner_w = (2 * depth[inner_skel] - 1) * mm_px
        if len(inner_w) and len(widths):
            med = float(np.median(inner_w))
            out["width"] = {
                "silhouette_median_mm": float(np.median(widths)),
                "inner_lines_median_mm": med,
                "ratio_median": float(np.median(widths) / med),
                "ratio_p5": float(np.percentile(widths, 5) / med),
                "ratio_min": float(np.min(widths) / med),
            }
    if a.json:
        print(json.dumps(out, indent=1))
    else:
        for k, v in out.items():
            if isinstance(v, dict):
                print(f"{k}:")
                for kk, vv in v.items():
                    print(f"  {kk}: {vv:.3f}" if isinstance(vv, float) else f"  {kk}: {vv}")
            else:
                print(f"{k}: {v}")


if __name__ == "__main__":
    main()
