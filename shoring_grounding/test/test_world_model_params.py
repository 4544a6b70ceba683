import math

import pytest

from shoring_grounding.ros.world_model import WorldModelConfigError, publish_rate_hz


def test_publish_rate_defaults_to_10_hz():
    assert publish_rate_hz({}) == 10.0


@pytest.mark.parametrize(
    "value", [0, -1.0, 0.001, math.nan, math.inf, 1e6, "abc", "10", True, None]
)
def test_publish_rate_out_of_range_is_named(value):
    with pytest.raises(WorldModelConfigError, match="~publish_rate_hz"):
        publish_rate_hz({"publish_rate_hz": value})
