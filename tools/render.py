"""Render an Anvil run to PNG with ParaView, without a display.

    xvfb-run -a pvpython tools/render.py RUN [--field NAME] [--out PATH] [--all-frames]
    tools/render RUN ...            (the same, through the wrapper)

RUN is a run's output folder (holding series.pvd) or a .pvd file. Particles are coloured by
--field (default: von_mises, or the first field present); the rigid targets are drawn as
translucent grey surfaces (3-D) or dark lines (2-D). Without --all-frames the last frame is
written to --out (default RUN/render_FIELD.png); with it, every frame goes to the folder
--out (default RUN/render_FIELD/) as frame_NNNNNN.png, all with one colour range.

For 3-D scenes: --clip NX,NY,NZ cuts the particles and the targets by the plane through the
origin with that normal and keeps the side it points to (a die's cavity and the part inside
it, seen in section); --target-field NAME colours the targets by that cell field (e.g.
contact_pressure) instead of grey; --targets A,B shows only the targets named;
--no-particles leaves the particles out (a die's contact pressure seen without the part on
it); --view DX,DY,DZ looks from that direction at the scene (default 1,-1.6,1), z up;
--zoom F magnifies the view F times.

--check turns the render into a test of the files, as a user's ParaView would see them:
every frame must load with particles and target surfaces, the --expect-* values must
match, and the PNG must exist and not be blank. Any failure exits with status 1 and says
what was wrong.
"""

import argparse
import math
import os
import sys
import xml.etree.ElementTree as ET

PREFIX = "render: "


class RenderError(Exception):
    pass


def parse_arguments(argv):
    p = argparse.ArgumentParser(prog="tools/render", description=__doc__.split("\n\n")[0])
    p.add_argument("run", help="run output folder (with series.pvd) or a .pvd file")
    p.add_argument("--field", help="particle field to colour by (default: von_mises or the first present)")
    p.add_argument("--out", help="PNG file (one frame) or folder (--all-frames)")
    p.add_argument("--all-frames", action="store_true", help="write every frame, not only the last")
    p.add_argument("--size", default="1280x800", help="image size in pixels, WIDTHxHEIGHT (default 1280x800)")
    p.add_argument("--clip", metavar="NX,NY,NZ", help="3-D: keep the side of the plane through the origin that this normal points to")
    p.add_argument("--target-field", metavar="NAME", help="colour the targets by this cell field (e.g. contact_pressure)")
    p.add_argument("--targets", metavar="A,B,...", help="show only these targets")
    p.add_argument("--no-particles", action="store_true", help="leave the particles out of the picture")
    p.add_argument("--view", metavar="DX,DY,DZ", help="3-D: the direction to look from (default 1,-1.6,1), z up")
    p.add_argument("--zoom", type=float, default=1.0, help="magnify the framed view by this factor (default 1)")
    p.add_argument("--check", action="store_true",
                   help="verify frames, fields, counts and the image; exit 1 on any failure")
    p.add_argument("--expect-particles", type=int, metavar="N", help="with --check: particles in every frame")
    p.add_argument("--expect-fields", metavar="A,B,...", help="with --check: particle fields that must be present")
    p.add_argument("--expect-targets", type=int, metavar="N", help="with --check: number of target surfaces")
    args = p.parse_args(argv)
    try:
        w, h = (int(v) for v in args.size.lower().split("x"))
        if w < 16 or h < 16:
            raise ValueError
        args.size = [w, h]
    except ValueError:
        p.error("--size must be WIDTHxHEIGHT, e.g. 1280x800")
    if not (args.zoom > 0 and math.isfinite(args.zoom)):
        p.error("--zoom must be a positive number")
    for name in ("clip", "view"):
        text = getattr(args, name)
        if text is None:
            continue
        try:
            vector = [float(v) for v in text.split(",")]
            if len(vector) != 3 or not any(vector) or not all(math.isfinite(v) for v in vector):
                raise ValueError
        except ValueError:
            p.error(f"--{name} must be three numbers, not all zero, e.g. 0,1,0")
        setattr(args, name, vector)
    args.targets = [t for t in args.targets.split(",") if t] if args.targets else None
    return args


def find_pvd(run):
    if not os.path.exists(run):
        raise RenderError(f"no such file or folder: {run}")
    if os.path.isfile(run):
        return run
    candidate = os.path.join(run, "series.pvd")
    if os.path.isfile(candidate):
        return candidate
    found = sorted(f for f in os.listdir(run) if f.endswith(".pvd"))
    if len(found) == 1:
        return os.path.join(run, found[0])
    if not found:
        raise RenderError(f"{run} holds no .pvd file: is it a run's output folder?")
    raise RenderError(f"{run} holds several .pvd files ({', '.join(found)}): name one")


def read_collection(pvd):
    """The parts of the series as {part: (name, [files])}, from the .pvd itself, so that a bad
    file gets a plain message before ParaView sees it."""
    try:
        root = ET.parse(pvd).getroot()
    except ET.ParseError as e:
        raise RenderError(f"{pvd} is not a valid .pvd file: {e}")
    if root.get("type") != "Collection":
        raise RenderError(f"{pvd} is not a VTK collection (.pvd) file")
    parts = {}
    folder = os.path.dirname(os.path.abspath(pvd))
    for ds in root.iter("DataSet"):
        part = int(ds.get("part", "0"))
        name, files = parts.setdefault(part, (ds.get("name", f"part {part}"), []))
        path = os.path.join(folder, ds.get("file", ""))
        if not os.path.isfile(path):
            raise RenderError(f"{pvd} lists {ds.get('file')}, which does not exist")
        files.append(path)
    if not parts:
        raise RenderError(f"{pvd} lists no frames yet")
    return parts


class Series:
    """The .pvd loaded in ParaView, split into the particle block and the target blocks."""

    def __init__(self, pvd, parts):
        from paraview import simple as pv
        self.reader = pv.PVDReader(FileName=pvd)
        self.times = list(self.reader.TimestepValues) or [0.0]
        self.reader.UpdatePipeline(self.times[-1])
        hierarchy = self.reader.GetDataInformation().DataInformation.GetHierarchy()
        # Blocks are labelled with the .pvd's names; selectors need the hierarchy's node names.
        nodes = {hierarchy.GetAttributeOrDefault(n, "label", ""): hierarchy.GetNodeName(n)
                 for n in hierarchy.GetChildNodes(0, False)}
        self.particles = None
        self.targets = []
        for part in sorted(parts):
            name, files = parts[part]
            if name not in nodes:
                raise RenderError(f"ParaView did not load part '{name}' of the series")
            block = pv.ExtractBlock(Input=self.reader, Selectors=["/Root/" + nodes[name]])
            if files[0].endswith((".vtu", ".pvtu")) and self.particles is None:
                self.particles = block
            else:
                self.targets.append((name, block))
        if self.particles is None:
            raise RenderError("the series has no particle frames (.vtu or .pvtu)")

    def keep_targets(self, names):
        known = [n for n, _ in self.targets]
        unknown = [n for n in names if n not in known]
        if unknown:
            raise RenderError(f"unknown target(s) {', '.join(unknown)}; the series has: {', '.join(known)}")
        self.targets = [(n, b) for n, b in self.targets if n in names]

    def target_cell_range(self, field, times):
        lo, hi = math.inf, -math.inf
        for name, block in self.targets:
            for t in times:
                block.UpdatePipeline(t)
                info = block.GetDataInformation().DataInformation.GetCellDataInformation()
                array = info.GetArrayInformation(field)
                if array is None:
                    raise RenderError(f"target '{name}' has no cell field '{field}'")
                r = array.GetComponentRange(0)
                lo, hi = min(lo, r[0]), max(hi, r[1])
        if hi <= lo:
            hi = lo + (abs(lo) * 1e-6 or 1e-12)
        return lo, hi

    def particle_fields(self, t):
        self.particles.UpdatePipeline(t)
        info = self.particles.GetDataInformation().DataInformation.GetPointDataInformation()
        return {info.GetArrayInformation(i).GetName(): info.GetArrayInformation(i).GetNumberOfComponents()
                for i in range(info.GetNumberOfArrays())}

    def particle_count(self, t):
        self.particles.UpdatePipeline(t)
        return self.particles.GetDataInformation().GetNumberOfPoints()

    def field_range(self, field, components, times):
        lo, hi = math.inf, -math.inf
        for t in times:
            self.particles.UpdatePipeline(t)
            array = self.particles.PointData[field]
            r = array.GetRange(-1 if components > 1 else 0)
            lo, hi = min(lo, r[0]), max(hi, r[1])
        if hi <= lo:  # a uniform field still needs a range to map colours
            pad = abs(lo) * 1e-6 or 1e-12
            lo, hi = lo - pad, hi + pad
        return lo, hi


def choose_field(fields, wanted):
    if not fields:
        raise RenderError("the particles carry no fields to colour by")
    if wanted is None:
        return "von_mises" if "von_mises" in fields else sorted(fields)[0]
    if wanted not in fields:
        raise RenderError(f"unknown field '{wanted}'; the particles have: {', '.join(sorted(fields))}")
    return wanted


def particle_spacing(info, count):
    """A guess at the particle spacing from the bounds and count, for the splat size."""
    b = info.GetBounds()
    extents = [b[1] - b[0], b[3] - b[2], b[5] - b[4]]
    scale = max(extents) if max(extents) > 0 else 1.0
    used = [e for e in extents if e > 1e-9 * scale]
    if count < 2 or not used:
        return 0.01 * scale
    return (math.prod(used) / count) ** (1.0 / len(used))


def clipped(source, normal):
    from paraview import simple as pv
    if normal is None:
        return source
    clip = pv.Clip(Input=source)
    clip.ClipType = "Plane"
    clip.ClipType.Origin = [0.0, 0.0, 0.0]
    clip.ClipType.Normal = [-v for v in normal]  # Clip keeps the side the normal points away from
    if hasattr(clip, "Crinkleclip"):
        clip.Crinkleclip = 0
    return clip


def set_up_view(series, times, field, components, value_range, size, options):
    from paraview import simple as pv
    view = pv.CreateView("RenderView")
    view.ViewSize = size
    view.OrientationAxesVisibility = 1
    view.Background = [1.0, 1.0, 1.0]
    if hasattr(view, "UseColorPaletteForBackground"):
        view.UseColorPaletteForBackground = 0

    t = series.times[-1]
    info = series.particles.GetDataInformation()
    particle_source = clipped(series.particles, options.clip)
    particles = pv.Show(particle_source, view)
    if options.no_particles:
        pv.Hide(particle_source, view)
    particles.SetRepresentationType("Point Gaussian")
    particles.GaussianRadius = 0.5 * particle_spacing(info, info.GetNumberOfPoints())
    particles.ShaderPreset = "Sphere"
    pv.ColorBy(particles, ("POINTS", field, "Magnitude") if components > 1 else ("POINTS", field))
    lut = pv.GetColorTransferFunction(field)
    lut.ApplyPreset("Viridis (matplotlib)", True)
    lut.RescaleTransferFunction(*value_range)
    lut.AutomaticRescaleRangeMode = "Never"
    bar = pv.GetScalarBar(lut, view)
    bar.Title = field
    bar.ComponentTitle = "magnitude" if components > 1 else ""
    bar.TitleColor = bar.LabelColor = [0.1, 0.1, 0.1]
    particles.SetScalarBarVisibility(view, not options.no_particles)

    # A plane-strain run lies in z = 0: its targets are segments, drawn as lines.
    two_d = True
    for source in [series.particles] + [b for _, b in series.targets]:
        source.UpdatePipeline(t)
        z = source.GetDataInformation().GetBounds()[4:6]
        if source.GetDataInformation().GetNumberOfPoints() and z[1] - z[0] > 0:
            two_d = False
    for name, block in series.targets:
        shown = pv.Show(clipped(block, options.clip), view)
        shown.ColorArrayName = ["POINTS", ""]
        if options.target_field:
            pv.ColorBy(shown, ("CELLS", options.target_field))
            target_lut = pv.GetColorTransferFunction(options.target_field)
            target_lut.ApplyPreset("Inferno (matplotlib)", True)
            target_lut.RescaleTransferFunction(*options.target_range)
            target_lut.AutomaticRescaleRangeMode = "Never"
            target_bar = pv.GetScalarBar(target_lut, view)
            target_bar.Title = options.target_field
            target_bar.ComponentTitle = ""
            target_bar.TitleColor = target_bar.LabelColor = [0.1, 0.1, 0.1]
            target_bar.WindowLocation = "Any Location"
            target_bar.Position = [0.02, 0.1]
            shown.SetScalarBarVisibility(view, True)
        elif two_d:
            shown.AmbientColor = shown.DiffuseColor = [0.25, 0.25, 0.25]
            shown.LineWidth = 3.0
        else:
            shown.AmbientColor = shown.DiffuseColor = [0.6, 0.6, 0.65]
            # the particles under a die stay visible; a cut shows the die's section opaque
            shown.Opacity = 1.0 if options.clip else 0.35

    label = pv.Text(Text="")
    label_display = pv.Show(label, view)
    label_display.WindowLocation = "Upper Left Corner"
    label_display.Color = [0.1, 0.1, 0.1]
    label_display.FontSize = 14

    camera = view.GetActiveCamera()
    if two_d:
        view.InteractionMode = "2D"
        camera.SetPosition(0, 0, 1)
        camera.SetFocalPoint(0, 0, 0)
        camera.SetViewUp(0, 1, 0)
    else:
        camera.SetPosition(*(options.view or [1.0, -1.6, 1.0]))
        camera.SetFocalPoint(0, 0, 0)
        camera.SetViewUp(0, 0, 1)
    # Frame what moves over all rendered times, so a die never leaves the picture.
    box = [math.inf, -math.inf] * 3
    for time in times:
        shown_sources = [] if options.no_particles else [series.particles]
        for source in shown_sources + [b for _, b in series.targets]:
            source.UpdatePipeline(time)
            if source.GetDataInformation().GetNumberOfPoints() == 0:
                continue
            b = source.GetDataInformation().GetBounds()
            for k in range(3):
                box[2 * k] = min(box[2 * k], b[2 * k])
                box[2 * k + 1] = max(box[2 * k + 1], b[2 * k + 1])
    view.ViewTime = t
    view.ResetCamera(*box)
    camera.Zoom(options.zoom)
    return view, label


def render(view, label, t, path, size):
    from paraview import simple as pv
    view.ViewTime = t
    label.Text = f"t = {t:.6g} s"
    pv.SaveScreenshot(path, view, ImageResolution=size)


def check_image(path):
    """A blank render (empty scene, failed OpenGL) is one flat colour: count the pixels that
    differ from the corner's colour and the distinct colours among them."""
    if not os.path.isfile(path) or os.path.getsize(path) == 0:
        raise RenderError(f"the image {path} was not written")
    from vtkmodules.vtkIOImage import vtkPNGReader
    reader = vtkPNGReader()
    reader.SetFileName(path)
    reader.Update()
    image = reader.GetOutput()
    pixels = image.GetPointData().GetScalars()
    if pixels is None or pixels.GetNumberOfTuples() == 0:
        raise RenderError(f"{path} is not a readable PNG")
    comps = min(3, pixels.GetNumberOfComponents())
    n = pixels.GetNumberOfTuples()
    background = tuple(pixels.GetComponent(0, c) for c in range(comps))
    differing, colours = 0, set()
    for i in range(0, n, 7):  # a sample is plenty to tell a picture from a blank
        px = tuple(pixels.GetComponent(i, c) for c in range(comps))
        if px != background:
            differing += 1
            colours.add(px)
    share = differing / ((n + 6) // 7)
    if share < 0.01 or len(colours) < 10:
        raise RenderError(f"{path} looks blank: {100 * share:.2f}% of pixels drawn, {len(colours)} colours")
    return share


def check_series(series, args, field):
    expected_fields = [f for f in (args.expect_fields or "").split(",") if f]
    for t in series.times:
        count = series.particle_count(t)
        if count == 0:
            raise RenderError(f"the particle frame at t = {t:g} s is empty")
        if args.expect_particles is not None and count != args.expect_particles:
            raise RenderError(f"the frame at t = {t:g} s has {count} particles, expected {args.expect_particles}")
        fields = series.particle_fields(t)
        missing = [f for f in expected_fields + [field] if f not in fields]
        if missing:
            raise RenderError(f"the frame at t = {t:g} s lacks field(s) {', '.join(missing)}; "
                              f"it has {', '.join(sorted(fields))}")
        for name, block in series.targets:
            block.UpdatePipeline(t)
            if block.GetDataInformation().GetNumberOfCells() == 0:
                raise RenderError(f"target '{name}' has no surface cells at t = {t:g} s")
    if args.expect_targets is not None and len(series.targets) != args.expect_targets:
        raise RenderError(f"the series has {len(series.targets)} target(s), expected {args.expect_targets}")


def main(argv):
    args = parse_arguments(argv)
    pvd = find_pvd(args.run)
    parts = read_collection(pvd)
    run_dir = os.path.dirname(os.path.abspath(pvd))
    series = Series(pvd, parts)
    fields = series.particle_fields(series.times[-1])
    field = choose_field(fields, args.field)
    if args.check:
        check_series(series, args, field)

    times = series.times if args.all_frames else series.times[-1:]
    if args.targets is not None:
        series.keep_targets(args.targets)
    if (args.clip or args.view) and series.particles.GetDataInformation().GetBounds()[5] == \
            series.particles.GetDataInformation().GetBounds()[4]:
        raise RenderError("--clip and --view are for 3-D runs")
    args.target_range = series.target_cell_range(args.target_field, times) if args.target_field else None
    view, label = set_up_view(series, times, field, fields[field],
                              series.field_range(field, fields[field], times), args.size, args)
    if args.all_frames:
        folder = args.out or os.path.join(run_dir, f"render_{field}")
        os.makedirs(folder, exist_ok=True)
        outputs = [os.path.join(folder, f"frame_{i:06d}.png") for i in range(len(times))]
    else:
        outputs = [args.out or os.path.join(run_dir, f"render_{field}.png")]
        parent = os.path.dirname(os.path.abspath(outputs[0]))
        if not os.path.isdir(parent):
            raise RenderError(f"cannot write {outputs[0]}: folder {parent} does not exist")
    for t, path in zip(times, outputs):
        if os.path.exists(path):
            os.remove(path)  # a stale image must not pass for a new one
        render(view, label, t, path, args.size)
        if args.check:
            check_image(path)
        shown = [] if args.no_particles else [f"particles by {field}"]
        if args.target_field:
            shown.append(f"targets by {args.target_field}")
        print(f"{PREFIX}wrote {path} (t = {t:g} s, {', '.join(shown) or 'targets only'})")
    if args.check:
        print(f"{PREFIX}check passed: {len(series.times)} frame(s), {series.particle_count(series.times[-1])} "
              f"particles, {len(series.targets)} target(s), fields {', '.join(sorted(fields))}")
    return 0


def leave(status):
    # ParaView 5.11 on Xvfb/Mesa aborts with GLXBadContext while tearing its OpenGL context
    # down at interpreter exit, after every image is written; leaving at once keeps the
    # exit status ours. Everything we write is flushed first.
    sys.stdout.flush()
    sys.stderr.flush()
    os._exit(status)


if __name__ == "__main__":
    try:
        status = main(sys.argv[1:])
    except RenderError as e:
        print(f"{PREFIX}error: {e}", file=sys.stderr)
        status = 1
    except SystemExit as e:  # argparse: --help, or a usage error
        status = e.code if isinstance(e.code, int) else 2
    leave(status)
