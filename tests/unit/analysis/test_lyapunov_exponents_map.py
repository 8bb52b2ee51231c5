"""HQRB on the constant map "A" of von Bremen, Udwadia & Proskurowski (1997), section 6.3
of digest part 2: 1000 iterations against 100-digit values of the same QR method."""
import mpmath
import numpy as np
import pytest

from dynco.compiler.analysis.lyapunov_exponents import HouseholderQR, map_exponents

ITERATIONS = 1000
DIGEST_TABLE = {
    # mu: chi_1..chi_4 after 1000 iterations, mpmath with 100 digits (digest part 2, 6.3)
    1e-1: (2.303116893130749, -5.127094221334626e-4, -2.302476501961176, -4.605297867735531),
    1e-3: (2.303037688511464, -4.513944141219746e-4, -6.907651008449850, -9.210445843611766),
    1e-5: (2.303037033700125, -4.519286069674802e-4, -11.51282011545357, -13.81561591958004),
    1e-7: (2.303037027165983, -4.519340509379019e-4, -16.11799029055266, -18.42078610447902),
    1e-8: (2.303037027106583, -4.519341004378e-4, -18.42057538344771, -20.72337119746317),
}


def map_a(mu):
    """The perturbed transposed companion matrix of (l-10)(l-1)(l-mu)(l-mu/10)."""
    return [[(110 + 11 * mu) / 10, 1, 0, 0],
            [-(100 + 121 * mu) / 10, 0, 1, 0],
            [(110 + 11 * mu) * mu / 10, 0, 0, 1],
            [-mu ** 2, 0, 0, 0]]


@pytest.mark.parametrize("mu", sorted(DIGEST_TABLE))
def test_hqrb_reproduces_the_100_digit_exponents_of_map_a(mu):
    a = np.array(map_a(mu), dtype=float)
    chi = map_exponents((a for _ in range(ITERATIONS)), 4)
    np.testing.assert_allclose(chi, DIGEST_TABLE[mu], rtol=1e-10, atol=1e-13)


def _mpmath_qr_exponents(a, iterations, digits=60):
    """The same QR method in mpmath (Gram-Schmidt is exact enough at 60 digits)."""
    with mpmath.workdps(digits):
        a = mpmath.matrix(a)
        q = mpmath.eye(4)
        sums = [mpmath.mpf(0)] * 4
        for _ in range(iterations):
            q, r = mpmath.qr(a * q)
            sums = [s + mpmath.log(abs(r[k, k])) for k, s in enumerate(sums)]
        return [float(s / iterations) for s in sums]


def test_hqrb_agrees_with_high_precision_qr_at_a_point_outside_the_table():
    mu = 3e-6
    exact = _mpmath_qr_exponents([[mpmath.mpf(v) for v in row] for row in map_a(mpmath.mpf(mu))],
                                 200)
    chi = map_exponents((np.array(map_a(mu)) for _ in range(200)), 4)
    np.testing.assert_allclose(chi, exact, rtol=1e-10)


def test_an_exponent_per_unit_time_divides_by_the_interval():
    qr = HouseholderQR(2)
    for _ in range(5):
        qr.push(np.diag([np.exp(0.2), np.exp(-0.6)]))
    np.testing.assert_allclose(qr.exponents(step=0.2), [1.0, -3.0])
