#!/usr/bin/env python3
"""superz against VTK's fixed-point CPU ray caster (the one inside 3D Slicer), in one run.

Run under xvfb-run with a Python that has VTK 9 (Debian: python3-vtk9, for /usr/bin/python3):

    xvfb-run -a /usr/bin/python3 bench/peers/vtk_peer.py scenes/solids.toml

It exports the scene with `superz export` (the voxels superz generates or loads, the resolved
camera, the materials), renders the same label volume with the same camera, image size, sample
distance and per-label colour and opacity with vtkFixedPointVolumeRayCastMapper on --threads
threads, times its full frame and a probe-move frame (the probe's triangles moved, the window
rendered again), runs `superz render --stats` and `superz bench --json` on the same scene, and
prints one table with the ratios that issue 15 names. README.md beside it says what differs.
Exit status 77 when VTK cannot be imported (a test runner's "skipped").
"""

import argparse
import json
import math
import os
import statistics
import subprocess
import sys
import tempfile
import time

SKIP = 77  # ctest's SKIP_RETURN_CODE
HERE = os.path.dirname(os.path.abspath(__file__))
DEFAULT_SUPERZ = os.path.normpath(os.path.join(HERE, "..", "..", "build", "bin", "superz"))

try:
    import vtk
except ImportError as error:
    print(f"vtk_peer.py: skipped: cannot import vtk ({error}); on Debian install python3-vtk9 "
          f"and run it with /usr/bin/python3", file=sys.stderr)
    sys.exit(SKIP)


def parse_args():
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("scene", help="a superz scene file (.toml)")
    p.add_argument("--superz", default=os.environ.get("SUPERZ", DEFAULT_SUPERZ),
                   help="the superz program (default: build/bin/superz, or $SUPERZ)")
    p.add_argument("--set", action="append", default=[], metavar="KEY=VALUE",
                   help="a scene override, passed to every superz command")
    p.add_argument("--threads", type=int, default=2, help="VTK's ray-casting threads")
    p.add_argument("--full-repeats", type=int, default=7, help="VTK full frames timed")
    p.add_argument("--probe-moves", type=int, default=30, help="VTK probe-move frames timed")
    p.add_argument("--bench-frames", type=int, default=120, help="superz bench --frames")
    p.add_argument("--out", help="folder for vtk.png, superz.png and peer.json "
                                 "(default: peers_out/SCENE_NAME)")
    args = p.parse_args()
    for name in ("threads", "full_repeats", "probe_moves"):
        if getattr(args, name) < 1:
            p.error(f"--{name.replace('_', '-')}: got {getattr(args, name)}, expected at least 1")
    if args.bench_frames < 2:
        p.error(f"--bench-frames: got {args.bench_frames}, expected at least 2")
    if not os.access(args.superz, os.X_OK):
        p.error(f"--superz: {args.superz} is not an executable, expected the superz program "
                f"(build it first)")
    if not os.path.isfile(args.scene):
        p.error(f"scene: {args.scene} is not a file, expected a superz scene")
    if args.out is None:
        args.out = os.path.join("peers_out", os.path.splitext(os.path.basename(args.scene))[0])
    return args


def superz(args, *command):
    """Runs one superz command with the scene and the overrides; its output goes to stderr."""
    sets = [a for s in args.set for a in ("--set", s)]
    argv = [args.superz, command[0], args.scene, *command[1:], *sets]
    done = subprocess.run(argv, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    sys.stderr.write(done.stdout)
    if done.returncode != 0:
        sys.exit(f"vtk_peer.py: {' '.join(argv)} failed with exit status {done.returncode}")


# --- the peer: VTK's pipeline for what scene.json describes ---------------------------------

def label_volume(export_dir, volume):
    """labels.nii.gz on superz's grid. vtkNIFTIImageReader keeps the sform apart (its output's
    origin is 0), so the origin is set from scene.json; the voxel axes are W's (no rotation)."""
    reader = vtk.vtkNIFTIImageReader()
    reader.SetFileName(os.path.join(export_dir, volume["file"]))
    reader.Update()
    identity = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]]
    if volume.get("direction", identity) != identity:
        sys.exit(f"vtk_peer.py: {volume['file']}: the grid is turned (direction "
                 f"{volume['direction']}); this peer handles axis-aligned grids only")
    spacing = reader.GetOutput().GetSpacing()
    if any(abs(a - b) > 1e-6 * b for a, b in zip(spacing, volume["spacing"])):
        sys.exit(f"vtk_peer.py: {volume['file']}: VTK reads spacing {spacing}, scene.json says "
                 f"{volume['spacing']}")
    placed = vtk.vtkImageChangeInformation()
    placed.SetInputConnection(reader.GetOutputPort())
    placed.SetOutputOrigin(*volume["origin"])
    placed.Update()
    return placed


def effective_opacity(material, mode):
    """Opacity per mm after the material's transparency t, as superz applies it: exact mode scales
    optical depth (1 - (1 - o)^t), paper mode scales each sample's alpha (t * o per mm here)."""
    o, t = material["opacity"], material["transparency"]
    return 1 - (1 - o) ** t if mode == "exact" else t * o


def volume_property(scene):
    """Per-label colour and opacity; labels between and around shown ones are transparent, so a
    nearest-interpolated label never borrows its neighbour's opacity."""
    shown = {m["label"]: m for m in scene["materials"]
             if m["shown"] and m["label"] is not None}
    if not shown:
        sys.exit("vtk_peer.py: the scene shows no label material; this peer renders labels only")
    colors = vtk.vtkColorTransferFunction()
    opacities = vtk.vtkPiecewiseFunction()
    clear = {0} | {n for label in shown for n in (label - 1, label + 1) if n not in shown}
    for label in sorted(clear):
        if label >= 0:
            opacities.AddPoint(label, 0.0)
            colors.AddRGBPoint(label, 0.0, 0.0, 0.0)
    for label, m in sorted(shown.items()):
        opacities.AddPoint(label, effective_opacity(m, scene["render"]["mode"]))
        colors.AddRGBPoint(label, *m["color"])
    prop = vtk.vtkVolumeProperty()
    prop.SetColor(colors)
    prop.SetScalarOpacity(opacities)
    prop.SetScalarOpacityUnitDistance(1.0)  # superz's opacity is per mm
    prop.SetInterpolationTypeToNearest()    # labels: a linear blend of 1 and 3 would be 2
    shading = next(iter(shown.values()))["shading"]  # one component: one set of coefficients
    prop.ShadeOn()
    prop.SetAmbient(shading["ambient"])
    prop.SetDiffuse(shading["diffuse"])
    prop.SetSpecular(shading["specular"])
    prop.SetSpecularPower(shading["shininess"])
    return prop


def place_camera(camera, spec):
    camera.SetPosition(*spec["from"])
    camera.SetFocalPoint(*spec["at"])
    camera.SetViewUp(*spec["up"])
    if spec["projection"] == "orthographic":
        camera.ParallelProjectionOn()
        camera.SetParallelScale(spec["view_height"] / 2)  # VTK: half the image's height
    else:
        camera.ParallelProjectionOff()
        camera.UseHorizontalViewAngleOn()  # superz's fov_deg is horizontal
        camera.SetViewAngle(spec["fov_deg"])
    camera.SetClippingRange(max(spec["near"], 1e-3 * spec["far"]), spec["far"])


def probe_actor(export_dir, scene):
    reader = vtk.vtkOBJReader()
    reader.SetFileName(os.path.join(export_dir, scene["probe_mesh"]["file"]))
    mapper = vtk.vtkPolyDataMapper()
    mapper.SetInputConnection(reader.GetOutputPort())
    actor = vtk.vtkActor()
    actor.SetMapper(mapper)
    probe = scene["probe"] or {}
    actor.GetProperty().SetColor(*probe.get("color", [0.2, 0.4, 0.9]))
    actor.GetProperty().SetOpacity(1.0)  # opaque: VTK's ray caster stops at its depth
    return actor


def sweep_positions(volume, moves):
    """The path `superz bench` gives the built-in probe: across the volume's centre along x,
    from 15% to 85% of its width."""
    lo, hi = volume["bounds"]["min"], volume["bounds"]["max"]
    centre = [(a + b) / 2 for a, b in zip(lo, hi)]
    return [(lo[0] + (hi[0] - lo[0]) * (0.15 + 0.7 * k / max(moves - 1, 1)), centre[1], centre[2])
            for k in range(moves)]


def timed_renders(window, count, before_each=lambda k: None):
    times = []
    for k in range(count):
        before_each(k)
        start = time.perf_counter()
        window.Render()
        times.append((time.perf_counter() - start) * 1e3)
    return times


def percentile(values, q):
    """Nearest rank, as superz's Summarize."""
    ordered = sorted(values)
    return ordered[max(0, math.ceil(q * len(ordered)) - 1)]


def srgb_table():
    """8-bit linear to 8-bit sRGB: VTK writes its frame buffer as it is, superz's PNGs encode
    linear colour as sRGB; the same curve on VTK's image makes the two comparable by eye."""
    def encode(x):
        return 12.92 * x if x <= 0.0031308 else 1.055 * x ** (1 / 2.4) - 0.055
    return bytes(round(255 * encode(i / 255)) for i in range(256))


def window_rgb(window):
    capture = vtk.vtkWindowToImageFilter()
    capture.SetInput(window)
    capture.SetInputBufferTypeToRGB()
    capture.ReadFrontBufferOff()
    capture.Update()
    image = vtk.vtkImageData()
    image.DeepCopy(capture.GetOutput())
    return image


def write_srgb_png(image, path):
    scalars = image.GetPointData().GetScalars()
    view = memoryview(scalars).cast("B")
    view[:] = bytes(view).translate(srgb_table())
    writer = vtk.vtkPNGWriter()
    writer.SetFileName(path)
    writer.SetInputData(image)
    writer.Write()


def rgb_bytes(path):
    reader = vtk.vtkPNGReader()
    reader.SetFileName(path)
    reader.Update()
    image = reader.GetOutput()
    components = image.GetNumberOfScalarComponents()
    data = bytes(memoryview(image.GetPointData().GetScalars()).cast("B"))
    if components == 3:
        return data
    return bytes(b for i, b in enumerate(data) if i % components < 3)


def agreement(vtk_png, superz_png, background):
    """Mean |difference| of the two sRGB images (0..1), and the fraction of pixels that one image
    covers (differs from the background by more than 8/255) and the other does not."""
    a, b = rgb_bytes(vtk_png), rgb_bytes(superz_png)
    if len(a) != len(b):
        return None
    bg = bytes(srgb_table()[round(255 * c)] for c in background)
    mean = sum(abs(x - y) for x, y in zip(a, b)) / (255 * len(a))
    disagree = 0
    for p in range(0, len(a), 3):
        covered_a = any(abs(a[p + c] - bg[c]) > 8 for c in range(3))
        covered_b = any(abs(b[p + c] - bg[c]) > 8 for c in range(3))
        disagree += covered_a != covered_b
    return mean, disagree / (len(a) // 3)


def run_vtk(args, export_dir, scene):
    spec = scene["camera"]
    vtk.vtkMultiThreader.SetGlobalMaximumNumberOfThreads(args.threads)
    labels = label_volume(export_dir, scene["volume"])  # held: a port does not hold its filter
    mapper = vtk.vtkFixedPointVolumeRayCastMapper()
    mapper.SetInputConnection(labels.GetOutputPort())
    mapper.SetNumberOfThreads(args.threads)
    mapper.SetBlendModeToComposite()
    # superz's sample distance, fixed: no interactive coarsening, one ray per pixel.
    mapper.AutoAdjustSampleDistancesOff()
    mapper.LockSampleDistanceToInputSpacingOff()
    mapper.SetSampleDistance(scene["render"]["step"])
    mapper.SetInteractiveSampleDistance(scene["render"]["step"])
    mapper.SetImageSampleDistance(1.0)
    volume = vtk.vtkVolume()
    volume.SetMapper(mapper)
    volume.SetProperty(volume_property(scene))

    renderer = vtk.vtkRenderer()
    renderer.SetBackground(*scene["render"]["background"])
    renderer.AddVolume(volume)
    light = vtk.vtkLight()
    light.SetLightTypeToSceneLight()
    light.PositionalOff()
    light.SetFocalPoint(0, 0, 0)
    light.SetPosition(*[-c for c in scene["light"]["direction"]])  # VTK: position -> focal point
    renderer.AddLight(light)
    place_camera(renderer.GetActiveCamera(), spec)
    window = vtk.vtkRenderWindow()
    window.SetOffScreenRendering(1)
    window.SetMultiSamples(0)
    window.SetSize(spec["width"], spec["height"])
    window.AddRenderer(renderer)

    # The first frame builds the mapper's gradient tables: not a frame, not timed.
    window.Render()
    full = timed_renders(window, args.full_repeats)
    image = window_rgb(window)

    probe = probe_actor(export_dir, scene)
    renderer.AddActor(probe)
    positions = sweep_positions(scene["volume"], args.probe_moves)
    window.Render()  # the probe's first draw uploads its triangles
    moves = timed_renders(window, args.probe_moves,
                          lambda k: probe.SetPosition(*positions[k]))
    return image, full, moves


def main():
    args = parse_args()
    os.makedirs(args.out, exist_ok=True)
    with tempfile.TemporaryDirectory(prefix="superz_peer_") as work:
        export_dir = os.path.join(work, "export")
        superz(args, "export", "--out", export_dir)
        with open(os.path.join(export_dir, "scene.json")) as f:
            scene = json.load(f)
        image, full, moves = run_vtk(args, export_dir, scene)
        vtk_png = os.path.join(args.out, "vtk.png")
        write_srgb_png(image, vtk_png)

        superz_png = os.path.join(args.out, "superz.png")
        stats_file = os.path.join(work, "stats.json")
        bench_file = os.path.join(work, "bench.json")
        superz(args, "render", "--out", superz_png, "--stats", stats_file)
        superz(args, "bench", "--frames", str(args.bench_frames), "--json", bench_file)
        with open(stats_file) as f:
            stats = json.load(f)
        with open(bench_file) as f:
            bench = json.load(f)

    spec = scene["camera"]
    shown = [m["name"] for m in scene["materials"] if m["shown"]]
    vtk_full = statistics.median(full)
    vtk_move = statistics.median(moves)
    build_ms = stats["timings"]["build_seconds"] * 1e3
    frame = bench["times_ms"]["frame_total"]
    result = {
        "scene": args.scene, "overrides": args.set, "width": spec["width"],
        "height": spec["height"], "step_mm": scene["render"]["step"], "materials": shown,
        "vtk_version": vtk.vtkVersion.GetVTKVersion(), "vtk_threads": args.threads,
        "cpu_count": os.cpu_count(),
        "vtk_full_frame_ms": {"median": vtk_full, "count": len(full)},
        "vtk_probe_move_frame_ms": {"median": vtk_move, "p99": percentile(moves, 0.99),
                                    "count": len(moves)},
        "superz_build_ms": build_ms,
        "superz_full_recast_ms": bench["times_ms"]["full_recast"],
        "superz_full_recast_threads": bench["full_recast_threads"],
        "superz_full_composite_ms": bench["times_ms"]["full_composite"],
        "superz_probe_frame_ms": {"median": frame["median"], "p99": frame["p99"],
                                  "count": frame["count"], "path": bench["probe_path"]},
        "ratios": {"superz_build_over_vtk_full_frame": build_ms / vtk_full,
                   "vtk_probe_move_over_superz_probe_frame": vtk_move / frame["median"]},
    }
    match = agreement(vtk_png, superz_png, scene["render"]["background"])
    if match:
        result["images"] = {"mean_abs_difference": match[0], "coverage_disagreement": match[1]}
    with open(os.path.join(args.out, "peer.json"), "w") as f:
        json.dump(result, f, indent=2)
    print_table(result, args.out)


def print_table(r, out):
    ratios = r["ratios"]
    rows = [
        ("VTK full frame (fixed-point ray cast, %d threads)" % r["vtk_threads"],
         r["vtk_full_frame_ms"]["median"], None),
        ("VTK probe-move frame", r["vtk_probe_move_frame_ms"]["median"],
         r["vtk_probe_move_frame_ms"]["p99"]),
        ("superz build of all lists (render --stats)", r["superz_build_ms"], None),
        ("superz full re-cast (bench, %d thread)" % r["superz_full_recast_threads"],
         r["superz_full_recast_ms"], None),
        ("superz full re-composite (bench, 1 thread)", r["superz_full_composite_ms"], None),
        ("superz probe frame (bench, %s path)" % r["superz_probe_frame_ms"]["path"],
         r["superz_probe_frame_ms"]["median"], r["superz_probe_frame_ms"]["p99"]),
    ]
    print(f"peer comparison: {r['scene']} {' '.join(r['overrides'])}".rstrip())
    print(f"  {r['width']}x{r['height']}, step {r['step_mm']} mm, {len(r['materials'])} materials "
          f"shown, VTK {r['vtk_version']}, {r['cpu_count']} CPUs")
    print(f"  {'time (ms, this machine, same run)':<52} {'median':>10} {'p99':>10}")
    for name, median, p99 in rows:
        p99_text = f"{p99:10.3f}" if p99 is not None else f"{'':>10}"
        print(f"  {name:<52} {median:10.3f} {p99_text}")
    print(f"  {'ratio':<52} {'value':>10} {'target':>10}")
    print(f"  {'superz build / VTK full frame':<52} "
          f"{ratios['superz_build_over_vtk_full_frame']:10.2f} {'<= 2':>10}")
    print(f"  {'VTK probe-move frame / superz probe frame':<52} "
          f"{ratios['vtk_probe_move_over_superz_probe_frame']:10.1f} {'>= 300':>10}"
          f"{'' if r['width'] * r['height'] >= 512 * 512 else '  (the target is at 512x512)'}")
    if "images" in r:
        print(f"  images: mean |VTK - superz| {r['images']['mean_abs_difference']:.4f}, "
              f"coverage disagreement {100 * r['images']['coverage_disagreement']:.2f}% of pixels")
    print(f"  wrote {os.path.join(out, 'vtk.png')}, superz.png and peer.json")


if __name__ == "__main__":
    main()
