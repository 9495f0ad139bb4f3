"""Codec: every message type round-trips, arrays of every dtype and empty arrays survive, a plain
msgpack client reads messages, and every kind of bad input raises CodecError."""

from __future__ import annotations

import dataclasses

import msgpack
import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra import numpy as hnp

from bus.codec import ALLOWED_DTYPES, decode, encode
from bus.errors import CodecError
from domain.errors import InvalidValue
from domain.messages import (
    MESSAGE_TYPES,
    ActionCommand,
    ActionStatus,
    ActorHealth,
    ArmMotionPlan,
    ArmMotionRequest,
    BoxShape,
    CommandAck,
    Disturbance,
    DisturbanceAck,
    EchoReply,
    EchoRequest,
    ErrorReply,
    FootstepPlan,
    FootstepPlanRequest,
    Goal,
    GripperCommand,
    HeldItemShape,
    Imu,
    JointState,
    JointTrajectoryCommand,
    LandedStep,
    ObjectPose,
    ParamState,
    ParamUpdate,
    PointCloud,
    Pose,
    PoseStamped,
    RobotHealth,
    SimTruth,
    Stamp,
    StatusRequest,
    StepTarget,
    StopCommand,
    SupervisedActor,
    SupervisorStatus,
    SymbolState,
    TaskPlan,
    TaskStatus,
    Tick,
    TrackRequest,
    WalkCommand,
    WalkPhase,
    Wrench,
)
from domain.messages.perception import TRACK_STATES
from domain.messages.task import ACTION_STATES, TASK_STATES

finite = st.floats(allow_nan=False, allow_infinity=False, width=64, min_value=-1e9, max_value=1e9)
text = st.text(max_size=40)
names = st.text(alphabet="abcdefghijklmnopqrstuvwxyz_0123456789", min_size=1, max_size=12)
stamps = st.builds(Stamp, robot_time_s=finite, wall_time_s=finite)


def vec(n: int) -> st.SearchStrategy[np.ndarray]:
    return hnp.arrays(np.float64, (n,), elements=finite)


def unit_quaternions() -> st.SearchStrategy[np.ndarray]:
    return hnp.arrays(np.float64, (4,), elements=st.floats(-1, 1)).filter(
        lambda q: np.linalg.norm(q) > 0.1
    ).map(lambda q: q / np.linalg.norm(q))


@st.composite
def joint_states(draw: st.DrawFn) -> JointState:
    joint_names = draw(st.lists(names, unique=True, max_size=8))
    n = len(joint_names)
    return JointState(draw(stamps), tuple(joint_names), draw(vec(n)), draw(vec(n)), draw(vec(n)))


@st.composite
def clouds(draw: st.DrawFn) -> PointCloud:
    n = draw(st.integers(0, 50))
    points = draw(hnp.arrays(np.float32, (n, 3), elements=st.floats(-100, 100, width=32)))
    colors = draw(hnp.arrays(np.uint8, (n, 3)))
    return PointCloud(draw(stamps), draw(names), draw(names), points, colors, draw(st.one_of(st.none(), vec(3))))


poses = st.builds(Pose, position=vec(3), orientation=unit_quaternions())
healths = st.builds(
    ActorHealth, stamp=stamps, actor=names, state=names, pid=st.integers(1, 2**22),
    uptime_s=finite, counters=st.dictionaries(names, st.integers(0, 2**40), max_size=5),
)
json_values = st.one_of(st.integers(-1000, 1000), finite, text, st.booleans())
optional_arrays = st.one_of(st.none(), hnp.arrays(np.float32, st.integers(0, 5), elements=st.floats(-1, 1, width=32)))

STRATEGIES: dict[type, st.SearchStrategy] = {
    Stamp: stamps,
    Pose: poses,
    PoseStamped: st.builds(PoseStamped, stamp=stamps, frame=names, child=names, pose=poses),
    JointState: joint_states(),
    Imu: st.builds(Imu, stamp=stamps, frame=names, orientation=unit_quaternions(), angular_velocity=vec(3),
                   linear_acceleration=vec(3)),
    Wrench: st.builds(Wrench, stamp=stamps, limb=names, frame=names, force=vec(3), torque=vec(3)),
    PointCloud: clouds(),
    Goal: st.builds(Goal, stamp=stamps, goal_id=names, pddl=st.just("(poured cup)"),
                    deadline_s=st.one_of(st.none(), st.floats(0.1, 1e4))),
    TaskStatus: st.builds(TaskStatus, stamp=stamps, goal_id=names, state=st.sampled_from(TASK_STATES),
                          detail=text, reporter=names, replan_cause=text),
    Disturbance: st.builds(Disturbance, stamp=stamps, kind=names, args=st.dictionaries(names, json_values, max_size=4)),
    ActorHealth: healths,
    SupervisedActor: st.builds(SupervisedActor, name=names, module=names, pid=st.one_of(st.none(), st.integers(1, 2**22)),
                               running=st.booleans(), alive=st.booleans(), restarts=st.integers(0, 100),
                               last_exit_code=st.one_of(st.none(), st.integers(-15, 255)),
                               health=st.one_of(st.none(), healths)),
    ErrorReply: st.builds(ErrorReply, stamp=stamps, code=names, message=text, service=text),
    Tick: st.builds(Tick, stamp=stamps, seq=st.integers(0, 2**40), period_s=finite),
    EchoRequest: st.builds(EchoRequest, stamp=stamps, text=text, data=optional_arrays),
    EchoReply: st.builds(EchoReply, stamp=stamps, text=text, served=st.integers(0, 10**6), data=optional_arrays),
    ParamUpdate: st.builds(ParamUpdate, stamp=stamps, values=st.dictionaries(names, json_values, max_size=4), source=text),
    ParamState: st.builds(ParamState, stamp=stamps, actor=names, values=st.dictionaries(names, json_values, max_size=4),
                          rejected=st.dictionaries(names, text, max_size=3)),
    StatusRequest: st.builds(StatusRequest, stamp=stamps, requester=text),
}
def mat(rows: int, cols: int) -> st.SearchStrategy[np.ndarray]:
    return hnp.arrays(np.float64, (rows, cols), elements=finite)


@st.composite
def trajectories(draw: st.DrawFn) -> JointTrajectoryCommand:
    joint_names = draw(st.lists(names, unique=True, min_size=1, max_size=4))
    k = draw(st.integers(1, 4))
    return JointTrajectoryCommand(draw(stamps), draw(names), tuple(joint_names), draw(vec(k)), draw(mat(k, len(joint_names))),
                                  draw(st.floats(0.1, 10)))


@st.composite
def arm_plans(draw: st.DrawFn) -> ArmMotionPlan:
    joint_names = draw(st.lists(names, unique=True, max_size=4))
    k = draw(st.integers(0, 4))
    return ArmMotionPlan(draw(stamps), draw(st.booleans()), draw(text), tuple(joint_names), draw(vec(k)),
                         draw(mat(k, len(joint_names))), draw(finite), draw(finite), draw(finite), draw(st.integers(0, 100)),
                         draw(finite), draw(finite), draw(finite))


@st.composite
def symbol_states(draw: st.DrawFn) -> SymbolState:
    atoms = draw(st.lists(names.map(lambda n: f"({n} x)"), unique=True, max_size=6))
    n = len(atoms)
    values = draw(hnp.arrays(np.bool_, (n,)))
    return SymbolState(draw(stamps), tuple(atoms), values, draw(vec(n)), tuple(a for a in atoms if draw(st.booleans())))


sides = st.sampled_from(["left", "right"])
steps = st.builds(StepTarget, side=sides, pose=mat(4, 4), swing_height_m=st.one_of(st.none(), finite),
                  duration_s=st.one_of(st.none(), finite))
boxes = st.builds(BoxShape, name=names, pose=poses, half_extents=vec(3))
held_shapes = st.builds(HeldItemShape, arm=sides, name=names, radius_m=finite, half_height_m=finite, in_tool=poses)
STRATEGIES.update({
    JointTrajectoryCommand: trajectories(),
    GripperCommand: st.builds(GripperCommand, stamp=stamps, command_id=names, side=sides, close=st.booleans()),
    StopCommand: st.builds(StopCommand, stamp=stamps, reason=text),
    StepTarget: steps,
    WalkCommand: st.builds(WalkCommand, stamp=stamps, command_id=names, steps=st.lists(steps, max_size=3).map(tuple),
                           step_duration_s=st.floats(0.1, 5), double_support_ratio=st.floats(0.05, 0.95),
                           replace=st.booleans()),
    CommandAck: st.builds(CommandAck, stamp=stamps, command_id=names, accepted=st.booleans(), detail=text,
                          ends_at_s=st.one_of(st.none(), finite)),
    WalkPhase: st.builds(WalkPhase, stamp=stamps, phase=st.sampled_from(["double", "single", "standing"]),
                         step_index=st.integers(0, 100), support=names, time_s=finite, remaining_steps=st.integers(0, 50)),
    LandedStep: st.builds(LandedStep, stamp=stamps, step_index=st.integers(0, 100), side=sides, planned=mat(4, 4),
                          actual=mat(4, 4), tilt_rad=finite, height_error_m=finite),
    RobotHealth: st.integers(0, 5).flatmap(lambda n: st.builds(
        RobotHealth, stamp=stamps, names=st.lists(names, min_size=n, max_size=n, unique=True).map(tuple),
        temperature_c=vec(n), encoder_difference_rad=vec(n), battery_v=finite)),
    DisturbanceAck: st.builds(DisturbanceAck, stamp=stamps, kind=names, target=names, time_s=finite, until_s=finite,
                              summary=text, args=st.dictionaries(names, json_values, max_size=3)),
    SimTruth: st.builds(SimTruth, stamp=stamps, base=poses, objects=st.dictionaries(names, poses, max_size=3),
                        contacts=st.lists(names, max_size=3).map(tuple), frames=st.dictionaries(names, poses, max_size=3)),
    ObjectPose: st.builds(ObjectPose, stamp=stamps, name=names, frame=names, pose=poses, covariance=mat(6, 6),
                          state=st.sampled_from(TRACK_STATES), particles=st.integers(0, 5000), compute_time_s=finite,
                          support=st.floats(0.0, 1.0)),
    TrackRequest: st.builds(TrackRequest, stamp=stamps, name=names, start=st.booleans(),
                            options=st.dictionaries(names, json_values, max_size=3)),
    FootstepPlanRequest: st.builds(FootstepPlanRequest, stamp=stamps, start_left=vec(3), start_right=vec(3), goal=vec(3),
                                   time_budget_s=finite, params=st.dictionaries(names, json_values, max_size=3)),
    FootstepPlan: st.builds(FootstepPlan, stamp=stamps, status=names, reason=text, steps=st.lists(steps, max_size=3).map(tuple),
                            stats=st.dictionaries(names, finite, max_size=4)),
    HeldItemShape: held_shapes,
    BoxShape: boxes,
    ArmMotionRequest: st.builds(ArmMotionRequest, stamp=stamps, arm=sides, kind=names, target=poses, frame=names,
                                params=st.dictionaries(names, json_values, max_size=3),
                                held=st.lists(held_shapes, max_size=2).map(tuple),
                                obstacles=st.lists(boxes, max_size=2).map(tuple)),
    ArmMotionPlan: arm_plans(),
    SymbolState: symbol_states(),
    TaskPlan: st.builds(TaskPlan, stamp=stamps, goal_id=names, actions=st.lists(text, max_size=4).map(tuple), cause=text,
                        planning_time_s=finite),
    ActionCommand: st.builds(ActionCommand, stamp=stamps, seq=st.integers(0, 10**6), name=names,
                             args=st.lists(names, max_size=4).map(tuple)),
    ActionStatus: st.builds(ActionStatus, stamp=stamps, seq=st.integers(0, 10**6), name=names,
                            state=st.sampled_from(ACTION_STATES), progress=st.floats(0, 1), detail=text,
                            t_perception_s=finite, t_planning_s=finite, t_execution_s=finite),
})
STRATEGIES[SupervisorStatus] = st.builds(
    SupervisorStatus, stamp=stamps, system=names, actors=st.lists(STRATEGIES[SupervisedActor], max_size=3).map(tuple)
)


def equal(a: object, b: object) -> bool:
    """Structural equality that compares arrays by dtype, shape and values."""
    if isinstance(a, np.ndarray) or isinstance(b, np.ndarray):
        return (
            isinstance(a, np.ndarray) and isinstance(b, np.ndarray) and a.dtype == b.dtype
            and a.shape == b.shape and np.array_equal(a, b)
        )
    if dataclasses.is_dataclass(a) and not isinstance(a, type):
        return type(a) is type(b) and all(
            equal(getattr(a, f.name), getattr(b, f.name)) for f in dataclasses.fields(a)
        )
    if isinstance(a, dict):
        return isinstance(b, dict) and a.keys() == b.keys() and all(equal(a[k], b[k]) for k in a)
    if isinstance(a, tuple | list):
        return isinstance(b, tuple | list) and len(a) == len(b) and all(equal(x, y) for x, y in zip(a, b, strict=True))
    return a == b


def test_every_registered_message_has_a_strategy() -> None:
    assert set(MESSAGE_TYPES.values()) == set(STRATEGIES)


@pytest.mark.parametrize("cls", sorted(STRATEGIES, key=lambda c: c.__name__), ids=lambda c: c.__name__)
@settings(max_examples=40, deadline=None)
@given(data=st.data())
def test_round_trip(cls: type, data: st.DataObject) -> None:
    msg = data.draw(STRATEGIES[cls])
    back = decode(encode(msg), cls)
    assert equal(msg, back)


@settings(max_examples=60, deadline=None)
@given(
    array=st.sampled_from(sorted(ALLOWED_DTYPES)).flatmap(
        lambda dt: hnp.arrays(np.dtype(dt), hnp.array_shapes(min_dims=0, max_dims=3, min_side=0, max_side=4))
    )
)
def test_arrays_of_every_dtype_and_shape_round_trip(array: np.ndarray) -> None:
    msg = EchoRequest(stamp=Stamp(0.0, 0.0), text="", data=array)
    back = decode(encode(msg), EchoRequest)
    assert back.data is not None and back.data.dtype == array.dtype and back.data.shape == array.shape
    assert np.array_equal(back.data, array, equal_nan=array.dtype.kind == "f")


def test_a_plain_map_with_the_type_key_round_trips_and_is_not_read_as_a_message() -> None:
    """Counters or parameters named like the codec's type key ("_type") stay a map (hypothesis found it)."""
    msg = ActorHealth(stamp=Stamp(0.0, 0.0), actor="a", state="running", pid=1, uptime_s=0.0,
                      counters={"_type": 0, "ndarray": 2})
    back = decode(encode(msg))
    assert back.counters == {"_type": 0, "ndarray": 2}


def test_empty_cloud_round_trips() -> None:
    cloud = PointCloud(Stamp(1, 2), "world", "head", np.zeros((0, 3), np.float32), np.zeros((0, 3), np.uint8))
    back = decode(encode(cloud), PointCloud)
    assert back.points.shape == (0, 3) and back.colors.shape == (0, 3)


def test_decoded_arrays_are_read_only_views_of_the_payload() -> None:
    points = np.arange(30, dtype=np.float32).reshape(10, 3)
    cloud = decode(encode(PointCloud(Stamp(0, 0), "w", "s", points, np.zeros((10, 3), np.uint8))), PointCloud)
    assert not cloud.points.flags.writeable
    assert not cloud.points.flags.owndata  # a view on the unpacked bytes, not a copy
    with pytest.raises(ValueError):
        cloud.points[0, 0] = 1.0


def test_a_plain_msgpack_client_reads_a_message() -> None:
    """What an outside client with only msgpack sees: tags, plain fields, arrays as dtype/shape/bytes."""
    js = JointState(Stamp(1.5, 2.5), ("a", "b"), np.array([0.1, 0.2]), np.zeros(2), np.ones(2))
    raw = msgpack.unpackb(encode(js), raw=False)
    assert raw["_type"] == "JointState"
    assert raw["stamp"] == {"_type": "Stamp", "robot_time_s": 1.5, "wall_time_s": 2.5}
    assert raw["names"] == ["a", "b"]
    pos = raw["position"]
    assert pos["_type"] == "ndarray" and pos["dtype"] == "<f8" and pos["shape"] == [2]
    assert np.frombuffer(pos["data"], dtype=pos["dtype"]).tolist() == [0.1, 0.2]


def _valid_map() -> dict:
    return msgpack.unpackb(encode(Tick(Stamp(0, 0), 1, 0.5)), raw=False)


@pytest.mark.parametrize(
    ("payload", "fragment"),
    [
        (b"\xc1", "malformed msgpack"),
        (b"", "malformed msgpack"),
        (msgpack.packb([1, 2, 3]), "must be a msgpack map"),
        (msgpack.packb({"_type": "NoSuchThing"}), "unknown message type tag 'NoSuchThing'"),
        (msgpack.packb({"seq": 1}), "unknown message type tag None"),
        (msgpack.packb({k: v for k, v in _valid_map().items() if k != "seq"}), "missing field(s) ['seq']"),
        (msgpack.packb({**_valid_map(), "extra": 1}), "unknown field(s) ['extra']"),
        (msgpack.packb({**_valid_map(), "stamp": {"_type": "Stamp", "robot_time_s": "x", "wall_time_s": 0}}),
         "finite number"),
        (encode(Tick(Stamp(0, 0), 1, 0.5))[:-3], "malformed msgpack"),
    ],
)
def test_bad_bytes_raise_codec_error_saying_what_is_wrong(payload: bytes, fragment: str) -> None:
    with pytest.raises(CodecError) as info:
        decode(payload)
    assert fragment in str(info.value)


def test_wrong_array_bytes_and_dtypes_are_rejected() -> None:
    raw = msgpack.unpackb(encode(EchoRequest(Stamp(0, 0), "", np.zeros(4, np.float32))), raw=False)
    raw["data"]["shape"] = [5]
    with pytest.raises(CodecError, match="needs 20 bytes, got 16"):
        decode(msgpack.packb(raw, use_bin_type=True))
    raw["data"]["shape"] = [4]
    raw["data"]["dtype"] = "|O"
    with pytest.raises(CodecError, match="dtype '|O' is not allowed"):
        decode(msgpack.packb(raw, use_bin_type=True))


def test_expected_type_is_checked() -> None:
    with pytest.raises(CodecError, match="expected JointState, got Tick"):
        decode(encode(Tick(Stamp(0, 0), 1, 0.5)), JointState)


def test_invalid_field_values_are_codec_errors() -> None:
    raw = msgpack.unpackb(encode(JointState(Stamp(0, 0), ("a",), [0.0], [0.0], [0.0])), raw=False)
    raw["names"] = ["a", "b"]  # two names, one position
    with pytest.raises(CodecError, match="JointState: invalid field value"):
        decode(msgpack.packb(raw, use_bin_type=True))


def test_unregistered_objects_cannot_be_encoded() -> None:
    @dataclasses.dataclass(frozen=True)
    class NotAMessage:
        x: int

    with pytest.raises(CodecError, match="not a registered message type"):
        encode(NotAMessage(1))


def test_a_track_support_outside_zero_to_one_is_refused() -> None:
    with pytest.raises(InvalidValue, match=r"ObjectPose.support must be within \[0, 1\], got 1.5"):
        ObjectPose(Stamp(0, 0), "cup", "world", Pose(np.zeros(3)), np.eye(6), "tracking", support=1.5)
