"""Read the packaged TALOS URDF into a MuJoCo MjSpec (mesh paths resolved, visual meshes dropped)."""

from __future__ import annotations

import mujoco

from domain.robot import talos

_PACKAGE_PREFIX = "package:///example-robot-data/"
_MUJOCO_ELEMENT = (
    '<mujoco><compiler discardvisual="true" fusestatic="false" balanceinertia="true"/></mujoco>'
)


def urdf_text() -> str:
    """The TALOS URDF with `package://` mesh URIs replaced by absolute paths and a <mujoco> element."""
    share = talos.share_dir()
    text = talos.urdf_path().read_text()
    text = text.replace(_PACKAGE_PREFIX, str(share / "example-robot-data") + "/")
    text = text.replace("package://example-robot-data/", str(share / "example-robot-data") + "/")
    start = text.find("<robot")
    close = text.find(">", start) + 1
    return text[:close] + _MUJOCO_ELEMENT + text[close:]


def urdf_spec() -> mujoco.MjSpec:
    """A fresh MjSpec of TALOS as the URDF describes it (fixed base, no actuators or sensors).

    Fixed joints are kept as bodies (`fusestatic="false"`) so that every URDF frame that hyoka
    names (soles, hands, F/T links, IMU, camera) exists as a MuJoCo body. The URDF's mimic joints
    become MuJoCo joint equality constraints.
    """
    return mujoco.MjSpec.from_string(urdf_text())
