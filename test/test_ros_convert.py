# Copyright 2026 aeroassist_ros maintainers
# SPDX-License-Identifier: Apache-2.0
"""
Core <-> message conversion: time, frames (FRD/FLU, NED/ENU), named vectors, profiles, state.

Known rotations are worked out by hand from the frame definitions (REP-103/105 and the core's
NED/FRD), not taken from the module's output.
"""

import math

from aeroassist_ros.core.earth.constants import EARTH_RADIUS_M, EARTH_ROTATION_RATE_RAD_S
from aeroassist_ros.ros import convert as cv
from builtin_interfaces.msg import Time
from nav_msgs.msg import Odometry
import numpy as np
import pytest
from rclpy.serialization import deserialize_message, serialize_message
from rosgraph_msgs.msg import Clock
from sensor_msgs.msg import JointState

S2 = math.sqrt(0.5)
#: Local NED at latitude 0, longitude 0, in ECEF components (rows): north = +z_E,
#: east = +y_E, down = -x_E. It is dcm_NE there.
DCM_NE_AT_ORIGIN = np.array([[0.0, 0.0, 1.0], [0.0, 1.0, 0.0], [-1.0, 0.0, 0.0]])


def _rz(angle):
    c, s = math.cos(angle), math.sin(angle)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


# -- time -----------------------------------------------------------------------------------------

@pytest.mark.parametrize('t_s, sec, nanosec', [
    (0.0, 0, 0), (1.5, 1, 500_000_000), (0.1, 0, 100_000_000), (-0.25, -1, 750_000_000),
    (2.0 - 1e-10, 2, 0), (123.000000001, 123, 1)])
def test_time_from_seconds_known_values(t_s, sec, nanosec):
    stamp = cv.time_from_seconds(t_s)
    assert (stamp.sec, stamp.nanosec) == (sec, nanosec)


def test_time_round_trips():
    rng = np.random.default_rng(5)
    for t_s in rng.uniform(-1e4, 1e4, 200):
        assert abs(cv.seconds_from_time(cv.time_from_seconds(t_s)) - t_s) <= 0.5e-9 + 1e-12
    for t_ns in rng.integers(-2**40, 2**40, 200):
        stamp = cv.time_from_nanoseconds(int(t_ns))
        assert 0 <= stamp.nanosec < cv.NS_PER_S
        assert cv.nanoseconds_from_time(stamp) == t_ns
    assert cv.nanoseconds_from_seconds(cv.seconds_from_nanoseconds(1_234_567_891)) == 1_234_567_891
    duration = cv.duration_from_seconds(-1.25)
    assert (duration.sec, duration.nanosec) == (-2, 750_000_000)
    assert cv.seconds_from_duration(duration) == -1.25
    assert cv.clock_from_seconds(3.5).clock == Time(sec=3, nanosec=500_000_000)


@pytest.mark.parametrize('bad', [math.nan, math.inf, -math.inf])
def test_time_rejects_non_finite(bad):
    with pytest.raises(ValueError, match='time'):
        cv.time_from_seconds(bad)


def test_time_rejects_out_of_int32_range():
    with pytest.raises(ValueError, match='int32'):
        cv.time_from_seconds(2.0**31)


# -- frames ---------------------------------------------------------------------------------------

def test_frame_changes_flip_the_right_axes():
    np.testing.assert_array_equal(cv.flu_from_frd([1.0, 2.0, 3.0]), [1.0, -2.0, -3.0])
    np.testing.assert_array_equal(cv.enu_from_ned([1.0, 2.0, 3.0]), [2.0, 1.0, -3.0])
    rows = np.arange(12.0).reshape(4, 3)
    np.testing.assert_array_equal(cv.frd_from_flu(cv.flu_from_frd(rows)), rows)
    np.testing.assert_array_equal(cv.ned_from_enu(cv.enu_from_ned(rows)), rows)
    # Both frames of each pair are right-handed: the changes are proper rotations.
    assert np.linalg.det(cv.FLU_FROM_FRD) == pytest.approx(1.0)
    assert np.linalg.det(cv.ENU_FROM_NED) == pytest.approx(1.0)


def test_quaternion_of_known_rotations():
    np.testing.assert_allclose(cv.ros_quaternion_from_dcm(np.eye(3)), [0, 0, 0, 1])
    np.testing.assert_allclose(cv.ros_quaternion_from_dcm(_rz(math.pi / 2)), [0, 0, S2, S2],
                               atol=1e-15)
    rng = np.random.default_rng(1)
    for _ in range(20):
        q = rng.normal(size=4)
        q /= np.linalg.norm(q)
        dcm = cv.dcm_from_ros_quaternion(q)
        np.testing.assert_allclose(cv.ros_quaternion_from_dcm(dcm), q * np.sign(q[3]), atol=1e-12)


def test_quaternion_and_dcm_are_validated():
    with pytest.raises(ValueError, match='not a unit quaternion'):
        cv.dcm_from_ros_quaternion([0.0, 0.0, 0.0, 2.0])
    with pytest.raises(ValueError, match=r'quaternion\[3\] \(w\)'):
        cv.dcm_from_ros_quaternion([0.0, 0.0, 0.0, math.nan])
    with pytest.raises(ValueError, match='not a rotation matrix'):
        cv.ros_quaternion_from_dcm(np.diag([1.0, 1.0, -1.0]))


def test_orientation_relative_to_enu_heading_north_is_yaw_90_deg():
    # Body FRD aligned with NED (level, heading north): FLU forward = north = ENU y, so the
    # REP-103 yaw (from east, counterclockwise) is +90 deg about ENU z.
    np.testing.assert_allclose(cv.orientation_enu_from_ned(np.eye(3)), [0, 0, S2, S2],
                               atol=1e-15)
    # Heading east (yaw 90 deg in NED, about down): ENU yaw 0.
    dcm_BN_east = _rz(math.pi / 2).T
    np.testing.assert_allclose(cv.orientation_enu_from_ned(dcm_BN_east), [0, 0, 0, 1],
                               atol=1e-15)


# -- odometry -------------------------------------------------------------------------------------

def test_odometry_of_a_level_northbound_vehicle_at_lat0_lon0():
    r_BE_E = np.array([EARTH_RADIUS_M + 80e3, 0.0, 0.0])
    dcm_BE = DCM_NE_AT_ORIGIN  # body FRD = local NED
    v_BE_B = np.array([7000.0, 0.0, 0.0])
    omega_BI_B = dcm_BE @ np.array([0.0, 0.0, EARTH_ROTATION_RATE_RAD_S])  # fixed in E
    msg = cv.odometry_from_state(12.5, r_BE_E, dcm_BE, v_BE_B, omega_BI_B)
    assert msg.header.frame_id == 'earth' and msg.child_frame_id == 'base_link'
    assert (msg.header.stamp.sec, msg.header.stamp.nanosec) == (12, 500_000_000)
    assert msg.pose.pose.position.x == r_BE_E[0]
    # FLU axes in ECEF: forward = north = +z_E, left = west = -y_E, up = +x_E: a rotation by pi
    # about (x_E + z_E)/sqrt(2), quaternion (1/sqrt2, 0, 1/sqrt2, 0) up to sign.
    q = msg.pose.pose.orientation
    q = np.array([q.x, q.y, q.z, q.w])
    np.testing.assert_allclose(np.abs(q), [S2, 0.0, S2, 0.0], atol=1e-15)
    dcm_E_FLU = cv.dcm_from_ros_quaternion(q)
    np.testing.assert_allclose(dcm_E_FLU @ [1, 0, 0], [0, 0, 1], atol=1e-15)
    np.testing.assert_allclose(dcm_E_FLU @ [0, 0, 1], [1, 0, 0], atol=1e-15)
    lin, ang = msg.twist.twist.linear, msg.twist.twist.angular
    assert (lin.x, lin.y, lin.z) == (7000.0, 0.0, 0.0)
    # Not rotating relative to the Earth: zero angular twist.
    np.testing.assert_allclose([ang.x, ang.y, ang.z], 0.0, atol=1e-20)


def test_odometry_round_trip_and_serialization():
    rng = np.random.default_rng(3)
    q = rng.normal(size=4)
    dcm_BE = cv.dcm_from_ros_quaternion(q / np.linalg.norm(q))
    state = cv.VehicleState(7.25, rng.normal(size=3) * 6.4e6, dcm_BE, rng.normal(size=3) * 7e3,
                            rng.normal(size=3) * 0.1)
    msg = cv.odometry_from_state(*state)
    back = cv.state_from_odometry(deserialize_message(serialize_message(msg), Odometry))
    assert back.t_s == state.t_s
    for got, want in zip(back[1:], state[1:]):
        np.testing.assert_allclose(got, want, rtol=1e-12, atol=1e-12)
    # The body y component of the FRD velocity changes sign in FLU.
    assert msg.twist.twist.linear.y == pytest.approx(-state.v_BE_B[1])


def test_odometry_rejects_nan_naming_the_field():
    msg = cv.odometry_from_state(0.0, [7e6, 0, 0], np.eye(3), [1.0, 2.0, 3.0], [0, 0, 0])
    msg.twist.twist.linear.y = math.nan
    with pytest.raises(ValueError, match=r'Odometry\.twist\.twist\.linear\.y'):
        cv.state_from_odometry(msg)
    msg = cv.odometry_from_state(0.0, [7e6, 0, 0], np.eye(3), [1.0, 2.0, 3.0], [0, 0, 0])
    msg.pose.pose.orientation.w = 0.5
    with pytest.raises(ValueError, match='Odometry.pose.pose.orientation'):
        cv.state_from_odometry(msg)
    with pytest.raises(ValueError, match='r_BE_E'):
        cv.odometry_from_state(0.0, [math.inf, 0, 0], np.eye(3), [0, 0, 0], [0, 0, 0])


# -- named vectors --------------------------------------------------------------------------------

def test_joint_state_round_trip():
    values = {'elevator': -0.1, 'aileron': 0.02, 'rudder': 0.0, 'throttle': 0.75}
    rates = {'elevator': 0.5, 'aileron': -0.25, 'rudder': 0.0, 'throttle': 0.0}
    msg = cv.joint_state_from_named(values, rates, stamp_s=4.0)
    assert list(msg.name) == list(values)
    back = cv.named_from_joint_state(deserialize_message(serialize_message(msg), JointState),
                                     required=('elevator', 'throttle'))
    assert back == cv.NamedVector(4.0, values, rates)
    assert cv.named_from_joint_state(cv.joint_state_from_named(values, stamp_s=1.0)).rates == {}


def test_joint_state_errors_name_the_problem():
    msg = cv.joint_state_from_named({'elevator': 0.0, 'aileron': 0.0}, stamp_s=0.0)
    msg.position[1] = math.nan
    with pytest.raises(ValueError, match=r'JointState\.position\[1\] \(aileron\) is nan'):
        cv.named_from_joint_state(msg)
    with pytest.raises(ValueError, match=r"lacks the outputs \['rudder'\]"):
        cv.named_from_joint_state(cv.joint_state_from_named({'a': 1.0}, stamp_s=0.0),
                                  required=('rudder',))
    short = JointState(name=['a', 'b'], position=[1.0])
    with pytest.raises(ValueError, match='position has 1 entries for 2 names'):
        cv.named_from_joint_state(short)
    with pytest.raises(ValueError, match='duplicates'):
        cv.named_from_joint_state(JointState(name=['a', 'a'], position=[1.0, 2.0]))
    with pytest.raises(ValueError, match=r'values\[0\] \(a\)'):
        cv.joint_state_from_named({'a': math.inf}, stamp_s=0.0)
    with pytest.raises(ValueError, match='same outputs'):
        cv.joint_state_from_named({'a': 1.0}, {'b': 1.0}, stamp_s=0.0)


# -- profiles -------------------------------------------------------------------------------------

def _profile(with_rates=True):
    t = np.linspace(0.0, 500.0, 6)
    alpha = 0.3 - 1e-4 * t
    speed = 7315.0 + 0.29 * t
    return {
        'angle_of_attack': (t, alpha, np.full_like(t, -1e-4) if with_rates else None),
        'speed': (t, speed, np.full_like(t, 0.29) if with_rates else None),
    }


@pytest.mark.parametrize('with_rates', [True, False])
def test_joint_trajectory_round_trip(with_rates):
    profile = _profile(with_rates)
    msg = cv.joint_trajectory_from_profile(profile, stamp_s=10.0)
    assert list(msg.joint_names) == ['angle_of_attack', 'speed']
    assert len(msg.points) == 6
    assert cv.seconds_from_duration(msg.points[-1].time_from_start) == 500.0
    assert cv.seconds_from_time(msg.header.stamp) == 10.0
    back = cv.profile_from_joint_trajectory(msg)
    for name, (t, values, rates) in profile.items():
        np.testing.assert_allclose(back[name].t_s, t, atol=1e-9)
        np.testing.assert_array_equal(back[name].values, values)
        if with_rates:
            np.testing.assert_array_equal(back[name].rates, rates)
        else:
            assert back[name].rates is None


def test_joint_trajectory_errors_name_the_problem():
    profile = _profile()
    t = profile['speed'][0]
    with pytest.raises(ValueError, match='one time grid'):
        cv.joint_trajectory_from_profile({**profile, 'speed': (t + 1.0, t, t)})
    with pytest.raises(ValueError, match='rates for every output or for none'):
        cv.joint_trajectory_from_profile({**profile, 'speed': (t, t, None)})
    msg = cv.joint_trajectory_from_profile(profile)
    msg.points[3].velocities[1] = math.inf
    with pytest.raises(ValueError, match=r'points\[3\]\.velocities\[1\] \(speed\) is inf'):
        cv.profile_from_joint_trajectory(msg)


# -- NavSatFix and Path ---------------------------------------------------------------------------

def test_navsat_degrees_and_round_trip():
    msg = cv.navsat_from_position(2.0, math.radians(45.0), math.radians(-120.0), 80e3)
    assert msg.latitude == pytest.approx(45.0, abs=1e-12)
    assert msg.longitude == pytest.approx(-120.0, abs=1e-12)
    assert msg.altitude == 80e3
    t_s, lat, lon, alt = cv.position_from_navsat(msg)
    assert (t_s, alt) == (2.0, 80e3)
    assert lat == pytest.approx(math.radians(45.0), abs=1e-15)
    assert lon == pytest.approx(math.radians(-120.0), abs=1e-15)
    msg.altitude = math.nan
    with pytest.raises(ValueError, match='NavSatFix.altitude'):
        cv.position_from_navsat(msg)


def test_path_round_trip():
    t = np.array([0.0, 1.0, 2.5])
    r = np.array([[7e6, 0, 0], [7e6, 7e3, 0], [7e6, 1.75e4, 10.0]])
    msg = cv.path_from_positions(t, r, [np.eye(3)] * 3)
    assert msg.header.frame_id == 'earth' and len(msg.poses) == 3
    times, positions = cv.positions_from_path(msg)
    np.testing.assert_array_equal(times, t)
    np.testing.assert_array_equal(positions, r)
    # Body FRD aligned with ECEF: FLU is a rotation by pi about x.
    q = msg.poses[0].pose.orientation
    np.testing.assert_allclose([q.x, q.y, q.z, q.w], [1, 0, 0, 0], atol=1e-15)


# -- fixed-layout CDR -----------------------------------------------------------------------------

def _random_state(seed):
    rng = np.random.default_rng(seed)
    q = rng.normal(size=4)
    return (rng.normal(size=3) * 6.4e6, cv.dcm_from_ros_quaternion(q / np.linalg.norm(q)),
            rng.normal(size=3) * 7e3, rng.normal(size=3) * 0.1)


def _rosbags_reader(type_name):
    from rosbags.typesys import get_typestore, Stores
    store = get_typestore(Stores.LATEST)
    return lambda data: store.deserialize_cdr(data, type_name)


def test_codec_bytes_are_the_messages_of_the_object_path():
    t_ns = 1234 * cv.NS_PER_S + 567_890_123
    r, dcm, v, w = _random_state(5)
    odometry = cv.odometry_from_state(0.0, r, dcm, v, w)
    odometry.header.stamp = cv.time_from_nanoseconds(t_ns)
    data = cv.odometry_codec().encode(t_ns, cv.odometry_values(r, dcm, v, w))
    # rclpy's deserializer (the middleware's type support) is the reference decoder.
    assert deserialize_message(data, Odometry) == odometry
    assert len(data) == len(serialize_message(odometry))
    assert _rosbags_reader('nav_msgs/msg/Odometry')(data).pose.pose.position.x == r[0]

    from sensor_msgs.msg import NavSatFix
    navsat = cv.navsat_from_position(0.0, 0.3, -2.1, 81e3)
    navsat.header.stamp = cv.time_from_nanoseconds(t_ns)
    data = cv.navsat_codec().encode(t_ns, cv.navsat_values(0.3, -2.1, 81e3))
    assert deserialize_message(data, NavSatFix) == navsat
    back = _rosbags_reader('sensor_msgs/msg/NavSatFix')(data)
    assert (back.altitude, back.status.status) == (81e3, navsat.status.status)

    clock = cv.clock_codec().encode(t_ns, ())
    assert cv.nanoseconds_from_time(deserialize_message(clock, Clock).clock) == t_ns
    assert cv.stamp_of_cdr(clock) == t_ns


def test_joint_state_codec_reads_any_layout_and_checks_names_and_values():
    names = ['thrust', 'elevator', 'aileron', 'rudder', 'throttle']
    codec = cv.joint_state_codec(names)
    values = np.array([1500.0, -0.05, 1e-3, 0.0, 0.4])
    t_ns = 42 * cv.NS_PER_S + 100_000_000
    data = codec.encode(t_ns, values)
    msg = deserialize_message(data, JointState)
    assert list(msg.name) == names and list(msg.position) == list(values)
    assert list(msg.velocity) == [] and cv.nanoseconds_from_time(msg.header.stamp) == t_ns
    assert _rosbags_reader('sensor_msgs/msg/JointState')(data).name == names
    stamp, got = codec.values(data, 'controls')
    assert stamp == t_ns and np.array_equal(got, values)
    # Another publisher's layout (velocities filled) is read through the general path.
    msg.velocity = [0.0] * 5
    stamp, got = codec.values(serialize_message(msg), 'controls')
    assert stamp == t_ns and np.array_equal(got, values)
    msg.name = ['thrust', 'elevator', 'aileron', 'rudder', 'pulse_frequency']
    with pytest.raises(ValueError, match=r"controls: names .*'pulse_frequency'.* differ"):
        codec.values(serialize_message(msg), 'controls')
    with pytest.raises(ValueError, match=r'JointState.position\[1\] \(elevator\) is nan'):
        codec.values(codec.encode(t_ns, [1.0, math.nan, 0.0, 0.0, 0.0]), 'controls')
    with pytest.raises(ValueError, match=r'\(4,\) values for a block of 5'):
        codec.encode(t_ns, values[:4])
    with pytest.raises(ValueError, match='int32'):
        codec.encode(2**31 * cv.NS_PER_S, values)


def test_stamp_of_cdr_reads_both_byte_orders_and_refuses_the_rest():
    assert cv.stamp_of_cdr(b'\x00\x01\x00\x00' + (7).to_bytes(4, 'little')
                           + (9).to_bytes(4, 'little')) == 7 * cv.NS_PER_S + 9
    assert cv.stamp_of_cdr(b'\x00\x00\x00\x00' + (7).to_bytes(4, 'big')
                           + (9).to_bytes(4, 'big')) == 7 * cv.NS_PER_S + 9
    assert cv.stamp_of_cdr(b'\x00\x01\x00\x00\x01') is None
    assert cv.stamp_of_cdr(b'\x00\x07\x00\x00' + bytes(8)) is None  # XCDR2: not handled


def test_a_codec_refuses_values_that_are_not_one_block():
    def split(values):
        return JointState(name=['a', 'b'], position=[float(values[0])],
                          effort=[float(values[1])])
    with pytest.raises(ValueError, match='not one contiguous float64 block'):
        cv.FixedLayoutCodec(split, 2)


def test_odometry_of_a_core_state_equals_the_checked_path():
    from aeroassist_ros.core.earth.attitude import dcm_from_quaternion
    rng = np.random.default_rng(11)
    for _ in range(50):
        q = rng.normal(size=4)
        q *= (1.0 + 1e-9) / np.linalg.norm(q)  # |q| drifts a little over a run
        x = np.concatenate([rng.normal(size=3) * 6.5e6, rng.normal(size=3) * 7e3, q,
                            rng.normal(size=3) * 0.1, [9000.0]])
        dcm_BE = np.asarray(dcm_from_quaternion(q / np.linalg.norm(q)))
        checked = cv.odometry_values(x[0:3], dcm_BE, dcm_BE @ x[3:6], x[10:13])
        fast = cv.odometry_values_of_state(x)
        np.testing.assert_allclose(fast, checked, rtol=1e-14, atol=1e-12)
        assert fast[6] >= 0.0


def test_stamp_of_cdr_ignores_the_encapsulation_options():
    # The options (bytes 2-3) carry the end padding; the stamp stays at offset 4.
    data = b'\x00\x01\x00\x03' + (5).to_bytes(4, 'little') + (6).to_bytes(4, 'little') + bytes(3)
    assert cv.stamp_of_cdr(data) == 5 * cv.NS_PER_S + 6


def test_wgs84_geodetic_of_a_published_ecef_position():
    """The ecef2geodetic example of MathWorks' Mapping Toolbox: (4201000, 172460, 4780100) m."""
    lat, lon, h = cv.geodetic_from_ecef([4201000.0, 172460.0, 4780100.0])
    assert math.degrees(lat) == pytest.approx(48.8562, abs=5e-5)
    assert math.degrees(lon) == pytest.approx(2.3508, abs=5e-5)
    assert h == pytest.approx(67.3700, abs=5e-4)


def test_wgs84_geodetic_analytic_points_and_round_trips():
    a, f = 6378137.0, 1.0 / 298.257223563  # NIMA TR8350.2 table 3.1
    b = a * (1.0 - f)
    assert cv.geodetic_from_ecef([a + 80e3, 0.0, 0.0]) == pytest.approx((0.0, 0.0, 80e3))
    lat, lon, h = cv.geodetic_from_ecef([0.0, 0.0, -(b + 100e3)])  # south pole
    assert (lat, h) == pytest.approx((-math.pi / 2, 100e3), abs=1e-6)
    lat, _, h = cv.geodetic_from_ecef([0.0, a + 1.0, 0.0])
    assert (lat, h) == pytest.approx((0.0, 1.0))
    # On the 6371 km sphere the geodetic height is not the spherical altitude: at the equator
    # the ellipsoid is 7137 m above the sphere (the NavSatFix error this conversion removes).
    assert cv.geodetic_from_ecef([6371e3 + 80e3, 0.0, 0.0])[2] == pytest.approx(80e3 - 7137.0)
    for lat0, lon0, h0 in [(0.3, -2.1, 81e3), (-1.2, 3.1, 120e3), (1.5707, 0.2, 75e3),
                           (0.0, 0.0, -500.0), (0.7, 1.0, 400e3)]:
        r = cv.ecef_from_geodetic(lat0, lon0, h0)
        lat, lon, h = cv.geodetic_from_ecef(r)
        assert (lat, lon) == pytest.approx((lat0, lon0), abs=1e-13)
        assert h == pytest.approx(h0, abs=1e-6)
        np.testing.assert_allclose(cv.ecef_from_geodetic(lat, lon, h), r, rtol=0, atol=1e-6)
    with pytest.raises(ValueError, match='r_E_m'):
        cv.geodetic_from_ecef([math.nan, 0.0, 0.0])


def test_flight_outputs_codec_puts_each_output_in_its_named_field():
    """The flight vector by name -> FlightOutputs fields; a missing output is NaN, limits set."""
    from aeroassist_msgs.msg import FlightOutputs
    names = ['speed', 'altitude', 'heat_rate', 'wall_temperature', 'latitude']
    values = [7300.25, 75e3, 3.5e5, 1600.5, -0.125]
    codec = cv.flight_outputs_codec(names, 5e5, 1666.0)
    msg = deserialize_message(codec.encode_outputs(2_500_000_001, values), FlightOutputs)
    assert (msg.header.stamp.sec, msg.header.stamp.nanosec) == (2, 500_000_001)
    assert msg.header.frame_id == 'earth'
    assert [getattr(msg, n) for n in names] == values
    assert (msg.heat_rate_limit, msg.wall_temperature_limit) == (5e5, 1666.0)
    assert math.isnan(msg.mach) and math.isnan(msg.knudsen)
    # The codec's buffer is reused: the next message carries its own values only.
    again = deserialize_message(codec.encode_outputs(0, [v * 2 for v in values]), FlightOutputs)
    assert again.speed == 2 * 7300.25 and math.isnan(again.mach)
    with pytest.raises(ValueError, match=r"\['airspeed'\] have no field"):
        cv.flight_outputs_codec(['speed', 'airspeed'], 5e5, 1666.0)


# -- the graph's own messages (aeroassist_msgs) and /tf ------------------------------------------

def _typed_readers(type_name):
    """Return decoders of ``type_name`` by rosbags and mcap_ros2, from its stored definition."""
    from aeroassist_ros.bags.definitions import message_definition
    from mcap_ros2._dynamic import generate_dynamic
    from rosbags.typesys import get_typestore, get_types_from_msg, Stores
    text = message_definition(type_name)[1]
    store = get_typestore(Stores.EMPTY)
    store.register(get_types_from_msg(text, type_name))
    return (lambda data: store.deserialize_cdr(data, type_name)), \
        generate_dynamic(type_name, text)[type_name]


def _bits(values):
    return np.asarray(values, dtype='<f8').tobytes()


def test_vehicle_state_codec_is_lossless_on_every_reader():
    """Every float64 to the bit (negative zero, subnormals, extremes) and the uint64 step."""
    from aeroassist_msgs.msg import VehicleState
    rng = np.random.default_rng(11)
    x = rng.normal(size=14) * np.array([6.4e6] * 3 + [7e3] * 3 + [1.0] * 4 + [0.1] * 3 + [1e4])
    x[3], x[7], x[11] = -0.0, 5e-324, np.nextafter(1.0, 2.0)
    excess, step = -1.0 / 3.0, 2**40 + 3
    t_ns = 1234 * cv.NS_PER_S + 567_890_123
    codec = cv.vehicle_state_codec()
    data = codec.encode_state(t_ns, x, excess, step)
    assert data == codec.encode(t_ns, [*x, excess, float(step)])
    msg = deserialize_message(data, VehicleState)
    assert msg == cv.vehicle_state_message(x, excess, step, t_ns)
    assert msg.step == step and msg.header.frame_id == 'earth'
    fields = cv.VEHICLE_STATE_FIELDS
    assert len(fields) == 15 and fields[-1] == 'impulse_excess'
    assert _bits([getattr(msg, n) for n in fields]) == _bits([*x, excess])
    stamp, values = codec.values(data, 'state/vector')
    assert stamp == t_ns and _bits(values[:15]) == _bits([*x, excess]) and values[15] == step
    # Another serializer's bytes (rclpy's, any padding) read through the general path.
    stamp, values = codec.values(serialize_message(msg), 'state/vector')
    assert _bits(values[:15]) == _bits([*x, excess]) and int(values[15]) == step
    for decode in _typed_readers('aeroassist_msgs/msg/VehicleState'):
        back = decode(data)
        assert _bits([getattr(back, n) for n in fields]) == _bits([*x, excess])
        assert back.step == step and back.header.stamp.nanosec == 567_890_123
    bad = x.copy()
    bad[4] = math.inf
    with pytest.raises(ValueError, match=r'state/vector: VehicleState.v_be_e_y is inf'):
        codec.values(codec.encode_state(t_ns, bad, excess, step), 'state/vector')
    with pytest.raises(ValueError, match='not whole'):
        codec.encode(t_ns, [*x, excess, 1.5])


@pytest.mark.parametrize('mode, command', [('continuous', 'throttle'),
                                           ('pulses', 'pulse_frequency')])
def test_vehicle_controls_codec_fills_the_fields_of_its_thrust_mode(mode, command):
    from aeroassist_msgs.msg import VehicleControls
    codec = cv.vehicle_controls_codec(mode)
    u = [1500.0 + 1e-9, -0.05, 1e-3, -0.0, 0.4 if mode == 'continuous' else 12.5]
    t_ns = 42 * cv.NS_PER_S + 100_000_000
    data = codec.encode_controls(t_ns, u)
    msg = deserialize_message(data, VehicleControls)
    assert msg.thrust_mode == (VehicleControls.THRUST_PULSES if mode == 'pulses'
                               else VehicleControls.THRUST_CONTINUOUS)
    assert _bits([msg.thrust, msg.elevator, msg.aileron, msg.rudder,
                  getattr(msg, command)]) == _bits(u)
    unused = 'pulse_frequency' if command == 'throttle' else 'throttle'
    assert getattr(msg, unused) == 0.0 and msg.header.frame_id == 'base_link'
    stamp, values = codec.values(data, 'controls')
    assert stamp == t_ns and _bits(values) == _bits(u)
    assert codec.names == ('thrust', 'elevator', 'aileron', 'rudder', command)
    stamp, values = codec.values(serialize_message(msg), 'controls')
    assert _bits(values) == _bits(u)
    for decode in _typed_readers('aeroassist_msgs/msg/VehicleControls'):
        assert decode(data).elevator == -0.05
    bad = list(u)
    bad[1] = math.nan
    with pytest.raises(ValueError, match=r'controls: VehicleControls.elevator is nan'):
        codec.values(codec.encode_controls(t_ns, bad), 'controls')
    other = cv.vehicle_controls_codec('pulses' if mode == 'continuous' else 'continuous')
    with pytest.raises(ValueError, match='thrust_mode'):
        codec.values(other.encode_controls(t_ns, u), 'controls')


def test_guidance_commands_codec_bytes_are_the_message():
    from aeroassist_msgs.msg import GuidanceCommands
    laws = ['speed', 'altitude', 'roll_rate_law']
    codec = cv.guidance_commands_codec(laws)
    commands = [0.3, -1e-3, 1.2, 2.5e4, 1e-4, -2e-4, 3e-4]
    desired, flags = [7300.5, 75e3, -1e-5], [False, True, False, False, True, False]
    t_ns = 3 * cv.NS_PER_S + 7
    data = codec.encode(t_ns, commands, desired, 0.125, 4, 1e-11, flags)
    msg = deserialize_message(data, GuidanceCommands)
    expected = codec.message(commands, desired, 0.125, 4, 1e-11, flags)
    expected.header.stamp = cv.time_from_nanoseconds(t_ns)
    assert msg == expected
    assert [getattr(msg, n) for n in cv.COMMAND_FIELDS] == commands
    assert list(msg.desired_names) == laws and list(msg.desired) == desired
    assert (msg.cost, msg.newton_iterations, msg.residual) == (0.125, 4, 1e-11)
    assert [getattr(msg, n) for n in cv.SATURATION_FIELDS] == flags
    from aeroassist_ros.ros.contract import SATURATION_LIMITS
    assert cv.SATURATION_FIELDS == tuple(f'saturated_{n}' for n in SATURATION_LIMITS)
    assert len(data) == codec.length
    for decode in _typed_readers('aeroassist_msgs/msg/GuidanceCommands'):
        back = decode(data)
        assert list(back.desired_names) == laws and list(back.desired) == desired
        assert back.saturated_thrust_max and not back.saturated_rudder
    assert cv.guidance_commands_codec([]).encode(0, commands, [], 0.0, 0, 0.0, flags)


def test_tf_codec_bytes_are_the_transform_and_its_stamp_is_found():
    from aeroassist_ros.bags.definitions import stamp_offset
    from tf2_msgs.msg import TFMessage
    values = [6.4e6, -1.5e5, 2e5, 0.5, -0.5, 0.5, 0.5]
    t_ns = 99 * cv.NS_PER_S + 123
    data = cv.tf_codec().encode(t_ns, values)
    msg = deserialize_message(data, TFMessage)
    assert msg == cv.transform_message(values, 'earth', 'base_link', t_ns)
    (transform,) = msg.transforms
    assert (transform.header.frame_id, transform.child_frame_id) == ('earth', 'base_link')
    assert stamp_offset('tf2_msgs/msg/TFMessage') == 8
    assert stamp_offset('aeroassist_msgs/msg/VehicleState') == 4
    assert cv.stamp_of_cdr(data, 8) == t_ns
    assert cv.stamp_of_cdr(serialize_message(TFMessage()), 8) is None  # no transform


def test_local_enu_at_latitude_0_longitude_0():
    """ENU at (0, 0) on the sphere: east = +y_E, north = +z_E, up = +x_E; origin on the sphere."""
    values = cv.local_enu_values([EARTH_RADIUS_M + 80e3, 0.0, 0.0], EARTH_RADIUS_M)
    assert list(values[:3]) == [EARTH_RADIUS_M, 0.0, 0.0]
    ecef_from_enu = cv.dcm_from_ros_quaternion(values[3:7])
    np.testing.assert_allclose(ecef_from_enu, [[0.0, 0.0, 1.0], [1.0, 0.0, 0.0],
                                               [0.0, 1.0, 0.0]], atol=1e-15)
    r = np.array([-3.1e6, 4.2e6, -4.4e6])
    values = cv.local_enu_values(r, EARTH_RADIUS_M)
    np.testing.assert_allclose(values[:3], r / np.linalg.norm(r) * EARTH_RADIUS_M, rtol=1e-15)
    ecef_from_enu = cv.dcm_from_ros_quaternion(values[3:7])
    np.testing.assert_allclose(ecef_from_enu[:, 2], r / np.linalg.norm(r), atol=1e-15)
    assert abs(ecef_from_enu[2, 0]) < 1e-15 and ecef_from_enu[2, 1] > 0  # east level, north up
    msg = cv.local_enu_transform(r, EARTH_RADIUS_M)
    assert msg.transforms[0].child_frame_id == 'local_enu'
