#!/usr/bin/python3
"""Writes measured-topography files by the published layouts, independently of tribosim:
X3P (ISO 25178-72 / ISO 5436-2) with zipfile + xml.etree, Zygo-structured .datx with h5py,
Gwyddion .gsf and .gwy, Digital Surf .sur, Wyko .opd and Sensofar .plu with struct. Next to each file NAME it writes
NAME.expected.npy (heights in m, shape (nx, ny) indexed (x, y), NaN where not measured) and
NAME.pixel (dx dy in m). Usage: write_topography_files.py OUTPUT_DIR"""
import hashlib
import os
import struct
import sys
import uuid
import xml.etree.ElementTree as ET
import zipfile

import h5py
import numpy as np

out = sys.argv[1]
os.makedirs(out, exist_ok=True)
rng = np.random.default_rng(20261216)


def expect(name, heights_yx, dx, dy):
    """heights_yx: rows along y (as stored); saved transposed to (x, y)."""
    np.save(os.path.join(out, name + ".expected.npy"), np.ascontiguousarray(heights_yx.T, dtype=np.float64))
    with open(os.path.join(out, name + ".pixel"), "w") as f:
        f.write(f"{dx!r} {dy!r}\n")


# --- X3P ---------------------------------------------------------------------------------
NS = "http://www.opengps.eu/2008/ISO5436_2"
ET.register_namespace("p", NS)


def axis(parent, name, axis_type, data_type, increment, offset):
    node = ET.SubElement(parent, name)
    ET.SubElement(node, "AxisType").text = axis_type
    if data_type is not None:
        ET.SubElement(node, "DataType").text = data_type
    ET.SubElement(node, "Increment").text = repr(increment)
    ET.SubElement(node, "Offset").text = repr(offset)


def write_x3p(name, stored_yx, data_type, dx, dy, z_increment=1.0, z_offset=0.0, valid_yx=None):
    ny, nx = stored_yx.shape
    root = ET.Element(f"{{{NS}}}ISO5436_2")
    record1 = ET.SubElement(root, "Record1")
    ET.SubElement(record1, "Revision").text = "ISO5436 - 2000"
    ET.SubElement(record1, "FeatureType").text = "SUR"
    axes = ET.SubElement(record1, "Axes")
    axis(axes, "CX", "I", "D", dx, 0.0)
    axis(axes, "CY", "I", "D", dy, 0.0)
    axis(axes, "CZ", "A", data_type, z_increment, z_offset)
    record2 = ET.SubElement(root, "Record2")
    ET.SubElement(record2, "Date").text = "2026-12-16T00:00:00.0+00:00"
    instrument = ET.SubElement(record2, "Instrument")
    for key, value in (("Manufacturer", "synthetic"), ("Model", "python"), ("Serial", "0"), ("Version", "1")):
        ET.SubElement(instrument, key).text = value
    ET.SubElement(record2, "CalibrationDate").text = "2026-12-16T00:00:00.0+00:00"
    probe = ET.SubElement(record2, "ProbingSystem")
    ET.SubElement(probe, "Type").text = "NonContacting"
    ET.SubElement(probe, "Identification").text = "none"
    ET.SubElement(record2, "Comment").text = "written by write_topography_files.py"
    record3 = ET.SubElement(root, "Record3")
    matrix = ET.SubElement(record3, "MatrixDimension")
    ET.SubElement(matrix, "SizeX").text = str(nx)
    ET.SubElement(matrix, "SizeY").text = str(ny)
    ET.SubElement(matrix, "SizeZ").text = "1"
    dtype = {"I": "<i2", "L": "<i4", "F": "<f4", "D": "<f8"}[data_type]
    data = np.ascontiguousarray(stored_yx, dtype=dtype).tobytes()  # x fastest, then y
    link = ET.SubElement(record3, "DataLink")
    ET.SubElement(link, "PointDataLink").text = "bindata/data.bin"
    ET.SubElement(link, "MD5ChecksumPointData").text = hashlib.md5(data).hexdigest()
    files = {"bindata/data.bin": data}
    if valid_yx is not None:
        ET.SubElement(link, "ValidPointsLink").text = "bindata/valid.bin"
        files["bindata/valid.bin"] = np.packbits(valid_yx.ravel().astype(np.uint8), bitorder="little").tobytes()
    record4 = ET.SubElement(root, "Record4")
    ET.SubElement(record4, "ChecksumFile").text = "md5checksum.hex"
    xml = ET.tostring(root, xml_declaration=True, encoding="UTF-8")
    path = os.path.join(out, name)
    with zipfile.ZipFile(path, "w", zipfile.ZIP_DEFLATED) as archive:
        archive.writestr("main.xml", xml)
        for entry, content in files.items():
            archive.writestr(entry, content)
        archive.writestr("md5checksum.hex", hashlib.md5(xml).hexdigest() + " *main.xml\n")
    return path


ny, nx = 30, 40
heights = rng.normal(0.0, 1e-6, (ny, nx))
heights[3, 5] = heights[17, 22] = np.nan  # not measured: NaN in float data
write_x3p("double.x3p", heights, "D", 0.5e-6, 0.7e-6)
expect("double.x3p", heights, 0.5e-6, 0.7e-6)

single = rng.normal(0.0, 2e-6, (ny, nx)).astype(np.float32)
valid = rng.random((ny, nx)) > 0.05
write_x3p("single.x3p", single, "F", 1.25e-6, 1.25e-6, valid_yx=valid)
expect("single.x3p", np.where(valid, single.astype(np.float64), np.nan), 1.25e-6, 1.25e-6)

for data_type, dtype, limit in (("I", np.int16, 30000), ("L", np.int32, 2000000000)):
    codes = rng.integers(-limit, limit, (ny, nx)).astype(dtype)
    valid = rng.random((ny, nx)) > 0.1
    increment, offset = 3.1e-10, 2.5e-6
    name = f"int{8 * np.dtype(dtype).itemsize}.x3p"
    write_x3p(name, codes, data_type, 2e-6, 1e-6, increment, offset, valid)
    expect(name, np.where(valid, offset + increment * codes.astype(np.float64), np.nan), 2e-6, 1e-6)

# --- GSF (Gwyddion Simple Field, gwyddion.net/documentation/user-guide-en/gsf.html) -------
gsf_heights = rng.normal(0.0, 0.4, (ny, nx)).astype(np.float32)  # in um
gsf_heights[0, 0] = gsf_heights[29, 39] = np.nan
header = ("Gwyddion Simple Field 1.0\n"
          f"XRes = {nx}\nYRes = {ny}\nXReal = {nx * 0.8e-6!r}\nYReal = {ny * 0.95e-6!r}\n"
          "XYUnits = m\nZUnits = um\nTitle = synthetic\n").encode()
header += b"\0" * (4 - len(header) % 4)
with open(os.path.join(out, "field.gsf"), "wb") as f:
    f.write(header + gsf_heights.astype("<f4").tobytes())
expect("field.gsf", gsf_heights.astype(np.float64) * 1e-6, nx * 0.8e-6 / nx, ny * 0.95e-6 / ny)

# --- Zygo .datx (HDF5): /Measurement/Surface with X/Y/Z Converter and No Data ---------------
datx_heights = rng.normal(0.0, 150.0, (ny, nx))  # nm
no_data = np.finfo(np.float64).max
datx_heights[4, 4] = datx_heights[10, 30] = no_data
with h5py.File(os.path.join(out, "zygo.datx"), "w") as f:
    text = h5py.string_dtype()
    # variable-length strings (Surface) and fixed-length ones (Intensity); Parameters as 4 doubles
    variable = np.dtype([("Category", text), ("BaseUnit", text), ("Parameters", "<f8", (4,))])
    fixed = np.dtype([("Category", "S16"), ("BaseUnit", "S16"), ("Parameters", "<f8", (4,))])

    def converter(category, unit, parameters, converter_dtype=variable):
        value = np.empty(1, dtype=converter_dtype)
        value[0] = (category, unit, np.array(parameters, dtype=np.float64))
        return value

    guid = "{" + str(uuid.UUID(int=7)) + "}"
    surface = f.create_dataset(f"Data/Surface/{guid}", data=datx_heights)
    surface.attrs["X Converter"] = converter("LateralCat", "Pixels", [0.0, 0.6e-6, 0.0, 0.0])
    surface.attrs["Y Converter"] = converter("LateralCat", "Pixels", [0.0, 0.65e-6, 0.0, 0.0])
    surface.attrs["Z Converter"] = converter("HeightCat", "NanoMeters", [0.0, 6.328e-7, 0.5, 1.0])
    surface.attrs["Unit"] = np.array(["NanoMeters"], dtype=text)
    surface.attrs["No Data"] = np.array([no_data])
    intensity = f.create_dataset(f"Data/Intensity/{guid}", data=np.arange(nx * ny, dtype=np.float64).reshape(ny, nx))
    intensity.attrs["X Converter"] = converter("LateralCat", "Pixels", [0.0, 0.6e-6, 0.0, 0.0], fixed)
    intensity.attrs["Y Converter"] = converter("LateralCat", "Pixels", [0.0, 0.65e-6, 0.0, 0.0], fixed)
    intensity.attrs["Z Converter"] = converter("HeightCat", "Meters", [0.0, 0.0, 0.0, 0.0], fixed)
    intensity.attrs["No Data"] = np.array([-1.0])
    f.create_group("Measurement")
    f["Measurement/Surface"] = surface  # hard links, as Mx writes them
    f["Measurement/Intensity"] = intensity
expect("zygo.datx", np.where(datx_heights == no_data, np.nan, datx_heights * 1e-9), 0.6e-6, 0.65e-6)
expect("zygo_intensity.datx", np.arange(nx * ny, dtype=np.float64).reshape(ny, nx), 0.6e-6, 0.65e-6)


# --- Digital Surf .sur: 512-byte header per object (little endian, PC format 0) -----------
def sur_object(name, codes_yx, bits, spacing, units, z_offset, n_objects, min_point, non_measured, comment=b"",
               private=b""):
    lines, points = codes_yx.shape
    h = bytearray(512)
    h[0:12] = b"DIGITAL SURF"
    struct.pack_into("<hhhh", h, 12, 0, n_objects, 1, 2)  # PC format, objects, version, surface
    h[20:20 + len(name)] = name.encode("latin1")
    struct.pack_into("<hh", h, 86, non_measured, 1)
    struct.pack_into("<hiiiii", h, 98, bits, min_point, int(codes_yx.max()), points, lines, points * lines)
    struct.pack_into("<fff", h, 120, *spacing)
    for k, unit in enumerate(units):  # step units x, y, z at 180, 196, 212
        h[180 + 16 * k:180 + 16 * k + len(unit)] = unit
    struct.pack_into("<hh", h, 334, len(comment), len(private))
    struct.pack_into("<fff", h, 466, 0.0, 0.0, z_offset)
    dtype = "<i2" if bits == 16 else "<i4"
    return bytes(h) + comment + private + np.ascontiguousarray(codes_yx, dtype=dtype).tobytes()


def f32(value):
    return float(np.float32(value))


codes32 = rng.integers(-10**8, 10**8, (ny, nx)).astype(np.int32)
first = sur_object("HEIGHT", codes32, 32, (0.5, 0.75, 2e-5), (b"\xb5m", b"\xb5m", b"\xb5m"), 1.5, 2, -10**8, 0,
                   comment=b"ten bytes.", private=b"six..!")
codes16 = rng.integers(-3000, 3000, (ny, nx)).astype(np.int16)
min16 = int(codes16.min())
missing16 = rng.random((ny, nx)) < 0.08
codes16[missing16] = min16 - 2  # non-measured points: min_point - 2
second = sur_object("ROUGHNESS", codes16, 16, (2.0, 2.0, 0.25), (b"um", b"um", b"nm"), 0.0, 2, min16, 1)
with open(os.path.join(out, "layers.sur"), "wb") as f:
    f.write(first + second)
expect("layers.sur", codes32 * (f32(2e-5) * 1e-6) + f32(1.5) * 1e-6, f32(0.5) * 1e-6, f32(0.75) * 1e-6)
expect("layers_roughness.sur", np.where(missing16, np.nan, codes16 * (f32(0.25) * 1e-9) + 0.0), f32(2.0) * 1e-6,
       f32(2.0) * 1e-6)


# --- Gwyddion native .gwy: "GWYP" + a serialised GwyContainer (Gwyddion user guide, "GWY file
# format": name NUL, uint32 size, components name NUL + type char + value, little endian) -----
def gwy_string(text):
    return text.encode("utf-8") + b"\0"


def gwy_object(type_name, components):
    body = b"".join(components)
    return gwy_string(type_name) + struct.pack("<I", len(body)) + body


def component(name, type_char, payload):
    return gwy_string(name) + type_char.encode() + payload


def data_field(values_yx, x_real, y_real, xy_unit, z_unit):
    rows, columns = values_yx.shape
    unit = lambda text: gwy_object("GwySIUnit", [component("unitstr", "s", gwy_string(text))])
    return gwy_object("GwyDataField", [
        component("xres", "i", struct.pack("<i", columns)),
        component("yres", "i", struct.pack("<i", rows)),
        component("xreal", "d", struct.pack("<d", x_real)),
        component("yreal", "d", struct.pack("<d", y_real)),
        component("si_unit_xy", "o", unit(xy_unit)),
        component("si_unit_z", "o", unit(z_unit)),
        component("data", "D", struct.pack("<I", values_yx.size) + values_yx.astype("<f8").tobytes()),
    ])


gwy_height = rng.normal(0.0, 3e-7, (ny, nx))
gwy_height[7, 8] = np.nan
gwy_phase = rng.normal(0.0, 1.0, (ny + 2, nx - 3))
container = gwy_object("GwyContainer", [
    component("/0/data/title", "s", gwy_string("Height")),
    component("/0/data", "o", data_field(gwy_height, nx * 0.4e-6, ny * 0.45e-6, "m", "m")),
    component("/0/data/visible", "b", b"\1"),
    component("/3/data/title", "s", gwy_string("Phase")),
    component("/3/data", "o", data_field(gwy_phase, (nx - 3) * 1e-6, (ny + 2) * 1e-6, "m", "m")),
    component("/meta/flags", "I", struct.pack("<I", 3) + struct.pack("<3i", 1, 2, 3)),
])
with open(os.path.join(out, "container.gwy"), "wb") as f:
    f.write(b"GWYP" + container)
expect("container.gwy", gwy_height, nx * 0.4e-6 / nx, ny * 0.45e-6 / ny)
expect("container_phase.gwy", gwy_phase, (nx - 3) * 1e-6 / (nx - 3), (ny + 2) * 1e-6 / (ny + 2))


# --- Wyko .opd: 2 bytes, a directory of 24-byte items (name 16, type u16, size u32, flags u16),
# then the items' data in order; heights in wavelengths / Mult, columns along x, each from the
# last row (as Gwyddion's opdfile.c reads them) ---------------------------------------------
def opd_item(name, item_type, payload, flags=0):
    return (name.encode().ljust(16, b"\0") + struct.pack("<HIH", item_type, len(payload), flags), payload)


opd_codes = rng.normal(0.0, 0.3, (ny, nx)).astype(np.float32)  # wavelengths / Mult, rows along y
opd_codes[6, 9] = opd_codes[20, 1] = np.float32(1e38)  # not measured
opd_bad = opd_codes >= np.float32(1e38)
# column by column (x outer), y from ny - 1 down to 0
opd_array = struct.pack("<HHH", nx, ny, 4) + np.ascontiguousarray(opd_codes[::-1, :].T).astype("<f4").tobytes()
opd_intensity = struct.pack("<HHH", nx, ny, 2) + np.zeros(nx * ny, dtype="<u2").tobytes()
items = [opd_item("Title", 5, b"synthetic".ljust(20, b" ")),
         opd_item("Intensity", 3, opd_intensity),
         opd_item("RAW_DATA", 3, opd_array),
         opd_item("Wavelength", 7, struct.pack("<f", 632.8)),
         opd_item("Mult", 6, struct.pack("<h", 2)),
         opd_item("Aspect", 7, struct.pack("<f", 1.5)),
         opd_item("Pixel_size", 7, struct.pack("<f", 0.00164)),
         opd_item("Empty", 7, b"")]
directory_size = 24 * (len(items) + 1)
directory = b"Directory".ljust(16, b"\0") + struct.pack("<HIH", 1, directory_size, 0xFFFF)
with open(os.path.join(out, "wyko.opd"), "wb") as f:
    f.write(b"\x01\x00" + directory + b"".join(entry for entry, _ in items) + b"".join(data for _, data in items))
scale = f32(632.8) * 1e-9 / 2
pixel = f32(0.00164) * 1e-3
expect("wyko.opd", np.where(opd_bad, np.nan, opd_codes.astype(np.float64) * scale), pixel, f32(1.5) * pixel)
# --- Sensofar .plu (classic binary PLu, as Gwyddion's sensofar.c reads it): date 128 bytes, time
# u32, comment 256, calibration block @388 (yres, xres, N_tall u32; dy_multip, mppx, mppy, x_0,
# y_0, mpp_tall, z_0 float32, um), measurement block @428 (type, algorithm, method, objective,
# area, xres_area, yres_area, xres, yres, na u32; incr_z f64; range f32; n_planes, tpc_umbral_F
# u32; restore, num_layers, version, config_hardware, num_images, reserved u8; 2 padding;
# factor_delmacio u32) = 500 bytes; then rows u32, columns u32, float32 heights (um) row by row
# along x, 1000001 = not measured -------------------------------------------------------------
PLU_NOT_MEASURED = 1000001.0


def plu_file(heights_um_yx, mppx, mppy, version, trailer=b"", measurement_type=3, layers=1):
    rows, columns = heights_um_yx.shape
    date = b"Wed Dec 16 00:00:00 2026".ljust(128, b"\0")  # ctime text, NUL at 24
    comment = b"written by write_topography_files.py".ljust(256, b"\0")
    calibration = struct.pack("<3I7f", rows, columns, 1, 1.0, mppx, mppy, 0.0, 0.0, 0.01, 0.0)
    measurement = struct.pack("<10Idf2I6B2xI", measurement_type, 1, 0, 6, 3, columns, rows, columns, rows, 0,
                              0.2, 100.0, 500, 0, 0, layers, version, 4, 0, 0, 1)
    header = date + struct.pack("<I", 1797379200) + comment + calibration + measurement
    assert len(calibration) == 40 and len(measurement) == 72 and len(header) == 500
    return header + struct.pack("<2I", rows, columns) + heights_um_yx.astype("<f4").tobytes() + trailer


plu_heights = rng.normal(0.0, 0.8, (ny, nx)).astype(np.float32)  # um, rows along y
plu_heights[2, 3] = plu_heights[29, 0] = plu_heights[11, 39] = PLU_NOT_MEASURED
plu_missing = plu_heights == np.float32(PLU_NOT_MEASURED)
valid_heights = plu_heights[~plu_missing]
# PLu 2011B (version 0xfc): the data minimum and maximum follow the heights
with open(os.path.join(out, "sensofar.plu"), "wb") as f:
    f.write(plu_file(plu_heights, 0.645, 0.69, 0xFC, struct.pack("<2f", valid_heights.min(), valid_heights.max())))
expect("sensofar.plu", np.where(plu_missing, np.nan, plu_heights.astype(np.float64) * 1e-6), f32(0.645) * 1e-6,
       f32(0.69) * 1e-6)
# PLu 2000 (version 0): nothing after the heights; a negative pixel size is read as its magnitude
plu_2000 = rng.normal(0.0, 0.05, (ny + 3, nx - 5)).astype(np.float32)
plu_2000[0, 1] = PLU_NOT_MEASURED
with open(os.path.join(out, "SENSOFAR_2000.PLU"), "wb") as f:
    f.write(plu_file(plu_2000, -1.66, 1.66, 0x00))
expect("SENSOFAR_2000.PLU", np.where(plu_2000 == np.float32(PLU_NOT_MEASURED), np.nan, plu_2000.astype(np.float64) * 1e-6),
       f32(1.66) * 1e-6, f32(1.66) * 1e-6)
print("written to", out)
