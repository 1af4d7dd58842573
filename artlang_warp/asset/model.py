"""The public ``Asset``: an articulation graph plus its language data, field and provenance."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any, Mapping, Sequence

import numpy as np

from ..errors import AssetError
from .graph import ArticulationGraph, axis_name

if TYPE_CHECKING:  # pragma: no cover
    import trimesh

__all__ = ["Asset"]


@dataclass
class Asset:
    """A language-controllable articulated asset.

    ``graph`` holds parts, joints and the canonical frame; ``arrays`` holds what later stages cache
    into the persistent format (anchor embeddings, dense field samples, prototypes), keyed by name.
    """

    graph: ArticulationGraph
    """The articulation graph (parts, joints, frame)."""
    name: str = "asset"
    """Asset (URDF robot) name."""
    source: str | None = None
    """Where the asset was loaded from (path or ``procedural:CATEGORY:SEED``)."""
    meta: dict = field(default_factory=dict)
    """JSON-serialisable metadata: category, open states, binding report, versions..."""
    arrays: dict[str, np.ndarray] = field(default_factory=dict)
    """Named arrays cached by later stages (anchors, field, prototypes), saved in the asset folder."""

    # ------------------------------------------------------------------ labels
    @property
    def frame(self):
        return self.graph.frame

    def label(self, part: str) -> str | None:
        return self.graph.parts[part].label

    def set_labels(self, labels: Mapping[str, str]) -> None:
        """Name parts: ``{link_name: phrase}``; unknown link names are an error."""
        for name, phrase in labels.items():
            if name not in self.graph.parts:
                raise AssetError(f"labels name unknown part {name!r}; parts: {list(self.graph.parts)[:20]}")
            self.graph.parts[name].label = phrase

    # ---------------------------------------------------------------- geometry
    def posed_mesh(self, state: Mapping[str, float] | None = None) -> "trimesh.Trimesh":
        """The whole asset at a configuration as one trimesh in the base frame."""
        import trimesh

        v, f, ids = self.graph.posed_mesh(state)
        mesh = trimesh.Trimesh(v, f, process=False)
        mesh.metadata["part_ids"] = ids
        mesh.metadata["part_names"] = self.graph.part_names
        return mesh

    def bounds(self, state: Mapping[str, float] | None = None) -> np.ndarray:
        v, _, _ = self.graph.posed_mesh(state)
        if len(v) == 0:
            return np.zeros((2, 3))
        return np.stack([v.min(0), v.max(0)])

    # -------------------------------------------------------------------- info
    def info(self) -> dict:
        """The ``artlang info --json`` document: frame, parts, joints (axis/pivot in the base frame at rest)."""
        g = self.graph
        joints = []
        for j in g.joints:
            axis, pivot = g.joint_world(j)
            entry = {
                "name": j.name,
                "type": j.type.value,
                "parent": j.parent,
                "child": j.child,
                "axis": [float(x) for x in axis] if j.movable else [0.0, 0.0, 0.0],
                "pivot": None if pivot is None else [float(x) for x in pivot],
                "lower": j.lower,
                "upper": j.upper,
                "unit": j.unit,
                "q0": j.q0 if j.movable else None,
                "q1": j.q1 if j.movable else None,
                "rest": j.rest if j.movable else None,
                "child_label": g.parts[j.child].label,
            }
            if j.confidence is not None:
                entry["confidence"] = j.confidence
                entry["low_confidence"] = bool(j.attributes.get("low_confidence", False))
            if "open_state" in j.attributes:
                entry["open_state"] = j.attributes["open_state"]
            joints.append(entry)
        parts = [
            {
                "name": p.name,
                "label": p.label,
                "raw_label": p.raw_label,
                "movable": g.is_movable(p.name),
                "joint": None if g.driving_joint(p.name) is None else g.driving_joint(p.name).name,
                "vertices": int(len(p.vertices)),
                "faces": int(len(p.faces)),
                "area": p.surface_area,
                **({"visual_parts": p.attributes["visual_parts"].split(",")}
                   if isinstance(p.attributes.get("visual_parts"), str) else {}),
            }
            for p in g.parts.values()
        ]
        return {
            "name": self.name,
            "source": self.source,
            "frame": g.frame.to_json(),
            "root": g.root,
            "parts": parts,
            "joints": joints,
        }

    # ----------------------------------------------------------- later stages
    def ground(self, command: str, state: Mapping[str, float] | None = None, **options: Any):
        """Ground a natural-language command against this asset (see ``artlang_warp.grounding``)."""
        from ..grounding import ground

        return ground(self, command, state=state, **options)

    def actuate(self, commands: Sequence[str], state: Mapping[str, float] | None = None, **options: Any) -> np.ndarray:
        """Ground a batch of commands; one configuration row per command, columns ``movable_joint_names``."""
        from ..grounding import actuate

        return actuate(self, commands, state=state, **options)

    @property
    def movable_joint_names(self) -> list[str]:
        return [j.name for j in self.graph.movable_joints]

    def save(self, path) -> None:
        """Write the persistent asset folder (see ``artlang_warp.asset.store``)."""
        from .store import save_asset

        save_asset(self, path)

    def __repr__(self) -> str:
        g = self.graph
        movable = ", ".join(f"{j.name}:{j.type.value}" for j in g.movable_joints)
        return (f"Asset({self.name!r}, parts={g.part_count}, movable=[{movable}], "
                f"frame=up {axis_name(g.frame.up)} front {axis_name(g.frame.front)})")
