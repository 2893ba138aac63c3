"""An `anvil run --out DIR` folder: every scene constant a check needs comes from the run's
DIR/scene.resolved.yaml (all defaults filled in, the spacing factor applied), the
measurements from its history.csv, summary.json and last frame."""
import csv, functools, json, os, re

import yaml

# the scene's `units` (cases/README.md): the length unit of shapes and spacings
LENGTH_UNITS = {"m": 1.0, "mm": 1e-3}


class SceneError(ValueError):
    """A scene lacks a key a check needs, or has more bodies or targets than it expects."""


class Scene:
    """A scene file as yaml.safe_load reads it; lengths come out in m."""

    def __init__(self, path):
        self.path = path
        with open(path) as f:
            self.data = yaml.safe_load(f)

    def get(self, *keys):
        node = self.data
        for i, key in enumerate(keys):
            if not isinstance(node, dict) or key not in node:
                raise SceneError(f"{self.path}: no key {'.'.join(map(str, keys[:i + 1]))}; "
                                 "the check of this case needs it")
            node = node[key]
        return node

    def length(self, *keys, unit="m"):
        """A length or a point (a list) in m, or in `unit`."""
        value = self.get(*keys)
        scale = LENGTH_UNITS[self.get("units")] / LENGTH_UNITS[unit]
        return [float(x) * scale for x in value] if isinstance(value, list) else float(value) * scale

    def only(self, group):
        """The name of the scene's one body or target."""
        names = list(self.get(group))
        if len(names) != 1:
            raise SceneError(f"{self.path}: {group} has {len(names)} entries ({', '.join(names)}); "
                             "the check expects one")
        return names[0]

    def body(self, *keys):
        return self.get("bodies", self.only("bodies"), *keys)

    def body_length(self, *keys, unit="m"):
        """A length or point of the one body, in m or in `unit`."""
        return self.length("bodies", self.only("bodies"), *keys, unit=unit)

    def expect_shape(self, kind):
        """Refuses a scene whose one body's shape is not of this type."""
        if self.body("shape", "type") != kind:
            raise SceneError(f"{self.path}: bodies.{self.only('bodies')}.shape is a "
                             f"{self.body('shape', 'type')}; the check expects a {kind}")

    def material(self, *keys):
        """A key of the one body's material."""
        return self.get("materials", self.body("material"), *keys)

    def speed(self, axis):
        """The body's initial speed along an axis (m/s; velocities are in m/s whatever the units)."""
        return abs(float(self.body("velocity")[axis]))


def read_history(path):
    with open(path) as f:
        rows = list(csv.reader(f))
    head = rows[0]
    cols = {k: [float(r[i]) for r in rows[1:]] for i, k in enumerate(head)}
    return cols


def contact_window(t, f):
    """First and last history rows with a contact force; each edge is placed midway between
    the last row without and the first row with force, so the duration is resolved to about
    one output interval."""
    on = [i for i, x in enumerate(f) if x > 0]
    if not on:
        return None
    i0, i1 = on[0], on[-1]
    t_on = 0.5 * (t[i0 - 1] + t[i0]) if i0 > 0 else t[i0]
    t_off = 0.5 * (t[i1] + t[i1 + 1]) if i1 + 1 < len(t) else t[i1]
    return t_on, t_off


class Run:
    """The output folder of one `anvil run`."""

    def __init__(self, out):
        self.out = out

    @functools.cached_property
    def scene(self):
        return Scene(os.path.join(self.out, "scene.resolved.yaml"))

    @functools.cached_property
    def history(self):
        return read_history(os.path.join(self.out, "history.csv"))

    @functools.cached_property
    def summary(self):
        with open(os.path.join(self.out, "summary.json")) as f:
            return json.load(f)

    @property
    def spacing(self):
        """The particle spacing the run used (m): its body's, units and spacing factor applied."""
        return self.scene.body_length("spacing")

    def body_velocity(self, name, axis=1):
        return self.summary["bodies"][name]["mean_velocity"][axis]

    @functools.cached_property
    def last_frame(self):
        """Positions and point fields of the last particle frame, as numpy arrays."""
        import numpy as np
        from vtkmodules.util.numpy_support import vtk_to_numpy
        from vtkmodules.vtkIOXML import vtkXMLPUnstructuredGridReader, vtkXMLUnstructuredGridReader
        # A frame is particles_NNNNNN.vtu, or .pvtu with a piece per rank (particles_NNNNNN_rK.vtu).
        frames = sorted(f for f in os.listdir(os.path.join(self.out, "frames"))
                        if re.fullmatch(r"particles_\d{6}\.p?vtu", f))
        reader = vtkXMLPUnstructuredGridReader() if frames[-1].endswith(".pvtu") else vtkXMLUnstructuredGridReader()
        reader.SetFileName(os.path.join(self.out, "frames", frames[-1]))
        reader.Update()
        grid = reader.GetOutput()
        pd = grid.GetPointData()
        fields = {pd.GetArrayName(i): vtk_to_numpy(pd.GetArray(i)) for i in range(pd.GetNumberOfArrays())}
        return np.asarray(vtk_to_numpy(grid.GetPoints().GetData()), dtype=float), fields

    def spacing_factor(self, scene_path):
        """How many times the scene file's spacing the run used (the resolved scene keeps the
        scene's units, so the two spacings compare as written)."""
        scene = Scene(scene_path)
        return (float(self.scene.body("spacing"))
                / float(scene.get("bodies", self.scene.only("bodies"), "spacing")))
