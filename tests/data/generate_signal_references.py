#!/usr/bin/env python3
"""Writes the reference values that tests/signal.rs compares the crate's
signal conditioning (`musculotendon::signal`) with: scipy.signal's
Butterworth designs as second-order sections, sosfilt, sosfiltfilt (default
odd padding) and iirnotch with filtfilt, on a fixed test signal.

Usage (from the repository root):  python3 tests/data/generate_signal_references.py

It runs in tests/data/.venv (the same virtual environment as
generate_references.py, created there if missing, with scipy pinned below)
and writes tests/data/signal_*.csv, which are committed: `cargo test` does not
need Python.
"""
import os
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
PINS = ["numpy", "scipy==1.17.1"]
SCRIPT = "generate_signal_references.py"

# Filters: (name, order, btype, cut-offs in Hz, sampling rate in Hz).
FILTERS = [
    ("lowpass_2_6hz_100hz", 2, "lowpass", [6.0], 100.0),
    ("lowpass_4_6hz_100hz", 4, "lowpass", [6.0], 100.0),
    ("lowpass_3_10hz_1000hz", 3, "lowpass", [10.0], 1000.0),
    ("highpass_4_20hz_2000hz", 4, "highpass", [20.0], 2000.0),
    ("highpass_5_30hz_2000hz", 5, "highpass", [30.0], 2000.0),
    ("bandpass_2_20_450hz_2000hz", 2, "bandpass", [20.0, 450.0], 2000.0),
    ("bandpass_4_10_500hz_2000hz", 4, "bandpass", [10.0, 500.0], 2000.0),
    ("bandstop_2_45_55hz_1000hz", 2, "bandstop", [45.0, 55.0], 1000.0),
]


# Savitzky–Golay settings: (window, polynomial order, derivative, sample interval).
SAVGOL = [(5, 2, 0, 1.0), (11, 3, 0, 1.0), (21, 4, 1, 0.01), (9, 2, 2, 0.005), (51, 5, 1, 0.001)]


def main():
    import numpy as np
    import scipy
    from scipy import signal

    sys.path.insert(0, HERE)
    from generate_references import write

    versions = f"scipy {scipy.__version__}, numpy {np.__version__}"
    n = 600
    t = np.arange(n)
    # A test signal with slow and fast content, a step and a ramp (deterministic).
    x = (np.sin(2 * np.pi * t / 97.0) + 0.4 * np.sin(2 * np.pi * t / 7.3) + 0.2 * np.sin(2 * np.pi * t / 2.9)
         + 0.3 * (t > 300) + 0.001 * t)
    rows = []
    for name, order, btype, cut, fs in FILTERS:
        sos = signal.butter(order, cut if len(cut) > 1 else cut[0], btype=btype, output="sos", fs=fs)
        forward = signal.sosfilt(sos, x)
        both = signal.sosfiltfilt(sos, x)
        for i in range(n):
            rows.append((FILTERS.index((name, order, btype, cut, fs)), i, x[i], forward[i], both[i]))
    write(
        "signal_butterworth.csv",
        ["filter", "sample", "input", "sosfilt", "sosfiltfilt"],
        rows,
        versions,
        "scipy.signal.butter(order, Wn, btype, output='sos', fs), sosfilt and sosfiltfilt of a test signal; "
        "filters (index: name, order, btype, cut-offs Hz, fs Hz): "
        + "; ".join(f"{k}: {v[0]} {v[1]} {v[2]} {v[3]} {v[4]}" for k, v in enumerate(FILTERS)),
        script=SCRIPT,
    )
    # The notch: iirnotch(50 Hz, Q = 30, fs = 1000) by filtfilt.
    b, a = signal.iirnotch(50.0, 30.0, fs=1000.0)
    notched = signal.filtfilt(b, a, x)
    write(
        "signal_notch.csv",
        ["sample", "input", "filtfilt"],
        [(i, x[i], notched[i]) for i in range(n)],
        versions,
        "scipy.signal.iirnotch(50, 30, fs=1000) and filtfilt(b, a, x) of the same test signal; b and a: "
        + " ".join(repr(float(v)) for v in (*b, *a)),
        script=SCRIPT,
    )
    # Savitzky–Golay (mode "interp", the default): (window, order, derivative, delta).
    rows = []
    for k, (w, p, d, delta) in enumerate(SAVGOL):
        y = signal.savgol_filter(x, w, p, deriv=d, delta=delta)
        rows.extend((k, i, float(x[i]), float(y[i])) for i in range(n))
    write(
        "signal_savgol.csv",
        ["setting", "sample", "input", "savgol_filter"],
        rows,
        versions,
        "scipy.signal.savgol_filter(x, window, polyorder, deriv, delta) of the same test signal; settings "
        "(index: window, order, derivative, delta): "
        + "; ".join(f"{k}: {v[0]} {v[1]} {v[2]} {v[3]}" for k, v in enumerate(SAVGOL)),
        script=SCRIPT,
    )


if __name__ == "__main__":
    sys.path.insert(0, HERE)
    from generate_references import main_in_venv

    main_in_venv(PINS, __file__, main)
