"""The EMG analysis from Python (3.2.4): Eq. 3-9 and its fit against scipy's curve_fit, the
PCA against numpy's SVD, the extreme spectra of a two-spectrum mixture, the composition that
derives a muscle's wavelets, intensity -> excitation by hand, and the classical envelope
against scipy's filters."""

import numpy as np
import pytest

import musculotendon as mt

FS = 2000.0


def frequencies():
    return mt.wavelet_intensities(np.zeros(2000), sampling_rate=FS)["centre_frequencies"]


def test_eq_3_9_by_hand():
    # psi(f) = (f / f_c)^(f_c s) exp((1 - f / f_c) f_c s): 1 at f_c; at f = 2 f_c with
    # f_c s = 5, 2^5 e^-5 = 0.2156...
    psi = mt.wavelet_response([0.0, 100.0, 200.0], centre_frequency=100.0, scale=0.05)
    np.testing.assert_allclose(psi, [0.0, 1.0, 32.0 * np.exp(-5.0)], rtol=1e-14)
    with pytest.raises(ValueError, match="scale"):
        mt.wavelet_response([1.0], centre_frequency=100.0, scale=0.0)


def test_the_wavelet_fit_recovers_eq_3_9_as_scipy_does():
    f = frequencies()
    spectrum = 2.5 * mt.wavelet_response(f, centre_frequency=62.32, scale=0.078)
    fit = mt.fit_wavelet(frequencies=f, spectrum=spectrum)
    assert fit["centre_frequency"] == pytest.approx(62.32, rel=1e-6)
    assert fit["scale"] == pytest.approx(0.078, rel=1e-6)
    assert fit["amplitude"] == pytest.approx(2.5, rel=1e-6)
    noisy = spectrum * (1.0 + 0.02 * np.sin(np.arange(len(f)) * 2.7))
    ours = mt.fit_wavelet(frequencies=f, spectrum=noisy)
    optimize = pytest.importorskip("scipy.optimize", reason="scipy does not install on this machine")

    def model(x, amplitude, fc, s):
        return amplitude * (x / fc) ** (fc * s) * np.exp((1.0 - x / fc) * fc * s)

    (amplitude, fc, s), _ = optimize.curve_fit(model, f, noisy, p0=[2.0, 70.0, 0.07], maxfev=20000)
    # The same least-squares minimum (the crate fits the logarithms, scipy the values).
    np.testing.assert_allclose([ours["amplitude"], ours["centre_frequency"], ours["scale"]], [amplitude, fc, s],
                               rtol=1e-6)


def test_pca_is_the_uncentred_svd_and_recovers_a_mixtures_spectra():
    # Two non-negative spectra, each zero where the other is strong (tests/emg.rs).
    f = 10.0 + 40.0 * np.arange(11)
    low = np.array([0.2, 0.8, 1.0, 0.7, 0.4, 0.1, 0, 0, 0, 0, 0])
    high = np.array([0, 0, 0, 0, 0.1, 0.3, 0.6, 1.0, 0.9, 0.5, 0.2])
    i = np.arange(40)
    a = 0.2 + 0.8 * (np.sin(i * 0.37) * 0.5 + 0.5)
    b = 0.2 + 0.8 * (np.cos(i * 0.73 + 1.0) * 0.5 + 0.5)
    spectra = np.outer(a, low) + np.outer(b, high)
    pcs = mt.principal_components(spectra)
    singular = np.linalg.svd(spectra, compute_uv=False)
    np.testing.assert_allclose(pcs["singular_values"], singular[:len(pcs["singular_values"])], rtol=1e-10, atol=1e-12)
    np.testing.assert_allclose(pcs["scores"] @ pcs["components"], spectra, atol=1e-12)
    found_low, found_high = mt.extreme_spectra(pcs, frequencies=f)
    for found, truth in [(found_low, low), (found_high, high)]:
        np.testing.assert_allclose(found, found.sum() / truth.sum() * truth, atol=1e-9)
    with pytest.raises(ValueError, match="components"):
        mt.extreme_spectra({"scores": pcs["scores"]}, frequencies=f)


def test_optimized_wavelets_are_the_fits_of_the_extreme_spectra():
    f = frequencies()
    mg = mt.table_3_2_wavelets("MG")
    low = mt.wavelet_response(f, centre_frequency=mg["low"][0], scale=mg["low"][1])
    high = mt.wavelet_response(f, centre_frequency=mg["high"][0], scale=mg["high"][1])
    i = np.arange(60)
    spectra = np.outer(1.0 + np.sin(i * 0.37), low) + np.outer(1.0 + np.cos(i * 0.73), high)
    spectra /= spectra.sum(axis=1, keepdims=True)
    derived = mt.optimized_wavelets(frequencies=f, spectra=spectra)
    pcs = mt.principal_components(spectra)
    extremes = mt.extreme_spectra(pcs, frequencies=f)
    for key, extreme in zip(["low", "high"], extremes):
        fit = mt.fit_wavelet(frequencies=f, spectrum=extreme)
        assert derived[key] == pytest.approx((fit["centre_frequency"], fit["scale"]), rel=1e-12)
    assert derived["low"][0] < mg["low"][0] * 1.2 and derived["high"][0] > mg["high"][0] * 0.8
    with pytest.raises(ValueError, match="LG"):
        mt.table_3_2_wavelets("SOL")


def test_slow_and_fast_intensities_separate_low_and_high_bursts():
    t = np.arange(int(FS)) / FS
    signal = np.where((t >= 0.2) & (t < 0.4), np.sin(2 * np.pi * 40 * t), 0.0) + \
        np.where((t >= 0.6) & (t < 0.8), np.sin(2 * np.pi * 300 * t), 0.0)
    mg = mt.table_3_2_wavelets("MG")
    out = mt.wavelet_intensities(signal, sampling_rate=FS, wavelets=[mg["low"], mg["high"]])
    slow, fast = out["intensity"]
    assert 0.2 <= np.argmax(slow) / FS < 0.4 and 0.6 <= np.argmax(fast) / FS < 0.8
    np.testing.assert_allclose(out["centre_frequencies"], [mg["low"][0], mg["high"][0]])


def test_intensity_to_excitation_by_hand():
    reference = np.array([0.0, 2.0, 4.0, 1.0])
    peak = mt.reference_peak(reference)
    assert peak == 4.0
    np.testing.assert_allclose(mt.normalized_intensity([1.0, 4.0], reference_peak=peak), [0.25, 1.0])
    np.testing.assert_allclose(mt.excitation([1.0, 4.0, 9.0], reference_peak=peak), [0.5, 1.0, 1.5])
    assert mt.trial_excitation([0.25, 0.25, 1.0, 0.1]) == pytest.approx(np.sqrt(0.4))
    with pytest.raises(ValueError, match="reference_intensity"):
        mt.reference_peak([0.0, -1.0])
    with pytest.raises(ValueError, match="intensity"):
        mt.excitation([1.0, np.nan], reference_peak=1.0)


def test_the_envelope_is_scipys_filters():
    signal = pytest.importorskip("scipy.signal", reason="scipy does not install on this machine")
    rng = np.random.default_rng(3)
    t = np.arange(4000) / FS
    raw = rng.normal(size=t.size) * (0.2 + np.sin(np.pi * t / 2.0) ** 2) * 1e-3
    ours = mt.emg_envelope(raw, sampling_rate=FS)
    band = signal.butter(4, [20.0, 450.0], btype="bandpass", output="sos", fs=FS)
    low = signal.butter(4, 6.0, btype="lowpass", output="sos", fs=FS)
    theirs = np.maximum(signal.sosfiltfilt(low, np.abs(signal.sosfiltfilt(band, raw))), 0.0)
    np.testing.assert_allclose(ours, theirs, rtol=1e-9, atol=1e-15)
    with pytest.raises(ValueError):
        mt.emg_envelope(raw, sampling_rate=800.0)  # the band's top edge above Nyquist


def test_emg_driven_activation_is_lloyd_and_besiers_by_hand():
    rng = np.random.default_rng(5)
    e = np.clip(np.convolve(rng.uniform(0, 1, 300), np.ones(20) / 20, mode="same"), 0, 1)
    dt, c1, c2, a_shape = 1e-3, -0.6, -0.4, -2.0
    model = mt.EmgToActivation(delay=0.005, c1=c1, c2=c2, shape="exponential", shape_factor=a_shape)
    # The delay (5 samples, the first held), the filter u_n = α e_n − β1 u_n−1 − β2 u_n−2 from
    # rest (u = e_0 before the trial), and the shape a = (e^{A u} − 1)/(e^A − 1).
    delayed = np.concatenate([np.full(5, e[0]), e[:-5]])
    b1, b2 = c1 + c2, c1 * c2
    alpha = 1 + b1 + b2
    u = np.empty_like(delayed)
    previous = [delayed[0], delayed[0]]
    for n, x in enumerate(delayed):
        u[n] = alpha * x - b1 * previous[0] - b2 * previous[1]
        previous = [u[n], previous[0]]
    expected = (np.exp(a_shape * u) - 1) / (np.exp(a_shape) - 1)
    np.testing.assert_allclose(model.activation(e, sample_interval=dt), expected, rtol=1e-12, atol=1e-15)
    linear = mt.EmgToActivation(delay=0.0, c1=0.0, c2=0.0)
    np.testing.assert_allclose(linear.activation(e, sample_interval=dt), e, rtol=1e-15)
    piecewise = mt.EmgToActivation(delay=0.0, c1=0.0, c2=0.0, shape="piecewise", shape_factor=0.1)
    a = piecewise.activation(np.linspace(0, 1, 101), sample_interval=dt)
    assert a[0] == pytest.approx(0.0, abs=1e-15) and a[-1] == pytest.approx(1.0) and np.all(np.diff(a) > 0)
    with pytest.raises(ValueError, match="c1"):
        mt.EmgToActivation(delay=0.0, c1=1.0, c2=0.0)
    with pytest.raises(ValueError, match="shape"):
        mt.EmgToActivation(delay=0.0, c1=0.0, c2=0.0, shape="cubic")
    with pytest.raises(ValueError, match="excitation"):
        linear.activation([0.2, 1.3], sample_interval=dt)
