# Copyright 2026 aeroassist_ros maintainers
# SPDX-License-Identifier: Apache-2.0
"""
The one door that converts core-level numbers to ROS messages and back.

Everything that crosses the ROS boundary goes through here: time, named vectors, sampled
profiles, the vehicle state, node statuses, and the change from the aerospace frames of the
core to the ROS frames of REP-103. The functions are pure (no node, no clock); incoming messages
are checked, and a NaN or an infinity raises a :class:`ValueError` naming the field. Callers
import this package (``from . import convert; convert.odometry_from_state(...)``); the modules
behind it hold one kind each:

- :mod:`.stamps` -- float seconds, ``builtin_interfaces/Time`` and ``Duration``, integer
  nanoseconds, ``rosgraph_msgs/Clock``;
- :mod:`.frames` -- body FRD <-> FLU, local NED <-> ENU, ROS orientations ``(x, y, z, w)`` built
  on the core's quaternion of a direction-cosine matrix;
- :mod:`.vectors` -- named vectors <-> ``sensor_msgs/JointState`` (the demo's lockstep, and
  the graph's topics in bags recorded before the interface package);
- :mod:`.vehicle` -- the lockstep's state (x, impulse excess, step) <->
  ``aeroassist_msgs/VehicleState`` and controls <-> ``aeroassist_msgs/VehicleControls``;
- :mod:`.commands` -- the inverse simulation's commands -> ``aeroassist_msgs/GuidanceCommands``;
- :mod:`.flight` -- the core's flight vector -> ``aeroassist_msgs/FlightOutputs``;
- :mod:`.transforms` -- ``/tf`` (``earth`` -> ``base_link``) and ``/tf_static`` (``earth`` ->
  ``local_enu``) as ``tf2_msgs/TFMessage``;
- :mod:`.profiles` -- sampled profiles <-> ``trajectory_msgs/JointTrajectory``;
- :mod:`.plans` -- the planning action ``aeroassist_msgs/action/PlanPlaneChange``: goal ->
  planner request, IPOPT iteration -> feedback, plan summary -> ``PlanSummary``, plan profiles
  -> the ``guidance/profile`` trajectory;
- :mod:`.state` -- vehicle state -> ``nav_msgs/Odometry`` (and back), planned positions ->
  ``nav_msgs/Path`` of ECEF poses;
- :mod:`.navsat` -- ECEF position -> WGS-84 geodetic coordinates -> ``sensor_msgs/NavSatFix``;
- :mod:`.status` -- a node's status <-> ``diagnostic_msgs/DiagnosticArray`` (the record itself:
  :mod:`aeroassist_ros.bags.status`);
- :mod:`.codec` -- fixed-layout CDR bytes of the per-step messages of the lockstep, and the
  leading stamp of a serialized message;
- :mod:`.checks` -- the checks of incoming numbers shared by the above.

Message layouts: DESIGN.md section 2, "Messages".
"""

from .checks import check_rotation, finite_array, finite_scalar, finite_vector3
from .codec import clock_codec, FixedLayoutCodec, joint_state_codec, JointStateCodec, stamp_of_cdr
from .commands import (COMMAND_FIELDS, guidance_commands_codec, GuidanceCommandsCodec,
                       SATURATION_FIELDS)
from .flight import (FLIGHT_LIMIT_FIELDS, FLIGHT_OUTPUT_FIELDS, flight_outputs_codec,
                     FlightOutputsCodec)
from .frames import (BODY_FRAME, dcm_from_ros_quaternion, EARTH_FRAME, ENU_FROM_NED,
                     enu_from_ned, FLU_FROM_FRD, flu_from_frd, frd_from_flu, ned_from_enu,
                     orientation_enu_from_ned, ros_quaternion_from_dcm)
from .navsat import (ecef_from_geodetic, geodetic_from_ecef, navsat_codec, navsat_from_position,
                     NAVSAT_VALUES, navsat_values, position_from_navsat, WGS84_A_M, WGS84_E2,
                     WGS84_F)
from .plans import (plan_feedback, plan_profile, plan_request_from_goal, plan_result,
                    plan_summary_from_summary, plan_trajectory, PlanRequest,
                    replan_of_trajectory, replan_trajectory)
from .profiles import joint_trajectory_from_profile, profile_from_joint_trajectory, ProfileSeries
from .stamps import (clock_from_seconds, duration_from_seconds, nanoseconds_from_seconds,
                     nanoseconds_from_time, NS_PER_S, seconds_from_duration,
                     seconds_from_nanoseconds, seconds_from_time, time_from_nanoseconds,
                     time_from_seconds)
from .state import (odometry_codec, odometry_from_state, ODOMETRY_VALUES, odometry_values,
                    odometry_values_of_state, path_from_positions, positions_from_path,
                    state_from_odometry, VehicleState)
from .status import (diagnostic_array_from_status, NodeStatus, status_from_diagnostic_array,
                     STATUS_LEVELS)
from .transforms import (LOCAL_ENU_FRAME, local_enu_transform, local_enu_values,
                         tf_codec, transform_message, TRANSFORM_VALUES)
from .vectors import (joint_state_from_named, named_from_joint_state, NamedVector,
                      vector_from_joint_state)
from .vehicle import (THRUST_MODES, values_of_vehicle_state, vehicle_controls_codec,
                      VEHICLE_CONTROLS_FIELDS, vehicle_state_codec, VEHICLE_STATE_FIELDS,
                      vehicle_state_message, VehicleControlsCodec, VehicleStateCodec)

__all__ = [
    'NS_PER_S', 'EARTH_FRAME', 'BODY_FRAME', 'FLU_FROM_FRD', 'ENU_FROM_NED',
    'nanoseconds_from_seconds', 'seconds_from_nanoseconds',
    'time_from_seconds', 'seconds_from_time', 'time_from_nanoseconds', 'nanoseconds_from_time',
    'duration_from_seconds', 'seconds_from_duration', 'clock_from_seconds',
    'flu_from_frd', 'frd_from_flu', 'enu_from_ned', 'ned_from_enu',
    'ros_quaternion_from_dcm', 'dcm_from_ros_quaternion', 'orientation_enu_from_ned',
    'NamedVector', 'joint_state_from_named', 'named_from_joint_state', 'vector_from_joint_state',
    'ProfileSeries', 'joint_trajectory_from_profile', 'profile_from_joint_trajectory',
    'VehicleState', 'odometry_from_state', 'state_from_odometry',
    'navsat_from_position', 'position_from_navsat', 'geodetic_from_ecef',
    'ecef_from_geodetic', 'WGS84_A_M', 'WGS84_F', 'WGS84_E2',
    'stamp_of_cdr', 'FixedLayoutCodec', 'JointStateCodec', 'joint_state_codec', 'clock_codec',
    'FLIGHT_OUTPUT_FIELDS', 'FLIGHT_LIMIT_FIELDS', 'FlightOutputsCodec', 'flight_outputs_codec',
    'ODOMETRY_VALUES', 'odometry_values', 'odometry_values_of_state', 'odometry_codec',
    'NAVSAT_VALUES', 'navsat_values', 'navsat_codec',
    'path_from_positions', 'positions_from_path',
    'STATUS_LEVELS', 'NodeStatus', 'diagnostic_array_from_status', 'status_from_diagnostic_array',
    'check_rotation', 'finite_array', 'finite_scalar', 'finite_vector3',
    'PlanRequest', 'plan_request_from_goal', 'plan_feedback', 'plan_summary_from_summary',
    'plan_profile', 'plan_trajectory', 'plan_result', 'replan_of_trajectory', 'replan_trajectory',
    'VEHICLE_STATE_FIELDS', 'VEHICLE_CONTROLS_FIELDS', 'THRUST_MODES', 'VehicleStateCodec',
    'vehicle_state_codec', 'vehicle_state_message', 'values_of_vehicle_state',
    'VehicleControlsCodec', 'vehicle_controls_codec',
    'COMMAND_FIELDS', 'SATURATION_FIELDS', 'GuidanceCommandsCodec', 'guidance_commands_codec',
    'LOCAL_ENU_FRAME', 'TRANSFORM_VALUES', 'tf_codec', 'transform_message', 'local_enu_values',
    'local_enu_transform',
]
