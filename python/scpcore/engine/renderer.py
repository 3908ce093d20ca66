"""Renderer: the robot camera's off-screen view of a World (RGB and body-id images) over its C handle."""

from __future__ import annotations

import numpy as np

from ..errors import InvalidArgumentError
from .binding import OwnedHandle, check, checked_array, ffi, lib, pointer
from .model import Model
from .options import GL_BACKENDS, c_defaults, renderer_options
from .world import World

__all__ = ["Renderer"]


class Renderer(OwnedHandle):
    """The robot camera's off-screen view. backend: "auto" (SCP_GL or EGL, then OSMesa), "egl" or "osmesa"; an
    option left None is scp_renderer_options_default's (128 x 128 pixels, 90 degrees vertical)."""

    _kind = "renderer"

    def __init__(
        self,
        model: Model,
        *,
        width: int | None = None,
        height: int | None = None,
        fov_y_deg: float | None = None,
        near_clip: float | None = None,
        far_clip: float | None = None,
        backend: str = "auto",
    ) -> None:
        self.model = model
        options = renderer_options(c_defaults("scp_renderer_options"), width=width, height=height,
                                   fov_y_deg=fov_y_deg, near_clip=near_clip, far_clip=far_clip, backend=backend)
        out = ffi.new("scp_renderer**")
        check(lib.scp_renderer_create(model.handle, options, out))
        self._own(out[0], lib.scp_renderer_free)
        info = ffi.new("scp_renderer_info*")
        check(lib.scp_renderer_get_info(self._handle, info))
        self.width, self.height = int(info.width), int(info.height)
        self.backend = {v: k for k, v in GL_BACKENDS.items()}[int(info.backend)]
        self.gl_vendor = ffi.string(info.gl_vendor).decode()
        self.gl_renderer = ffi.string(info.gl_renderer).decode()
        self.gl_version = ffi.string(info.gl_version).decode()

    def render(
        self, world: World, out: np.ndarray | None = None, body_ids: np.ndarray | bool = False
    ) -> np.ndarray | tuple[np.ndarray, np.ndarray]:
        """RGB image (height, width, 3) uint8, row 0 at the top; with body_ids=True (or an (height, width)
        int32 array to fill) also the per-pixel body id (0 = nothing)."""
        shape = (self.height, self.width)
        rgb = np.empty(shape + (3,), np.uint8) if out is None else checked_array(out, np.uint8, shape + (3,), "out")
        ids: np.ndarray | None = None
        if body_ids is True:
            ids = np.empty(shape, np.int32)
        elif isinstance(body_ids, np.ndarray):
            ids = checked_array(body_ids, np.int32, shape, "body_ids")
        elif body_ids is not False:
            raise InvalidArgumentError("body_ids: expected True, False or an int32 array")
        if world.model.state_size != self.model.state_size or world.model.body_names != self.model.body_names:
            raise InvalidArgumentError("render: the world was built from another model than the renderer")
        check(
            lib.scp_render(
                self.handle,
                world.handle,
                pointer(rgb, "uint8_t*"),
                rgb.size,
                pointer(ids, "int32_t*") if ids is not None else ffi.NULL,
                ids.size if ids is not None else 0,
            )
        )
        return (rgb, ids) if ids is not None else rgb
