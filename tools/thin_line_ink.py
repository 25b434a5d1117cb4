#!/usr/bin/python3
"""How PDF clients rasterise thin lines (issue 18): ink of a page of parallel 37-degree lines, 1 mm apart, written
as a hand-made PDF (no Cairo), rasterised by poppler (pdftoppm) and MuPDF (mutool) at one resolution, against the
exact coverage (width / spacing). Stroked and filled lines give the same figures, so what it shows is the
client's rasteriser, not how SIV writes its files.

Usage: tools/thin_line_ink.py [--dpi 300] [--widths 0.15,0.3,0.6,1.0]
Result on Debian 12 (poppler 22.02, MuPDF 1.21) at 300 dpi: poppler draws every line about 0.036 pt wider
(+25 % at 0.15 pt, +12 % at 0.3 pt, +6 % at 0.6 pt, +3.5 % at 1 pt); mutool is within 0.4 % of exact.
"""
import argparse, math, os, subprocess, tempfile
import numpy as np
from PIL import Image


def write_pdf(content, path):
    objs = ["<< /Type /Catalog /Pages 2 0 R >>", "<< /Type /Pages /Kids [3 0 R] /Count 1 >>",
            "<< /Type /Page /Parent 2 0 R /MediaBox [0 0 300 300] /Contents 4 0 R >>",
            "<< /Length %d >>\nstream\n%s\nendstream" % (len(content), content)]
    out, offs = "%PDF-1.4\n", []
    for i, o in enumerate(objs):
        offs.append(len(out))
        out += "%d 0 obj\n%s\nendobj\n" % (i + 1, o)
    xref = len(out)
    out += "xref\n0 %d\n0000000000 65535 f \n" % (len(objs) + 1) + "".join("%010d 00000 n \n" % o for o in offs)
    out += "trailer\n<< /Size %d /Root 1 0 R >>\nstartxref\n%d\n%%%%EOF\n" % (len(objs) + 1, xref)
    with open(path, "w") as f:
        f.write(out)


def lines_pdf(width_pt, path, spacing_pt=72 / 25.4):
    ops = ["0 g 0 G %g w" % width_pt]
    a = math.radians(37)
    d, n = (math.cos(a), math.sin(a)), (-math.sin(a), math.cos(a))
    for k in range(-80, 80):
        c = k * spacing_pt
        p0 = (150 + n[0] * c - d[0] * 200, 150 + n[1] * c - d[1] * 200)
        p1 = (150 + n[0] * c + d[0] * 200, 150 + n[1] * c + d[1] * 200)
        ops.append("%.3f %.3f m %.3f %.3f l S" % (p0 + p1))
    write_pdf("\n".join(ops), path)
    return width_pt / spacing_pt


def ink(path):
    return float(np.mean(1 - np.asarray(Image.open(path).convert("L"), dtype=np.float64) / 255))


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--dpi", type=int, default=300)
    ap.add_argument("--widths", default="0.15,0.3,0.6,1.0")
    a = ap.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        pdf, pp, mp = (os.path.join(tmp, n) for n in ("lines.pdf", "poppler", "mupdf.pgm"))
        for w in (float(x) for x in a.widths.split(",")):
            exact = lines_pdf(w, pdf)
            subprocess.run(["pdftoppm", "-r", str(a.dpi), "-gray", "-singlefile", pdf, pp], check=True)
            subprocess.run(["mutool", "draw", "-q", "-r", str(a.dpi), "-c", "gray", "-o", mp, pdf], check=True,
                           stderr=subprocess.DEVNULL)
            print("%.2f pt lines at %d dpi: poppler %.3f x exact, mutool %.3f x exact"
                  % (w, a.dpi, ink(pp + ".pgm") / exact, ink(mp) / exact))


if __name__ == "__main__":
    main()
