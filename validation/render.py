"""Offscreen pictures of a slump run's frames (pyvista), for the validation figures.

A frame is drawn as the paper draws its Figs. 4 and 6-16: the concrete's
particles as points, the paste light grey, each aggregate class in its own
colour (solver/effects/aggregates.py: the i-th class of ``aggregates.diameters`` is tag
i + 1), the fibres as black segments between their two ends
(solver/effects/fibres.py), seen from above (with the 500 mm circle of EN 12350-8's
plate) or from the side, in parallel projection so that lengths read true.
Wall particles are not drawn. Only the concrete on the plate is in the picture;
the lengths in the panel's corner give its scale.
"""
import os

import numpy as np

os.environ.setdefault("VTK_DEFAULT_OPENGL_WINDOW", "vtkEGLRenderWindow")  # offscreen without a failed X attempt

from solver.core import species

from solver.effects import fibres  # noqa: E402
from solver.core.particles import FLUID  # noqa: E402

PASTE = (0.70, 0.70, 0.70)
PASTE_DEPTH = 1.3  # the paste's opacity summed over the cone's height (one particle: 1.3 r0 / 0.3 m)
CLASSES = [(0.80, 0.10, 0.10), (0.10, 0.30, 0.85), (0.10, 0.60, 0.20)]  # aggregate tags 1, 2, 3
VIEWS = ("top", "side")


def picture(points, kind, tag, view, extent, size=(520, 520), point_size=None):
    """RGB image (H, W, 3 uint8) of one frame: ``points`` (m), ``kind`` and ``tag`` per particle.

    ``extent`` (m): half the width shown, centred on the cone's axis.
    """
    import pyvista as pv

    fluid = kind == FLUID
    x, t = points[fluid], tag[fluid]
    pl = pv.Plotter(off_screen=True, window_size=size)
    pl.set_background("white")
    ps = point_size or max(2.0, 1.2 * size[0] / (2 * extent) * _spacing(len(x)))  # about a spacing across
    end = species.is_fibre_end(t)
    paste = (t == 0) | end
    if paste.any():
        # Translucent, so that the aggregates and fibres inside the concrete show through it, as in the paper's figures.
        opacity = min(0.5, PASTE_DEPTH * _spacing(len(x)) / 0.3)
        pl.add_points(x[paste], color=PASTE, point_size=ps, opacity=opacity, render_points_as_spheres=False)
    for k, colour in enumerate(CLASSES, 1):
        mine = t == k
        if mine.any():
            pl.add_points(x[mine], color=colour, point_size=ps, render_points_as_spheres=False)
    first, second = fibres.pairs(t)
    if len(first):
        seg = np.empty((2 * len(first), 3))
        seg[0::2], seg[1::2] = x[first], x[second]
        lines = np.column_stack([np.full(len(first), 2), 2 * np.arange(len(first)), 2 * np.arange(len(first)) + 1]).ravel()
        pl.add_mesh(pv.PolyData(seg, lines=lines), color="black", line_width=2)
    if view == "top":
        circle = pv.Circle(radius=0.25, resolution=180)
        pl.add_mesh(circle.extract_feature_edges(), color=(0.2, 0.2, 0.2), line_width=1)
        pl.view_xy()
    else:
        pl.view_xz()
    pl.enable_parallel_projection()
    pl.camera.parallel_scale = extent
    cam = list(pl.camera.focal_point)
    cam[0], cam[1] = 0.0, 0.0
    if view == "side":
        cam[2] = extent * 0.9
    pl.camera.focal_point = cam
    pos = list(pl.camera.position)
    pos[0], pos[1] = (0.0, 0.0) if view == "top" else (0.0, -10.0)
    if view == "side":
        pos[2] = cam[2]
    pl.camera.position = pos
    image = pl.screenshot(return_img=True)
    pl.close()
    return image


def _spacing(n):
    """The spacing (m) of n particles filling the Abrams cone (its volume 5.498e-3 m^3)."""
    return (5.498e-3 / max(n, 1)) ** (1.0 / 3.0)
