import pytest

from lighteditor.scene.attenuation import OGRE_TABLE, match_row, row_for_distance


def test_table_has_the_seed_rows():
    assert [r.distance for r in OGRE_TABLE] == [7, 13, 20, 32, 50, 65, 100, 160, 200, 325, 600, 3250]
    assert row_for_distance(7).coefficients == (1.0, 0.7, 1.8)
    assert row_for_distance(50).coefficients == (1.0, 0.09, 0.032)
    assert row_for_distance(3250).coefficients == (1.0, 0.0014, 0.000007)
    assert all(r.constant == 1.0 for r in OGRE_TABLE)


def test_lookups_both_ways():
    for row in OGRE_TABLE:
        assert row_for_distance(row.distance) is row
        assert match_row(*row.coefficients) is row
    assert match_row(1.0, 0.09, 0.033) is None        # custom
    assert match_row(2.0, 0.09, 0.032) is None
    with pytest.raises(KeyError, match="valid: 7, 13"):
        row_for_distance(51)


def test_attenuation_at_nominal_range_is_about_one_percent():
    # the seed's rows leave 1.1 to 1.3 % of the light at their own distances
    for row in OGRE_TABLE:
        att = 1.0 / (row.constant + row.linear * row.distance + row.quadratic * row.distance**2)
        assert 0.005 < att < 0.02
