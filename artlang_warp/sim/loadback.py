"""Load our exports back into Newton: the proof that they are usable in a simulator."""

from __future__ import annotations

from pathlib import Path

from ..errors import ExportError

__all__ = ["newton_joint_summary", "import_newton"]


def import_newton():
    """Import warp and newton quietly, with a clear error naming what to install."""
    try:
        import warp as wp

        wp.config.log_level = wp.LOG_WARNING
        import newton
    except ImportError as exc:  # pragma: no cover - newton is a dependency
        raise ExportError(f"Newton is not installed ({exc}); pip install 'newton[sim,importers]'") from None
    return wp, newton


def newton_joint_summary(path: Path) -> list[tuple[str, float | None, float | None]]:
    """(type, lower, upper) of every non-fixed joint Newton reads from a URDF or USD file."""
    wp, newton = import_newton()
    builder = newton.ModelBuilder()
    path = Path(path)
    if path.suffix.lower() == ".urdf":
        builder.add_urdf(str(path), floating=False)
    else:
        builder.add_usd(str(path))
    model = builder.finalize(device="cpu")
    types = model.joint_type.numpy()
    lower = model.joint_limit_lower.numpy()
    upper = model.joint_limit_upper.numpy()
    qd_start = model.joint_qd_start.numpy()
    out = []
    names = {int(newton.JointType.REVOLUTE): "revolute", int(newton.JointType.PRISMATIC): "prismatic"}
    for i, t in enumerate(types):
        if int(t) in names:
            d = int(qd_start[i])
            out.append((names[int(t)], float(lower[d]), float(upper[d])))
    return out
