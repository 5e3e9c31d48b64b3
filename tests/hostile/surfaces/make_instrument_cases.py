#!/usr/bin/python3
"""Writes the instrument-format cases of surface_cases.json (run once; the files are shipped):
valid and damaged X3P, GSF, .datx, .sur, .gwy, .opd and .plu files for the 8 x 8 grid of surface_workflow.json
(pixel 125 um). Layouts as in tests/sdk/topography/write_topography_files.py."""
import io
import struct
import zipfile

import h5py
import numpy as np

PIXEL = 1.25e-4
heights = (np.arange(64, dtype=np.float64).reshape(8, 8) % 5) * 1e-7  # rows along y


def x3p_xml(size_x=8, size_y=8, data_type="D"):
    return f"""<?xml version="1.0" encoding="UTF-8"?>
<p:ISO5436_2 xmlns:p="http://www.opengps.eu/2008/ISO5436_2"><Record1><Revision>ISO5436 - 2000</Revision>
<FeatureType>SUR</FeatureType><Axes>
<CX><AxisType>I</AxisType><DataType>D</DataType><Increment>{PIXEL!r}</Increment><Offset>0</Offset></CX>
<CY><AxisType>I</AxisType><DataType>D</DataType><Increment>{PIXEL!r}</Increment><Offset>0</Offset></CY>
<CZ><AxisType>A</AxisType><DataType>{data_type}</DataType><Increment>1</Increment><Offset>0</Offset></CZ>
</Axes></Record1><Record3><MatrixDimension><SizeX>{size_x}</SizeX><SizeY>{size_y}</SizeY><SizeZ>1</SizeZ>
</MatrixDimension><DataLink><PointDataLink>bindata/data.bin</PointDataLink></DataLink></Record3>
<Record4><ChecksumFile>md5checksum.hex</ChecksumFile></Record4></p:ISO5436_2>
"""


def x3p(name, xml, data):
    buffer = io.BytesIO()
    with zipfile.ZipFile(buffer, "w", zipfile.ZIP_DEFLATED) as archive:
        for entry, payload in (("main.xml", xml), ("bindata/data.bin", data)):
            info = zipfile.ZipInfo(entry, date_time=(2026, 12, 17, 0, 0, 0))  # reproducible bytes
            info.compress_type = zipfile.ZIP_DEFLATED
            archive.writestr(info, payload)
    content = buffer.getvalue()
    with open(name, "wb") as f:
        f.write(content)
    return content


valid = x3p("x3p_valid.x3p", x3p_xml(), heights.astype("<f8").tobytes())
with open("x3p_truncated.x3p", "wb") as f:
    f.write(valid[: len(valid) // 2])
with open("x3p_not_zip.x3p", "wb") as f:
    f.write(b"PK\x03\x04 this is no zip archive")
x3p("x3p_huge.x3p", x3p_xml(100000000, 100000000), heights.astype("<f8").tobytes())
x3p("x3p_lying.x3p", x3p_xml(9, 8), heights.astype("<f8").tobytes())
x3p("x3p_data_type.x3p", x3p_xml(data_type="Q"), heights.astype("<f8").tobytes())
with_nan = heights.copy()
with_nan[2, 3] = with_nan[5, 6] = np.nan
x3p("x3p_missing.x3p", x3p_xml(), with_nan.astype("<f8").tobytes())


def gsf(name, z_unit="m", data=heights, x_res=8):
    header = (f"Gwyddion Simple Field 1.0\nXRes = {x_res}\nYRes = 8\nXReal = {8 * PIXEL!r}\nYReal = {8 * PIXEL!r}\n"
              f"XYUnits = m\nZUnits = {z_unit}\n").encode()
    header += b"\0" * (4 - len(header) % 4)
    content = header + data.astype("<f4").tobytes()
    with open(name, "wb") as f:
        f.write(content)
    return content


gsf("gsf_valid.gsf")
gsf("gsf_unit.gsf", z_unit="V")
gsf("gsf_lying.gsf", x_res=9)


def sur(name, nx=8, ny=8, unit=b"um", signature=b"DIGITAL SURF", codes=None):
    h = bytearray(512)
    h[0:12] = signature
    struct.pack_into("<hhhh", h, 12, 0, 1, 1, 2)
    h[20:24] = b"TEST"
    struct.pack_into("<hiiiii", h, 98, 32, 0, 4, nx, ny, (nx * ny) & 0x7FFFFFFF)
    struct.pack_into("<fff", h, 120, PIXEL * 1e6, PIXEL * 1e6, 0.1)
    for k in range(3):
        h[180 + 16 * k:180 + 16 * k + len(unit)] = unit
    if codes is None:
        codes = (np.arange(64).reshape(8, 8) % 5).astype("<i4")
    content = bytes(h) + codes.tobytes()
    with open(name, "wb") as f:
        f.write(content)
    return content


valid_sur = sur("sur_valid.sur")
with open("sur_truncated.sur", "wb") as f:
    f.write(valid_sur[:600])
sur("sur_huge.sur", nx=1 << 20, ny=1 << 20)
sur("sur_unit.sur", unit=b"inch")
sur("sur_magic.sur", signature=b"DIGITAL SURX")

with h5py.File("datx_valid.datx", "w") as f:
    dt = np.dtype([("Category", "S16"), ("BaseUnit", "S16"), ("Parameters", "<f8", (4,))])

    def converter(category, unit, step):
        value = np.empty(1, dtype=dt)
        value[0] = (category, unit, np.array([0.0, step, 0.0, 0.0]))
        return value

    surface = f.create_dataset("Measurement/Surface", data=heights * 1e9)
    surface.attrs["X Converter"] = converter("LateralCat", "Pixels", PIXEL)
    surface.attrs["Y Converter"] = converter("LateralCat", "Pixels", PIXEL)
    surface.attrs["Z Converter"] = converter("HeightCat", "NanoMeters", 0.0)
    surface.attrs["No Data"] = np.array([np.finfo(np.float64).max])
    huge = f.create_dataset("Measurement/Huge", shape=(100000, 100000), dtype="<f8", chunks=(64, 64))
    for key in ("X Converter", "Y Converter", "Z Converter", "No Data"):
        huge.attrs[key] = surface.attrs[key]
with open("datx_valid.datx", "rb") as f:
    content = f.read()
with open("datx_truncated.datx", "wb") as f:
    f.write(content[: len(content) // 2])


def gwy_string(text):
    return text.encode() + b"\0"


def gwy_object(type_name, components):
    body = b"".join(components)
    return gwy_string(type_name) + struct.pack("<I", len(body)) + body


def component(name, type_char, payload):
    return gwy_string(name) + type_char.encode() + payload


def unit(text):
    return gwy_object("GwySIUnit", [component("unitstr", "s", gwy_string(text))])


field = gwy_object("GwyDataField", [
    component("xres", "i", struct.pack("<i", 8)), component("yres", "i", struct.pack("<i", 8)),
    component("xreal", "d", struct.pack("<d", 8 * PIXEL)), component("yreal", "d", struct.pack("<d", 8 * PIXEL)),
    component("si_unit_xy", "o", unit("m")), component("si_unit_z", "o", unit("m")),
    component("data", "D", struct.pack("<I", 64) + heights.astype("<f8").tobytes())])
gwy = b"GWYP" + gwy_object("GwyContainer", [component("/0/data", "o", field)])
with open("gwy_valid.gwy", "wb") as f:
    f.write(gwy)
with open("gwy_truncated.gwy", "wb") as f:
    f.write(gwy[: len(gwy) - 200])


def opd_item(name, item_type, payload):
    return (name.encode().ljust(16, b"\0") + struct.pack("<HIH", item_type, len(payload), 0), payload)


array = struct.pack("<HHH", 8, 8, 4) + np.ascontiguousarray(heights[::-1, :].T / 632.8e-9).astype("<f4").tobytes()
items = [opd_item("RAW_DATA", 3, array), opd_item("Wavelength", 7, struct.pack("<f", 632.8)),
         opd_item("Pixel_size", 7, struct.pack("<f", PIXEL * 1e3))]
directory = b"Directory".ljust(16, b"\0") + struct.pack("<HIH", 1, 24 * (len(items) + 1), 0xFFFF)
opd = b"\x01\x00" + directory + b"".join(e for e, _ in items) + b"".join(d for _, d in items)
with open("opd_valid.opd", "wb") as f:
    f.write(opd)
with open("opd_truncated.opd", "wb") as f:
    f.write(opd[:200])


# Sensofar .plu (classic binary PLu): 500-byte header (date, comment, calibration @388 with mppx
# @404 and mppy @408 in um, measurement @428 with type 3 = topography, num_layers @489, version
# @490), rows and columns u32 @500, float32 heights in um
def plu(rows, columns, values_um_yx):
    calibration = struct.pack("<3I7f", rows, columns, 1, 1.0, PIXEL * 1e6, PIXEL * 1e6, 0.0, 0.0, 0.01, 0.0)
    measurement = struct.pack("<10Idf2I6B2xI", 3, 1, 0, 6, 3, columns, rows, columns, rows, 0, 0.2, 100.0, 500, 0, 0,
                              1, 0xFC, 4, 0, 0, 1)
    header = b"Thu Dec 17 00:00:00 2026".ljust(128, b"\0") + struct.pack("<I", 0) + bytes(256) + calibration
    return header + measurement + struct.pack("<2I", rows, columns) + values_um_yx.astype("<f4").tobytes()


plu_valid = plu(8, 8, heights * 1e6)
with open("plu_valid.plu", "wb") as f:
    f.write(plu_valid)
with open("plu_truncated.plu", "wb") as f:
    f.write(plu_valid[:400])
with open("plu_lying.plu", "wb") as f:  # 9 rows declared, 8 stored
    f.write(plu_valid[:500] + struct.pack("<2I", 9, 8) + plu_valid[508:])
with open("plu_huge.plu", "wb") as f:  # 2^20 x 2^20 = 2^40 points
    f.write(plu_valid[:500] + struct.pack("<2I", 1 << 20, 1 << 20) + plu_valid[508:])
