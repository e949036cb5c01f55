#!/usr/bin/env python3
"""Cut the CMS19 / CD21 test slices from the published (log T, log P) tables.

Usage (from anywhere; the slices are written next to this script unless OUT_DIR is given):

    python3 make_slice.py ORIGINALS_DIR [OUT_DIR]

ORIGINALS_DIR holds the published v1 files TABLE_H_TP_v1, TABLE_HE_TP_v1 and
TABLEEOS_2021_TP_Y0275_v1 / _Y0292_v1 / _Y0297_v1 (Chabrier, Mazevet & Soubiran 2019;
Chabrier & Debras 2021). Each original is checked against its published SHA-256 (the same digests
kelvin's reader checks, `Cms19File::sha256_v1`) before it is cut.

A slice is a rectangular block of the published grid: the isotherms with log T in [t_lo, t_hi]
and, within each, the rows with log P [GPa] in [p_lo, p_hi]. The file's first line (the column
header), the header line of every kept isotherm and every kept row are copied byte for byte, in
their original order; nothing is recomputed or reformatted. The result is itself a table in the
published format on a sub-grid, which kelvin's reader accepts when checksum verification against
the published full files is off.

Writes OUT_DIR/<slice>/<file> for every slice below, copies the authors' two READMEs to OUT_DIR
unchanged, and writes OUT_DIR/SHA256SUMS (sha256sum format, paths relative to OUT_DIR) for all
of them. Standard library only.
"""

import hashlib
import os
import sys

# Published v1 files: SHA-256 and size in bytes.
ORIGINALS = {
    "TABLE_H_TP_v1": ("0215333ff5d727e9059dc474ef2b615e3dee62af5a16a2dab037ee181a2ff892", 8060201),
    "TABLE_HE_TP_v1": ("fae4720798f6189f5d10020a996c264b72d72406be40b15175a0b9799efc932b", 8060200),
    "TABLEEOS_2021_TP_Y0275_v1": ("c4995d114affedddf421b57b847ad4872699e9526f32b4b335013ffcbfb0b938", 8060321),
    "TABLEEOS_2021_TP_Y0292_v1": ("436fe580aac6e8572159b59322bf7baf6afb43ec91630779239698bbeaf57a7d", 8060321),
    "TABLEEOS_2021_TP_Y0297_v1": ("3a07460158c1b7feeea9484a94684148ac94ebc9b6df4b2f194f8024b1aa50bb", 8060321),
}

# The authors' READMEs (format, units, warnings), copied unchanged.
READMES = {
    "README_DirEOS2019": "e3d59753d88a47c5f8455b3a57e649712bd72d9ca8d0213f972678503f95db96",
    "README_DirEOS2021": "06cf2b11ad41d98002de460054b9ec9a45b17868f67551c5fd9869bfa9832cda",
}

ALL = list(ORIGINALS)
H_HE = ["TABLE_H_TP_v1", "TABLE_HE_TP_v1"]

# (directory, files, (log T min, max), (log P [GPa] min, max)); bounds inclusive.
SLICES = [
    # Molecular H2/He gas from 1 bar (log P = -4 GPa) and 158 K up to 10 bar and 631 K: the
    # start of a Jupiter adiabat (165 K at 1 bar), the ideal-gas limit, the additive-volume
    # mixture against CD21 where H-He interactions vanish, the mixing entropy.
    ("cool", ALL, (2.20, 2.80), (-4.20, -3.00)),
    # 0.1-10 Mbar, 3160-12600 K: the pressure-ionisation part of the Jupiter adiabat, where
    # SCvH and CMS19 differ most.
    ("dense", H_HE, (3.50, 4.10), (1.00, 3.00)),
    # 10^7 K, 0.3-30 bar: fully ionised ideal gas, and nodes below log rho = -8 (unphysical).
    ("hot", H_HE, (6.90, 7.10), (-3.50, -1.50)),
]

TOL = 1e-6


def cut(lines, t_range, p_range):
    """The kept lines of one table (a list of byte strings with their line ends)."""
    out = [lines[0]]
    keep_block = False
    for line in lines[1:]:
        text = line.decode("ascii").strip()
        if text.startswith("#"):
            if "log T=" not in text:
                raise SystemExit(f"unexpected comment line {text!r}")
            log_t = float(text.split("log T=")[1])
            keep_block = t_range[0] - TOL <= log_t <= t_range[1] + TOL
            if keep_block:
                out.append(line)
            continue
        if not keep_block or not text:
            continue
        log_p = float(text.split()[1])
        if p_range[0] - TOL <= log_p <= p_range[1] + TOL:
            out.append(line)
    return out


def main():
    if len(sys.argv) not in (2, 3):
        raise SystemExit(__doc__)
    src = sys.argv[1]
    out_dir = sys.argv[2] if len(sys.argv) == 3 else os.path.dirname(os.path.abspath(__file__))
    originals = {}
    for name, (sha, size) in ORIGINALS.items():
        with open(os.path.join(src, name), "rb") as f:
            data = f.read()
        got = hashlib.sha256(data).hexdigest()
        if got != sha or len(data) != size:
            raise SystemExit(f"{name}: SHA-256 {got}, {len(data)} bytes; expected the published v1 file")
        originals[name] = data.splitlines(keepends=True)
    sums = []
    for name, sha in READMES.items():
        with open(os.path.join(src, name), "rb") as f:
            data = f.read()
        if hashlib.sha256(data).hexdigest() != sha:
            raise SystemExit(f"{name}: not the published README")
        with open(os.path.join(out_dir, name), "wb") as f:
            f.write(data)
        sums.append(f"{sha}  {name}\n")
    for sub, files, t_range, p_range in SLICES:
        os.makedirs(os.path.join(out_dir, sub), exist_ok=True)
        for name in files:
            kept = b"".join(cut(originals[name], t_range, p_range))
            rel = f"{sub}/{name}"
            with open(os.path.join(out_dir, rel), "wb") as f:
                f.write(kept)
            sums.append(f"{hashlib.sha256(kept).hexdigest()}  {rel}\n")
            print(f"{rel}: {len(kept)} bytes")
    with open(os.path.join(out_dir, "SHA256SUMS"), "w") as f:
        f.writelines(sums)


if __name__ == "__main__":
    main()
