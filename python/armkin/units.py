"""Angle conversions for inputs and outputs: armkin itself takes and gives radians."""

import math
from typing import Union

import numpy as np
import numpy.typing


def rad(degrees: numpy.typing.ArrayLike) -> Union[float, numpy.typing.NDArray[np.float64]]:
    """Radians of an angle in degrees: rad(90) == pi / 2; arrays and lists convert elementwise."""
    if isinstance(degrees, (int, float)):
        return math.radians(degrees)
    return np.radians(np.asarray(degrees, dtype=float))


def deg(radians: numpy.typing.ArrayLike) -> Union[float, numpy.typing.NDArray[np.float64]]:
    """Degrees of an angle in radians: deg(pi) == 180; arrays and lists convert elementwise."""
    if isinstance(radians, (int, float)):
        return math.degrees(radians)
    return np.degrees(np.asarray(radians, dtype=float))
