"""The committed generated code is exactly what the sympy generator produces."""

import pytest

sympy = pytest.importorskip("sympy")


def test_generated_code_is_current():
    from cranedyn.cable import generate

    assert generate.TARGET.read_text() == generate.render(), (
        "src/cranedyn/cable/_generated.py is stale: run `python -m cranedyn.cable.generate`"
    )
