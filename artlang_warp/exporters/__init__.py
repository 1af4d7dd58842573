"""Language-annotated URDF and USD exporters."""

from .layout import export_layout, mass_properties
from .urdf import ARTLANG_NS, export_urdf
from .usd import export_usd

__all__ = ["export_urdf", "export_usd", "export_layout", "mass_properties", "ARTLANG_NS"]
