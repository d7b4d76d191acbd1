"""Writes one real OpenSim bone mesh in every encoding VTK's own vtkXMLPolyDataWriter writes, for the .vtp
reader's tests (tests/model/mesh/vtp.test.ts), with what VTK itself reads back from each file.

Needs VTK's Python package (not OpenSim): python3 -m venv /tmp/vtk && /tmp/vtk/bin/pip install vtk==9.7.1
Usage: /tmp/vtk/bin/python scripts/reference/vtp_variants.py path/to/Geometry/talus.vtp [more.vtp ...]
Writes tests/fixtures/vtp/*.vtp (the first file in every encoding; each file also as opensim-<name>, as it is)
and tests/fixtures/vtp/expected.json.
"""

import json
import os
import shutil
import sys

import vtk

OUT = os.path.join(os.path.dirname(__file__), "..", "..", "tests", "fixtures", "vtp")


def read(path):
    reader = vtk.vtkXMLPolyDataReader()
    reader.SetFileName(path)
    reader.Update()
    return reader.GetOutput()


def facts(poly):
    tri = vtk.vtkTriangleFilter()
    tri.SetInputData(poly)
    tri.PassVertsOff()
    tri.PassLinesOff()
    tri.Update()
    pts = poly.GetPoints()
    out_tri = tri.GetOutput()
    ids = vtk.vtkIdList()
    triangle_list = []
    for c in range(out_tri.GetNumberOfCells()):
        out_tri.GetCellPoints(c, ids)
        triangle_list.append([ids.GetId(k) for k in range(ids.GetNumberOfIds())])
    return {
        "triangle_list": triangle_list,
        "points": poly.GetNumberOfPoints(),
        "polys": poly.GetNumberOfPolys(),
        "strips": poly.GetNumberOfStrips(),
        "triangles": tri.GetOutput().GetNumberOfPolys(),
        "bounds": list(poly.GetBounds()),
        "first_point": list(pts.GetPoint(0)),
        "last_point": list(pts.GetPoint(poly.GetNumberOfPoints() - 1)),
        "has_normals": poly.GetPointData().GetNormals() is not None,
    }


def write(poly, name, mode, compressor=None, header64=False, big=False):
    w = vtk.vtkXMLPolyDataWriter()
    w.SetFileName(os.path.join(OUT, name))
    w.SetInputData(poly)
    if mode == "ascii":
        w.SetDataModeToAscii()
    elif mode == "binary":
        w.SetDataModeToBinary()
    else:
        w.SetDataModeToAppended()
        if mode == "appended-base64":
            w.EncodeAppendedDataOn()
        else:
            w.EncodeAppendedDataOff()
    if compressor == "zlib":
        w.SetCompressorTypeToZLib()
    elif compressor == "lz4":
        w.SetCompressorTypeToLZ4()
    else:
        w.SetCompressorTypeToNone()
    if header64:
        w.SetHeaderTypeToUInt64()
    else:
        w.SetHeaderTypeToUInt32()
    if big:
        w.SetByteOrderToBigEndian()
    w.Write()


def main():
    source = sys.argv[1]
    os.makedirs(OUT, exist_ok=True)
    poly = read(source)
    # With point normals (as vtkPolyDataNormals computes them) for the PointData reader, and as strips.
    normals = vtk.vtkPolyDataNormals()
    normals.SetInputData(poly)
    normals.SplittingOff()
    normals.ConsistencyOff()
    normals.AutoOrientNormalsOff()
    normals.Update()
    with_normals = normals.GetOutput()
    stripper = vtk.vtkStripper()
    stripper.SetInputData(poly)
    stripper.Update()
    strips = stripper.GetOutput()

    variants = [
        ("ascii.vtp", poly, "ascii", None, False, False),
        ("binary.vtp", poly, "binary", None, False, False),
        ("binary-zlib.vtp", poly, "binary", "zlib", False, False),
        ("binary-zlib-uint64.vtp", poly, "binary", "zlib", True, False),
        ("appended-raw.vtp", poly, "appended-raw", None, False, False),
        ("appended-raw-zlib.vtp", poly, "appended-raw", "zlib", False, False),
        ("appended-base64.vtp", poly, "appended-base64", None, False, False),
        ("appended-base64-zlib-uint64.vtp", poly, "appended-base64", "zlib", True, False),
        ("binary-bigendian.vtp", poly, "binary", None, False, True),
        ("binary-lz4.vtp", poly, "binary", "lz4", False, False),
        ("normals-binary-zlib.vtp", with_normals, "binary", "zlib", False, False),
        ("strips-appended-raw.vtp", strips, "appended-raw", None, False, False),
    ]
    expected = {"source": os.path.basename(source), "vtk": vtk.vtkVersion.GetVTKVersion(), "files": {}}
    for name, data, mode, comp, h64, big in variants:
        write(data, name, mode, comp, h64, big)
        expected["files"][name] = facts(read(os.path.join(OUT, name)))
    for path in sys.argv[1:]:
        name = "opensim-" + os.path.basename(path)
        shutil.copyfile(path, os.path.join(OUT, name))
        expected["files"][name] = facts(read(os.path.join(OUT, name)))
    with open(os.path.join(OUT, "expected.json"), "w") as f:
        json.dump(expected, f, separators=(",", ":"))
        f.write("\n")


if __name__ == "__main__":
    main()
