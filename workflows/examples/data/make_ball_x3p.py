#!/usr/bin/python3
"""Writes ball_10mm_rough.x3p (ISO 25178-72 X3P, by the standard with Python zipfile +
xml.etree, independently of tribosim): a synthetic interference-microscope measurement of a
ball, 128 x 128 pixels of 1 um, the cap of a sphere of radius 10 mm plus a Gaussian random
roughness (rq 50 nm, Gaussian autocorrelation, correlation length 5 um, periodic synthesis,
seed 2011) and 1 % of the points not measured (NaN, float32 data). Run from this folder."""
import hashlib
import xml.etree.ElementTree as ET
import zipfile

import numpy as np

n, pixel, radius, rq, correlation = 128, 1e-6, 10e-3, 50e-9, 5e-6
rng = np.random.default_rng(2011)
k = 2 * np.pi * np.fft.fftfreq(n, pixel)
kx, ky = np.meshgrid(k, k, indexing="xy")
spectrum = np.exp(-(kx**2 + ky**2) * correlation**2 / 8)  # sqrt of the PSD of a Gaussian ACF
rough = np.real(np.fft.ifft2(np.fft.fft2(rng.normal(size=(n, n))) * spectrum))
rough *= rq / rough.std()
x = (np.arange(n) - (n - 1) / 2) * pixel
xx, yy = np.meshgrid(x, x, indexing="xy")  # rows along y, x fastest (the X3P order)
height = np.sqrt(radius**2 - xx**2 - yy**2) - radius + rough
height[rng.random((n, n)) < 0.01] = np.nan
data = height.astype("<f4").tobytes()

NS = "http://www.opengps.eu/2008/ISO5436_2"
ET.register_namespace("p", NS)
root = ET.Element(f"{{{NS}}}ISO5436_2")
record1 = ET.SubElement(root, "Record1")
ET.SubElement(record1, "Revision").text = "ISO5436 - 2000"
ET.SubElement(record1, "FeatureType").text = "SUR"
axes = ET.SubElement(record1, "Axes")
for name, axis_type, data_type, increment in (("CX", "I", "D", pixel), ("CY", "I", "D", pixel), ("CZ", "A", "F", 1.0)):
    node = ET.SubElement(axes, name)
    ET.SubElement(node, "AxisType").text = axis_type
    ET.SubElement(node, "DataType").text = data_type
    ET.SubElement(node, "Increment").text = repr(increment)
    ET.SubElement(node, "Offset").text = "0"
record2 = ET.SubElement(root, "Record2")
ET.SubElement(record2, "Date").text = "2026-12-17T00:00:00.0+00:00"
ET.SubElement(record2, "Comment").text = __doc__.split("\n")[1].strip()
record3 = ET.SubElement(root, "Record3")
matrix = ET.SubElement(record3, "MatrixDimension")
for name, value in (("SizeX", n), ("SizeY", n), ("SizeZ", 1)):
    ET.SubElement(matrix, name).text = str(value)
link = ET.SubElement(record3, "DataLink")
ET.SubElement(link, "PointDataLink").text = "bindata/data.bin"
ET.SubElement(link, "MD5ChecksumPointData").text = hashlib.md5(data).hexdigest()
ET.SubElement(ET.SubElement(root, "Record4"), "ChecksumFile").text = "md5checksum.hex"
xml = ET.tostring(root, xml_declaration=True, encoding="UTF-8")
with zipfile.ZipFile("ball_10mm_rough.x3p", "w", zipfile.ZIP_DEFLATED) as archive:
    archive.writestr("main.xml", xml)
    archive.writestr("bindata/data.bin", data)
    archive.writestr("md5checksum.hex", hashlib.md5(xml).hexdigest() + " *main.xml\n")
print(f"rq {np.nanstd(rough):.4g} m, missing {np.isnan(height).mean():.4f}")
