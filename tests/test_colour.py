import pytest

from lighteditor.scene.colour import kelvin_to_linear_srgb, linear_to_srgb, srgb_to_linear


def test_black_body_colours():
    warm = kelvin_to_linear_srgb(2000)
    assert warm[0] == 1.0 and warm[0] > warm[1] > warm[2]          # candle: orange
    white = kelvin_to_linear_srgb(6500)
    assert min(white) > 0.9                                       # near D65: white
    cold = kelvin_to_linear_srgb(20000)
    assert cold[2] == 1.0 and cold[2] > cold[1] > cold[0]          # blue sky
    for t in (1000, 1500, 3000, 5000, 10000, 40000):
        c = kelvin_to_linear_srgb(t)
        assert max(c) == 1.0 and min(c) >= 0.0
    # monotone: the blue share grows with temperature
    blues = [kelvin_to_linear_srgb(t)[2] / kelvin_to_linear_srgb(t)[0] for t in (1000, 2000, 4000, 8000, 16000)]
    assert blues == sorted(blues)


@pytest.mark.parametrize("t", [999, 40001, float("nan")])
def test_temperature_range(t):
    with pytest.raises(ValueError, match="between 1000 K and 40000 K"):
        kelvin_to_linear_srgb(t)


def test_srgb_round_trip():
    for x in (0.0, 0.001, 0.04, 0.2, 0.5, 1.0):
        assert abs(srgb_to_linear(linear_to_srgb(x)) - x) < 1e-12
