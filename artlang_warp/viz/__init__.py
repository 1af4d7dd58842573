"""Pictures rendered with the project's own rasterizer."""

from .pictures import (abstention_picture, before_after_picture, command_picture, contact_sheet, sweep_picture,
                       write_index)
from .render import render_asset, save_png, viewer_camera

__all__ = ["render_asset", "viewer_camera", "save_png", "before_after_picture", "sweep_picture",
           "abstention_picture", "command_picture", "contact_sheet", "write_index"]
