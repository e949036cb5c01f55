"""kelvin.eos and kelvin.opacity: vectorised, the numbers `kelvin eos` prints."""

import numpy as np

import kelvin


def _cli_eos(cli, p_bar, t_k):
    out = {}
    for line in cli("eos", "--p-bar", p_bar, "--t-k", t_k).stdout.splitlines()[1:]:
        parts = line.split()
        if len(parts) >= 2:
            out.setdefault((parts[0], parts[2] if len(parts) > 2 else ""), parts[1])
    return out


def test_eos_matches_the_cli_at_every_point(cli):
    p = np.array([[1.0, 1.0e3], [1.0e5, 3.0e6]])
    t = np.array([[1000.0, 3000.0], [8000.0, 2.0e4]])
    e = kelvin.eos(p, t)
    assert e["rho_cgs"].shape == (2, 2)
    for i in np.ndindex(p.shape):
        ref = _cli_eos(cli, p[i], t[i])
        assert float(f"{e['rho_cgs'][i]:.6e}") == float(ref[("rho", "g")])
        assert f"{e['s_kb'][i]:.6f}" == ref[("s", "k_B/baryon")]
        assert f"{e['grad_ad'][i]:.6f}" == ref[("grad_ad", "")]
        assert f"{e['mu'][i]:.6f}" == ref[("mu", "m_u")]


def test_eos_broadcasts_and_refuses_bad_points():
    e = kelvin.eos([1.0, -1.0, np.nan], 1000.0)
    assert e["rho_cgs"].shape == (3,)
    assert np.isfinite(e["rho_cgs"][0]) and np.isnan(e["rho_cgs"][1:]).all()
    # ideal gas check at low density: rho = P mu m_u / (k T) within 1 %
    k_b, m_u = 1.380649e-16, 1.66053906660e-24
    rho_ideal = 1.0e6 * e["mu"][0] * m_u / (k_b * 1000.0)
    assert abs(e["rho_cgs"][0] / rho_ideal - 1) < 0.01


def test_opacity_is_positive_and_vectorised():
    k = kelvin.opacity(np.logspace(-8, -2, 4), np.array([500.0, 1000.0, 3000.0, 1.0e4]))
    assert k["kappa_cm2_g"].shape == (4,)
    assert (k["kappa_cm2_g"] > 0).all()
    assert k["frac_lowt"][0] > 0.99 and k["frac_lowt"][-1] < 0.01
