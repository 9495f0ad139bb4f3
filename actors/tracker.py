"""The tracker actor: one 6-DoF particle-filter tracker per named object (thesis chapter 5,
`domain.tracking`), started and stopped on rpc/tracker/track, fed with the head camera's
world-frame clouds (percept/cloud/head_camera, latest only), publishing each object's pose,
covariance, state (tracking, stable, lost) and compute time on percept/object/<name>.

A start request may give the initial pose (x, y, z, roll, pitch, yaw) in options["initial"];
otherwise the first view gives it: the horizontal supporting plane is segmented, and the cluster
on it nearest to options["near"] (or the largest) is the object, leaving out clusters within
`taken_within_m` of another track's object and, for a modelled object, clusters whose top is not
within `model_height_range` times the model's height. The reference is the object's geometry
from OBJECT_MODELS (or, for another name, the first view's cluster itself).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, ClassVar

import numpy as np
from scipy.spatial.transform import Rotation

from actors.base import Actor
from actors.runner import main_for
from bus import keys as K
from bus.session import Publisher, wall_stamp
from domain.errors import DomainError
from domain.messages import CommandAck, ErrorReply, ObjectPose, PointCloud, Pose, TrackRequest
from domain.tracking import ObjectTracker, ReferenceModel, TrackerParams, reference_from_shapes
from domain.tracking.cluster import reference_from_first_view
from domain.tracking.planes import PlaneQuery, choose_plane, segment_planes
from domain.tracking.shapes import Cylinder, Paint

TRACK_SERVICE = K.RPC.format(service="tracker/track")

OBJECT_MODELS: dict[str, tuple[float, float, tuple[float, float, float]]] = {
    "plastic_bottle": (0.03, 0.10, (0.2, 0.8, 0.9)),
    "cup": (0.03, 0.045, (0.9, 0.9, 0.2)),
}
"""The robot's models of the task objects: cylinder radius [m], half height [m], RGB colour [0-1]."""


@dataclass
class Track:
    """One object being tracked (or waiting for a first view)."""

    name: str
    options: dict[str, Any]
    tracker: ObjectTracker | None = None
    position: np.ndarray | None = None
    """The latest confident estimate's position [m] (world), None before one or while lost."""
    failures: int = 0
    """Clouds in a row the track could not use (logged at the first and every 50th)."""


class TrackerActor(Actor):
    """Serves TrackRequest → CommandAck; publishes ObjectPose per object and cloud."""

    DEFAULT_PARAMS: ClassVar[dict[str, Any]] = {"seed": 0, "tracker": {}, "support_area_m2": 0.66,
                                                "taken_within_m": 0.05, "model_height_range": [0.4, 1.5]}

    async def setup(self) -> None:
        self.tracker_params = TrackerParams().with_changes(**dict(self.params["tracker"]))
        self.tracks: dict[str, Track] = {}
        self.pose_publishers: dict[str, Publisher] = {}  # one per object name (counted in the health)
        self.rng = np.random.default_rng(int(self.params["seed"]))
        self.serve(TRACK_SERVICE, TrackRequest, self._request)
        self.subscribe(K.PERCEPT_CLOUD.format(sensor="head_camera"), PointCloud, self._on_cloud, latest_only=True)

    def on_params(self, values: dict[str, Any]) -> dict[str, str]:
        tracker_changes = {k: v for k, v in values.items() if k not in self.DEFAULT_PARAMS}
        if tracker_changes:
            try:
                self.tracker_params = self.tracker_params.with_changes(**tracker_changes)
            except (DomainError, TypeError, ValueError) as exc:
                return {k: str(exc) for k in tracker_changes}
            for track in self.tracks.values():
                if track.tracker is not None:
                    track.tracker.set_params(self.tracker_params)
        return super().on_params({k: v for k, v in values.items() if k in self.DEFAULT_PARAMS})

    async def _request(self, request: TrackRequest) -> CommandAck | ErrorReply:
        if not request.start:
            if request.name not in self.tracks:
                return ErrorReply(stamp=wall_stamp(), code="bad_request", service=TRACK_SERVICE,
                                  message=f"no tracker for {request.name!r}; tracking {sorted(self.tracks)}")
            track = self.tracks.pop(request.name)
            if track.tracker is not None:
                track.tracker.close()
            return CommandAck(stamp=wall_stamp(), command_id=request.name, accepted=True, detail="stopped")
        initial = request.options.get("initial")
        if initial is not None and (not isinstance(initial, list | tuple) or len(initial) != 6
                                    or not np.all(np.isfinite(np.asarray(initial, dtype=float)))):
            return ErrorReply(stamp=wall_stamp(), code="bad_request", service=TRACK_SERVICE,
                              message=f"options.initial must be 6 finite numbers (x, y, z, roll, pitch, yaw), got {initial!r}")
        track = Track(request.name, dict(request.options))
        if initial is not None:
            try:
                track.tracker = self._make(request.name, None, np.asarray(initial, dtype=float))
            except DomainError as exc:
                return ErrorReply(stamp=wall_stamp(), code="bad_request", message=str(exc), service=TRACK_SERVICE)
        replaced = self.tracks.get(request.name)
        if replaced is not None and replaced.tracker is not None:
            replaced.tracker.close()  # a start for a tracked name starts it over
        self.tracks[request.name] = track
        return CommandAck(stamp=wall_stamp(), command_id=request.name, accepted=True,
                          detail="tracking" if track.tracker else "waiting for a first view")

    def _make(self, name: str, first_view: ReferenceModel | None, pose: np.ndarray) -> ObjectTracker:
        if name in OBJECT_MODELS:
            radius, half_height, colour = OBJECT_MODELS[name]
            reference = reference_from_shapes((Cylinder(radius, half_height, Paint(colour)),), 0.004, name)
        elif first_view is not None:
            reference = first_view
        else:
            raise DomainError(f"no model of {name!r} (known: {sorted(OBJECT_MODELS)}) and no first view yet")
        return ObjectTracker(reference, pose, self.tracker_params, np.random.default_rng(self.rng.integers(2**31)),
                             frame="world", initial_spread=np.array([0.015, 0.015, 0.015, 0.05, 0.05, 0.05]))

    def _first_view(self, track: Track, xyz: np.ndarray, rgb: np.ndarray) -> None:
        """The track's object from a view: the cluster on the support nearest options["near"],
        not one another track holds and, for a modelled object, as tall as the model says."""
        top = choose_plane(segment_planes(xyz), PlaneQuery(direction=(0, 0, 1), area=float(self.params["support_area_m2"])))
        near = track.options.get("near")
        taken = [t.position for t in self.tracks.values() if t is not track and t.position is not None]
        height = None
        if track.name in OBJECT_MODELS:
            tall, (lo, hi) = 2 * OBJECT_MODELS[track.name][1], self.params["model_height_range"]
            height = (tall * float(lo), tall * float(hi))
        reference, pose0 = reference_from_first_view(xyz, rgb, top, near=None if near is None else np.asarray(near),
                                                     name=track.name, taken=taken,
                                                     taken_within_m=float(self.params["taken_within_m"]), height_m=height)
        track.tracker = self._make(track.name, reference, pose0)

    async def _on_cloud(self, cloud: PointCloud) -> None:
        xyz, rgb = np.asarray(cloud.points), np.asarray(cloud.colors)
        for track in list(self.tracks.values()):
            try:
                if track.tracker is None:
                    await self.run_blocking(self._first_view, track, xyz, rgb)
                    if track.tracker is None:
                        continue
                estimate = await self.run_blocking(track.tracker.update, xyz, rgb, cloud.stamp.robot_time_s, "world",
                                                   cloud.origin)  # the camera: hidden faces left out
            except DomainError as exc:
                self.counters["track_errors"] += 1
                track.failures += 1
                if track.failures % 50 == 1:
                    self.log.warning("track_failed", object=track.name, error=str(exc), in_a_row=track.failures)
                continue
            track.failures = 0
            if self.tracks.get(track.name) is not track:
                continue  # stopped meanwhile
            track.position = np.asarray(estimate.pose[:3], dtype=float) if estimate.confident else None
            pose = estimate.pose
            covariance = np.where(np.isfinite(estimate.covariance), estimate.covariance, 1e6)
            if track.name not in self.pose_publishers:
                self.pose_publishers[track.name] = self.publisher(K.OBJECT_POSE.format(name=track.name))
            self.pose_publishers[track.name].put(ObjectPose(
                stamp=cloud.stamp, name=track.name, frame="world",
                pose=Pose(np.asarray(pose[:3]), Rotation.from_euler("xyz", pose[3:]).as_quat()),
                covariance=covariance, state=estimate.state.value, particles=int(estimate.particles),
                compute_time_s=float(estimate.compute_time), support=float(estimate.support)))
            self.counters[f"frames_{estimate.state.value}"] += 1


if __name__ == "__main__":
    main_for(TrackerActor)
