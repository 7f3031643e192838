import pytest

from cranedyn.structure import assemble, modes, reduce, t8063

from .._shared import shared_value


@pytest.fixture(scope="session")
def crane():
    """The default T8063 model with its K and M (built once per test process)."""
    m = t8063()
    K, M = assemble(m)
    return m, K, M


@pytest.fixture(scope="session")
def full_modes(crane):
    """The lowest 100 modes of the full model (omega, Phi): 7 s of CPU, solved once per
    test run and read back (bit for bit: pickled float64) by the other xdist worker."""
    m, K, M = crane
    return shared_value("t8063-full-modes-100", lambda: modes(m, 100, K, M))


@pytest.fixture(scope="session")
def reduced(crane, full_modes):
    """Reduced T8063: 100 modes + vertical static correction at every track station + gravity."""
    m, K, M = crane
    return reduce(m, n_modes=100, static_correction=True, K=K, M=M, eig=full_modes)


@pytest.fixture(scope="session")
def truncated(crane, full_modes):
    """Plain modal truncation (100 modes, no correction vectors)."""
    m, K, M = crane
    return reduce(
        m, n_modes=100, static_correction=False, gravity_correction=False, K=K, M=M, eig=full_modes
    )
