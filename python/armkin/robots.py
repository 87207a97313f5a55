"""The built-in robots as armkin.Robot objects, with parameters in SI units (m, rad).

    armkin.robots.names()                    # ['rrp', ...]
    armkin.robots.rrp(L1=0.31, d_max=0.5)    # the seed's RRP arm with other lengths or limits
    armkin.robots.builtin("rrp", L2=0.4)
"""

from typing import Any, Dict, List, Optional, Union

from ._armkin import Error, NumericIkOptions, Robot, builtin_robots, make_builtin_robot


def names() -> List[str]:
    """Names of the built-in robots, "rrp" first."""
    return [robot.name for robot in builtin_robots()]


def defaults(name: str) -> Dict[str, float]:
    """The parameters of built-in robot `name` with their SI defaults, as a dict."""
    for robot in builtin_robots():
        if robot.name == name:
            return {p.name: p.value for p in robot.defaults}
    raise Error(f"unknown robot '{name}': expected one of {', '.join(names())}")


def builtin(name: str, *, tool: Union[str, int, None] = None,
            ik_options: Optional[NumericIkOptions] = None, **params: float) -> Robot:
    """Robot of the built-in robot `name`, its parameters overridden by keyword (SI values).
    tool: the frame IK solves for (the last frame by default); ik_options: NumericIkOptions."""
    overrides = {}
    for key, value in params.items():
        try:
            overrides[key] = float(value)
        except (TypeError, ValueError):
            raise Error(f"robot '{name}' parameter {key}: expected a number in SI units (m, rad), "
                        f"got {value!r}") from None
    return Robot(make_builtin_robot(name, overrides), tool=tool, ik_options=ik_options)


def rrp(**params: Any) -> Robot:
    """The seed's spherical RRP arm: parameters L1, L2 (m), theta1_min, theta1_max, theta2_min,
    theta2_max (rad), d_min, d_max (m); defaults L1 = 0.31 m, L2 = 0.30 m, d in [0, 0.3] m."""
    return builtin("rrp", **params)
