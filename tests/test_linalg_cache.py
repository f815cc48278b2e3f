"""scipy.linalg's results kept on disk (components.models.linalg): the same bits, and a warm
process reads them without importing scipy."""
import numpy as np
import scipy.linalg

from components.models import linalg
from tests.probes import warm_without_scipy

A = np.array([[0.0, 1.0], [-4.0, -4.0]])  # a Dryden channel's block: a double pole
Q = -np.outer([0.0, 1.0], [0.0, 1.0])


def test_results_are_scipys_and_read_back_to_the_bit(tmp_path, monkeypatch):
    monkeypatch.setenv("TRIFLAP_CACHE", str(tmp_path))
    first = linalg.expm(A * 0.02), linalg.solve_continuous_lyapunov(A, Q)
    assert len(list(tmp_path.glob("linalg-*.npy"))) == 2
    again = linalg.expm(A * 0.02), linalg.solve_continuous_lyapunov(A, Q)
    assert np.array_equal(first[0], scipy.linalg.expm(A * 0.02))
    assert np.array_equal(first[1], scipy.linalg.solve_continuous_lyapunov(A, Q))
    assert all(np.array_equal(a, b) for a, b in zip(first, again))
    assert not np.array_equal(linalg.expm(A * 0.01), first[0])  # another argument, another key


def test_a_kept_result_needs_no_scipy(tmp_path):
    kept = warm_without_scipy("from components.models import linalg\nimport numpy as np",
                              "print(linalg.expm(np.array([[-2.0]]))[0, 0])", tmp_path)
    assert abs(float(kept) - np.exp(-2.0)) < 1e-15
