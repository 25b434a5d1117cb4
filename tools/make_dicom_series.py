#!/usr/bin/python3
"""Writes DICOM test fixtures with pydicom (issue 22). Run with Debian's /usr/bin/python3 (pydicom, numpy).

  make_dicom_series.py sample NRRD OUTDIR    the sample CT as a CT series in OUTDIR: shuffled file names,
                                             unsigned 12-bit storage with a RescaleIntercept, files written
                                             from the last slice to the first, InstanceNumber misleading,
                                             and a three-image localizer series (mixed orientations) beside it
  make_dicom_series.py small OUTDIR          a 6 x 5 x 4 CT series (values known from their place), the base
                                             of the bad inputs
  make_dicom_series.py bad KIND OUTDIR       the small series with one defect: missing-position,
                                             malformed-position, malformed-orientation, mixed-sizes,
                                             mixed-orientations, duplicate-position, colour, truncated,
                                             uneven, tilt, missing-spacing
  make_dicom_series.py enhanced OUTFILE      an enhanced CT multi-frame file (functional groups), frames out
                                             of position order
  make_dicom_series.py pixels DICOM...       prints, for each file, a JSON line with pydicom's view: rescaled
                                             pixel array (frames, rows, columns), positions, orientation,
                                             spacing (the tests compare SIV with it)

Deterministic: UIDs derive from fixed roots, the shuffle from a fixed seed.
"""
import gzip
import json
import os
import random
import re
import sys

import numpy as np
import pydicom
from pydicom.dataset import Dataset, FileDataset, FileMetaDataset
from pydicom.sequence import Sequence
from pydicom.uid import ExplicitVRLittleEndian

CT_STORAGE = "1.2.840.10008.5.1.4.1.1.2"
ENHANCED_CT_STORAGE = "1.2.840.10008.5.1.4.1.1.2.1"
ROOT = "1.2.826.0.1.3680043.10.1022."  # a fixed test root; not a registered organisation's


def read_nrrd(path):
    """The sample CT: (array z, y, x), spacing directions (3 x 3, rows = axes), origin."""
    with open(path, "rb") as f:
        data = f.read()
    end = data.index(b"\n\n")
    fields = {}
    for line in data[:end].decode("latin-1").splitlines()[1:]:
        if line.startswith("#") or ":" not in line:
            continue
        key, value = line.split(":", 1)
        fields[key.strip()] = value.strip().lstrip("=").strip()
    sizes = [int(s) for s in fields["sizes"].split()]
    body = data[end + 2:]
    if fields.get("encoding") == "gzip":
        body = gzip.decompress(body)
    dtype = {"short": "<i2", "int16": "<i2", "unsigned short": "<u2"}[fields["type"]]
    arr = np.frombuffer(body, dtype=dtype).reshape(sizes[2], sizes[1], sizes[0])
    dirs = [[float(v) for v in m.split(",")] for m in re.findall(r"\(([^)]*)\)", fields["space directions"])]
    origin = [float(v) for v in re.findall(r"\(([^)]*)\)", fields["space origin"])[0].split(",")]
    return arr, np.array(dirs), np.array(origin)


def new_file(path, sop_class, sop_uid):
    meta = FileMetaDataset()
    meta.MediaStorageSOPClassUID = sop_class
    meta.MediaStorageSOPInstanceUID = sop_uid
    meta.TransferSyntaxUID = ExplicitVRLittleEndian
    meta.ImplementationClassUID = ROOT + "0"
    ds = FileDataset(path, {}, file_meta=meta, preamble=b"\0" * 128)
    ds.is_little_endian = True
    ds.is_implicit_VR = False
    ds.SOPClassUID = sop_class
    ds.SOPInstanceUID = sop_uid
    ds.StudyInstanceUID = ROOT + "1"
    ds.PatientName = "Test^Phantom"
    ds.PatientID = "SIV-22"
    ds.Modality = "CT"
    return ds


def ds_text(v):
    """A DS value with at most 16 characters."""
    s = "%.10g" % v
    while len(s) > 16:
        s = "%.*g" % (len(s) - 7, v)
    return s


def set_image(ds, pixels, stored_bits, signed):
    ds.SamplesPerPixel = 1
    ds.PhotometricInterpretation = "MONOCHROME2"
    ds.Rows, ds.Columns = pixels.shape[-2], pixels.shape[-1]
    ds.BitsAllocated = 16
    ds.BitsStored = stored_bits
    ds.HighBit = stored_bits - 1
    ds.PixelRepresentation = 1 if signed else 0
    ds.PixelData = pixels.astype("<i2" if signed else "<u2").tobytes()


def write_slice(path, series, number, index, pixels, position, orientation, spacing, intercept, stored_bits=12,
                signed=False, description="", instance=None):
    ds = new_file(path, CT_STORAGE, "%s%d.%d" % (series, number, index))
    ds.SeriesInstanceUID = series
    ds.SeriesNumber = number
    ds.SeriesDescription = description
    ds.InstanceNumber = instance if instance is not None else index + 1
    ds.ImagePositionPatient = [ds_text(v) for v in position]
    ds.ImageOrientationPatient = [ds_text(v) for v in orientation]
    ds.PixelSpacing = [ds_text(spacing[1]), ds_text(spacing[0])]  # row spacing (y) first
    ds.SliceThickness = ds_text(spacing[2]) if len(spacing) > 2 else "1"
    ds.RescaleIntercept = ds_text(intercept)
    ds.RescaleSlope = "1"
    ds.RescaleType = "HU"
    set_image(ds, pixels, stored_bits, signed)
    ds.save_as(path, write_like_original=False)
    return ds


def sample(nrrd, outdir):
    arr, dirs, origin = read_nrrd(nrrd)
    os.makedirs(outdir, exist_ok=True)
    hu_min = int(arr.min())
    intercept = min(-1024, hu_min)
    stored = arr.astype(np.int32) - intercept
    assert stored.max() < 4096, "the sample CT does not fit 12 bits"
    spacing = [float(np.linalg.norm(d)) for d in dirs]
    row_dir = dirs[0] / spacing[0]
    col_dir = dirs[1] / spacing[1]
    normal = dirs[2] / spacing[2]
    series = ROOT + "2.2"
    count = arr.shape[0]
    rng = random.Random(22)
    names = list(range(1, count + 1))
    rng.shuffle(names)
    # From the last slice to the first, and InstanceNumber counting up in that order.
    for order, z in enumerate(reversed(range(count))):
        position = origin + z * spacing[2] * normal
        write_slice(os.path.join(outdir, "IM%04d" % names[z]), series, 2, z, stored[z], position,
                    list(row_dir) + list(col_dir), spacing, intercept, description="Cranium 1.5 mm",
                    instance=order + 1)
    # The localizer: three orthogonal images through the head's centre, series 1.
    loc = ROOT + "2.1"
    centre = origin + 0.5 * (np.array(arr.shape[::-1]) - 1) @ dirs
    views = [([1, 0, 0, 0, 0, -1], arr[:, 128, :][::-1]),   # coronal
             ([0, 1, 0, 0, 0, -1], arr[:, :, 128][::-1]),   # sagittal
             ([1, 0, 0, 0, 1, 0], arr[54, ::-1, :])]         # axial
    for i, (orientation, image) in enumerate(views):
        square = np.zeros((256, 256), dtype=np.int32)  # one size for all three, air where the head ends
        square[:image.shape[0], :image.shape[1]] = image.astype(np.int32) - intercept
        write_slice(os.path.join(outdir, "LOC%02d" % (i + 1)), loc, 1, i, square, centre,
                    orientation, [1.0, 1.0, 1.0], intercept, description="Localizer")


def small_pixels(z, rows=5, columns=6):
    y, x = np.mgrid[0:rows, 0:columns]
    return (100 * z + 10 * y + x).astype(np.int32)


def small(outdir, kind=None):
    """4 slices of 6 x 5 at 0.5 x 0.8 mm, 2 mm apart along +z, HU = 100 z + 10 y + x - 1000."""
    os.makedirs(outdir, exist_ok=True)
    series = ROOT + "3.1"
    for z in range(4):
        position = [10.0, 20.0, 30.0 + 2.0 * z]
        orientation = [1, 0, 0, 0, 1, 0]
        pixels = small_pixels(z)
        if kind == "uneven" and z == 3:
            position[2] += 2.0          # gaps 2, 2, 4
        if kind == "tilt":
            position[1] += 0.5 * z * 2.0  # y drifts with z: a sheared stack
        if kind == "duplicate-position" and z == 2:
            position[2] -= 2.0
        if kind == "mixed-orientations" and z == 1:
            orientation = [1, 0, 0, 0, 0.8, 0.6]
        if kind == "mixed-sizes" and z == 2:
            pixels = small_pixels(z, rows=4)
        name = os.path.join(outdir, "s%d.dcm" % z)
        ds = write_slice(name, series, 3, z, pixels, position, orientation, [0.5, 0.8, 2.0], -1000, stored_bits=16)
        if kind == "tilt":
            ds.GantryDetectorTilt = "15"
        if z == 1 and kind == "missing-position":
            del ds.ImagePositionPatient
        if z == 1 and kind == "malformed-position":
            ds.ImagePositionPatient = ["10", "20"]
        if z == 1 and kind == "malformed-orientation":
            ds.ImageOrientationPatient = ["1", "0", "0", "1", "0", "0"]
        if z == 1 and kind == "missing-spacing":
            del ds.PixelSpacing
        if z == 1 and kind == "colour":
            ds.SamplesPerPixel = 3
            ds.PhotometricInterpretation = "RGB"
            ds.PlanarConfiguration = 0
            ds.PixelData = np.repeat(pixels.astype("<u2"), 3).tobytes()
        ds.save_as(name, write_like_original=False)
        if z == 1 and kind == "truncated":
            with open(name, "rb") as f:
                data = f.read()
            with open(name, "wb") as f:
                f.write(data[:-20])


def enhanced(outfile):
    """5 frames of 4 x 3, frames stored in the order 2 0 4 1 3 of their positions, RescaleIntercept -1024."""
    ds = new_file(outfile, ENHANCED_CT_STORAGE, ROOT + "4.1.1")
    ds.SeriesInstanceUID = ROOT + "4.1"
    ds.SeriesNumber = 4
    ds.NumberOfFrames = 5
    order = [2, 0, 4, 1, 3]
    shared = Dataset()
    measures = Dataset()
    measures.PixelSpacing = ["0.7", "0.6"]
    measures.SliceThickness = "1.25"
    shared.PixelMeasuresSequence = Sequence([measures])
    plane = Dataset()
    plane.ImageOrientationPatient = ["0", "1", "0", "0", "0", "-1"]  # sagittal: normal (-1, 0, 0)
    shared.PlaneOrientationSequence = Sequence([plane])
    transform = Dataset()
    transform.RescaleIntercept = "-1024"
    transform.RescaleSlope = "1"
    transform.RescaleType = "HU"
    shared.PixelValueTransformationSequence = Sequence([transform])
    ds.SharedFunctionalGroupsSequence = Sequence([shared])
    per_frame = []
    frames = []
    for k in order:
        item = Dataset()
        pos = Dataset()
        pos.ImagePositionPatient = [ds_text(-5.0 - 1.25 * k), "3", "7"]
        item.PlanePositionSequence = Sequence([pos])
        per_frame.append(item)
        frames.append(small_pixels(k, rows=3, columns=4) + 1024)
    ds.PerFrameFunctionalGroupsSequence = Sequence(per_frame)
    set_image(ds, np.stack(frames), 12, False)
    ds.save_as(outfile, write_like_original=False)


def pixels(files):
    for f in files:
        ds = pydicom.dcmread(f)
        arr = ds.pixel_array.astype(np.float64)
        frames = int(getattr(ds, "NumberOfFrames", 1) or 1)
        if frames == 1:
            arr = arr[np.newaxis]
        slope = float(getattr(ds, "RescaleSlope", 1) or 1)
        intercept = float(getattr(ds, "RescaleIntercept", 0) or 0)
        positions = []
        orientation = [float(v) for v in getattr(ds, "ImageOrientationPatient", [])]
        spacing = [float(v) for v in getattr(ds, "PixelSpacing", [])]
        if "PerFrameFunctionalGroupsSequence" in ds:
            shared = ds.SharedFunctionalGroupsSequence[0]
            orientation = [float(v) for v in shared.PlaneOrientationSequence[0].ImageOrientationPatient]
            spacing = [float(v) for v in shared.PixelMeasuresSequence[0].PixelSpacing]
            t = shared.PixelValueTransformationSequence[0]
            slope, intercept = float(t.RescaleSlope), float(t.RescaleIntercept)
            for item in ds.PerFrameFunctionalGroupsSequence:
                positions.append([float(v) for v in item.PlanePositionSequence[0].ImagePositionPatient])
        elif "ImagePositionPatient" in ds:
            p = np.array([float(v) for v in ds.ImagePositionPatient])
            # One offset a frame (rtdose_1frame.dcm keeps the 15 offsets of the file it was cut from).
            offsets = [float(v) for v in getattr(ds, "GridFrameOffsetVector", [0.0] * frames)][:frames]
            n = np.cross(orientation[:3], orientation[3:])
            positions = [list(p + o * n) for o in offsets]
        values = arr * slope + intercept
        print(json.dumps({"file": f, "frames": frames, "rows": int(ds.Rows), "columns": int(ds.Columns),
                          "positions": positions, "orientation": orientation, "spacing": spacing,
                          "values": [float(v) for v in values.ravel()]}))


def main(argv):
    if len(argv) >= 3 and argv[0] == "sample":
        sample(argv[1], argv[2])
    elif len(argv) == 2 and argv[0] == "small":
        small(argv[1])
    elif len(argv) == 3 and argv[0] == "bad":
        small(argv[2], argv[1])
    elif len(argv) == 2 and argv[0] == "enhanced":
        enhanced(argv[1])
    elif len(argv) >= 2 and argv[0] == "pixels":
        pixels(argv[1:])
    else:
        sys.stderr.write(__doc__)
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
