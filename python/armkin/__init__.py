"""armkin: kinematics of robot arms, from C++ (SI units throughout: metres, radians).

    import armkin
    robot = armkin.robots.rrp(L1=0.31)            # or load_urdf("ur5.urdf", tip="tool0")
    pose = robot.fk([armkin.rad(130), armkin.rad(10), 0.020])
    result = robot.ik(pose.position)              # result.status, result.solutions[0].q
    q, status = robot.ik_batch(points)            # points: (N, 3) array, m

Bad input raises armkin.Error (a ValueError) with the C++ message; expected numerical outcomes
(unreachable, singular, outside the limits, not converged) are an IkStatus, never an exception.
"""

import os as _os
from typing import List as _List, Optional as _Optional, Union as _Union

import numpy as _np
import numpy.typing as _npt

from ._armkin import __version__  # "major.minor.patch", as the C++ project's
from ._armkin import (
    BuiltinRobot,
    ChainSelection,
    Data,
    DhConvention,
    DhRow,
    DhTable,
    Error,
    Frame,
    IkResult,
    IkSolution,
    IkStatus,
    IkTarget,
    Joint,
    Manipulability,
    JacobianFrame,
    JointType,
    Mimic,
    Model,
    NumericIk,
    NumericIkOptions,
    Parameter,
    Pose,
    Robot,
    RrpIk,
    RrpParameters,
    RrpStructure,
    builtin_robots,
    check_configuration,
    detect_rrp,
    dh_link_transform,
    forward_kinematics,
    frame_jacobian,
    load_dh_file,
    load_dh_string,
    load_urdf_file,
    load_urdf_string,
    make_builtin_robot,
    make_dh_model,
    make_rrp_model,
    manipulability,
    parse_dh_table,
    quaternion_from_rotation,
    read_dh_file,
    relative_pose,
    rotation_distance,
    rotation_from_rpy,
    rpy_from_rotation,
    rrp_fk_batch,
    rrp_ik_batch,
    rrp_tool_position,
    urdf_leaf_links,
    within_limits,
)
from ._armkin import (  # motion over time (docs/motion.md)
    CartesianTrajectory,
    JointTrajectory,
    default_motion_limits,
    plan_cartesian_path,
)
from ._armkin import urdf_velocity_limits as _urdf_velocity_limits
from . import robots
from .units import deg, rad


def _field_repr(self):
    """ClassName(field=value, ...) from the class's properties, each value cut to 60 characters."""
    fields = []
    for name, attribute in type(self).__dict__.items():
        if name.startswith("_") or not isinstance(attribute, property):
            continue
        text = repr(getattr(self, name))
        fields.append(f"{name}={text if len(text) <= 60 else text[:57] + '...'}")
    return f"{type(self).__name__}({', '.join(fields)})"


# Every bound class prints its fields rather than "<armkin._armkin.X object at 0x...>".
for _cls in [v for v in list(globals().values()) if isinstance(v, type)]:
    if _cls.__module__ == "armkin._armkin" and _cls.__repr__ is object.__repr__:
        setattr(_cls, "__repr__", _field_repr)


def load_urdf(
    path: "_Union[str, _os.PathLike[str]]",
    base: _Optional[str] = None,
    tip: _Optional[str] = None,
    ik_options: _Optional[NumericIkOptions] = None,
    notes: _Optional[_List[str]] = None,
) -> Robot:
    """Robot of the chain base -> tip of a URDF file (base: the URDF root link by default; tip: the
    default tip, the single deepest leaf holding every moving joint). ik_options: NumericIkOptions.
    notes, when a list, receives the loader's notes (mimic changes, urdfdom warnings)."""
    chain = ChainSelection(base or "", tip or "")
    model = load_urdf_file(_os.fspath(path), chain, notes)
    return Robot(model, ik_options=ik_options)


def urdf_velocity_limits(
    path: "_Union[str, _os.PathLike[str]]", model: Model
) -> "_npt.NDArray[_np.float64]":
    """The <limit velocity> of each joint of model from the URDF file at path (rad/s, m/s; inf
    where the URDF gives none)."""
    return _urdf_velocity_limits(_os.fspath(path), model)


def load_dh(
    path: "_Union[str, _os.PathLike[str]]", ik_options: _Optional[NumericIkOptions] = None
) -> Robot:
    """Robot of a DH table file (the format of docs/models.md); ik_options: NumericIkOptions."""
    return Robot(load_dh_file(_os.fspath(path)), ik_options=ik_options)


__all__ = [name for name in dir() if not name.startswith("_")]
