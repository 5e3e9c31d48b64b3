#!/usr/bin/python3
"""Runs workflows/examples/measured_x3p_contact.json and checks its scalars against values
computed here from the X3P file itself (numpy only): the filled fraction (NaN count / points),
the sphere radius (Gauss-Newton on the Jacobian by numpy least squares, QR, not the normal
equations tribosim uses) to 1e-8, and the contact: the load carried, converged, and the contact
area within 10 % of Hertz for the nominal radius (the roughness is 50 nm).
Usage: check_x3p_example.py TRIBOSIM SOURCE_DIR OUTPUT_DIR"""
import json
import math
import subprocess
import sys
import zipfile

import numpy as np

tribosim, source, out = sys.argv[1:4]
workflow = f"{source}/workflows/examples/measured_x3p_contact.json"
subprocess.run([tribosim, "run", workflow, "--out", out, "--force", "--quiet"], check=True)
scalars = json.load(open(f"{out}/summary.json"))["scalars"]

with zipfile.ZipFile(f"{source}/workflows/examples/data/ball_10mm_rough.x3p") as archive:
    height = np.frombuffer(archive.read("bindata/data.bin"), "<f4").astype(float).reshape(128, 128)
x = (np.arange(128) - 63.5) * 1e-6
xx, yy = np.meshgrid(x, x, indexing="xy")
measured = ~np.isnan(height)
X, Y, H = xx[measured], yy[measured], height[measured]

failures = []


def check(name, value, expected, tolerance):
    error = abs(value / expected - 1)
    print(f"{name}: {value!r} expected {expected!r} relative error {error:.3g} (tolerance {tolerance:g})")
    if not error <= tolerance:
        failures.append(name)


check("filled_fraction", scalars["ball_roughness.filled_fraction"], (~measured).mean(), 1e-15)

# sphere h = c - q / (R + sqrt(R^2 - q)), q = (x - x0)^2 + (y - y0)^2, from the parabola fit
A = np.stack([np.ones_like(X), X, Y, X**2 + Y**2], axis=1)
a, b, c, d = np.linalg.lstsq(A, H, rcond=None)[0]
p = np.array([-b / (2 * d), -c / (2 * d), a - (b * b + c * c) / (4 * d), 1 / (2 * abs(d))])
sigma = 1.0 if d < 0 else -1.0
for _ in range(100):
    x0, y0, apex, R = p
    q = (X - x0) ** 2 + (Y - y0) ** 2
    S = np.sqrt(R * R - q)
    residual = H - (apex - sigma * q / (R + S))
    J = np.stack([sigma * (X - x0) / S, sigma * (Y - y0) / S, np.ones_like(X), sigma * q / (S * (R + S))], axis=1)
    scale = np.linalg.norm(J, axis=0)
    step = np.linalg.lstsq(J / scale, residual, rcond=None)[0] / scale
    p = p + step
    if np.max(np.abs(step) * scale) < 1e-12 * np.linalg.norm(H):
        break
check("form_radius", scalars["ball_roughness.form_radius"], p[3], 1e-8)

load, radius, e_star = 0.4, 0.01, 210e9 / (2 * (1 - 0.3**2))
a_hertz = (3 * load * radius / (4 * e_star)) ** (1 / 3)
check("contact.load", scalars["contact.load"], load, 1e-9)
check("contact.contact_area vs Hertz", scalars["contact.contact_area"], math.pi * a_hertz**2, 0.10)
summary = json.load(open(f"{out}/summary.json"))
if not summary["convergence"]["contact"]["converged"]:
    failures.append("contact converged")
if failures:
    sys.exit("failed: " + ", ".join(failures))
