#pragma once
// Readers of measured topography in instrument formats, in SI units taken from the file:
//   X3P  ISO 25178-72 (ISO 5436-2) zip: main.xml + bindata/data.bin (+ bindata/valid.bin)
//   GSF  Gwyddion Simple Field: text header + float32 little endian
//   DATX Zygo HDF5: dataset /Measurement/<channel> with X/Y/Z Converter and No Data attributes
//   SUR  Digital Surf: 512-byte header per object + int16/int32 little endian
//   GWY  Gwyddion 2 native container ("GWYP"): GwyDataField channels /N/data
//   OPD  Wyko / Veeco Vision binary: directory of 24-byte items, height array in wavelengths
//   PLU  Sensofar PLu (classic binary, not PLUx): 500-byte header + float32 heights in um
// Every defect is a tribosim::InputError whose `where` is "file" or "file:key" / "file@offset"
// (the XML element, header key or HDF5 attribute; the byte offset in a binary header). Sizes
// are checked against kMaxTopographyPoints and the file length before anything is allocated.
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "tribosim/grid.hpp"

namespace tribosim::numerics {

inline constexpr std::size_t kMaxTopographyPoints = std::size_t{1} << 27;  // as kMaxNpyElements

// the storage order of Field, so that linear indices of both agree
using MissingMask = Eigen::Array<bool, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

struct Topography {
    Field height;                       // m, indexed (i along x, j along y); NaN where not measured
    MissingMask missing;                // same shape; true where the instrument gave no value
    double dx = 0.0;                    // pixel size along x, m
    double dy = 0.0;                    // pixel size along y, m
    std::string format;                 // "x3p", "gsf", "datx", "sur", "gwy", "opd", "plu"
    std::string channel;                // the channel read (datx dataset, sur object name); empty if single
    std::vector<std::string> channels;  // channels the file holds
    std::size_t missing_count() const;
};

// "x3p", "gsf", "datx", "sur", "gwy", "opd", "npy" from the first bytes of the file ("PK" with a
// main.xml entry, "Gwyddion Simple Field", the HDF5 signature, "DIGITAL SURF"/"DSCOMPRESSED",
// "GWYP", "\x01\x00Directory", "\x93NUMPY"); "plu" (no magic bytes) for the extension .plu with a
// known version byte and data dimensions that fit the file length; empty if none matches (a text
// file) or the file cannot be opened.
std::string detect_topography_format(const std::string& path);

Topography read_x3p(const std::string& path);
Topography read_gsf(const std::string& path);
// `channel`: the dataset name under /Measurement; empty: "Surface".
Topography read_datx(const std::string& path, const std::string& channel = "");
// `channel`: the object index (0-based, as text) or object name of a multi-layer file; empty:
// the first object.
Topography read_sur(const std::string& path, const std::string& channel = "");
// `channel`: the channel number N of /N/data or its title (/N/data/title); empty: the lowest N.
// Heights and lengths in the units of si_unit_z / si_unit_xy (unitstr); NaN = not measured.
Topography read_gwy(const std::string& path, const std::string& channel = "");
// `channel`: the height array item (OPD, SAMPLE_DATA, RAW_DATA, "RAW DATA"); empty: the first.
// h = value x Wavelength (nm) / Mult; pixel Pixel_size (mm), dy = Aspect x dx; float values
// >= 1e38 and int16 codes >= 32766 are not measured. Layout as Gwyddion's opdfile.c reads it.
Topography read_opd(const std::string& path, const std::string& channel = "");
// Sensofar PLu topography (measurement type 3), the first layer: float32 heights in um, row by
// row along x, 1000001 = not measured; pixel mppx x mppy (um). Layout as Gwyddion's sensofar.c.
Topography read_plu(const std::string& path);
// Dispatches on `format` ("x3p", "gsf", "datx", "sur", "gwy", "opd", "plu"); throws InputError for others.
Topography read_topography(const std::string& path, const std::string& format, const std::string& channel = "");

// Metres per length unit: m, mm, um / µm, nm, pm, A / Å, and the datx spellings Meters,
// MilliMeters, MicroMeters, NanoMeters, Angstroms. Throws InputError(where, ...) otherwise.
double length_unit_in_metres(const std::string& unit, const std::string& where);

}  // namespace tribosim::numerics
