"""Writes the hand-made seeds of fuzz/corpus/ (python3 fuzz/make_seeds.py). The others were written
by superz itself: deep_exr/ by `superz render --deep` and nifti*/superz_export.nii by
`superz export` (a 6x6 image of the solids phantom at 8^3)."""
import os, struct, gzip, json
here = os.path.dirname(os.path.abspath(__file__))
root = os.path.join(here, 'corpus')
repo = os.path.dirname(here)
def put(target, name, data):
    d = os.path.join(root, target); os.makedirs(d, exist_ok=True)
    if isinstance(data, str): data = data.encode()
    open(os.path.join(d, name), 'wb').write(data)
MARK = b"\n--superz-fuzz-next-file--\n"

# INR: header blocks of 256 bytes.
def inr(fields, payload):
    text = "#INRIMAGE-4#{\n" + "".join(f"{k}={v}\n" for k, v in fields)
    text = text.ljust(252, "\n") + "##}\n"
    return text.encode() + payload
u8 = bytes([0, 1, 2, 1] * 8)
base = [("XDIM", 4), ("YDIM", 4), ("ZDIM", 2), ("VDIM", 1)]
put('inr', 'uint8.inr', inr(base + [("TYPE", "unsigned fixed"), ("PIXSIZE", "8 bits"), ("CPU", "decm"), ("VX", 1), ("VY", 1), ("VZ", 2), ("TX", 5), ("TY", -3), ("TZ", 0.5)], u8))
put('inr', 'int16_sun.inr', inr(base + [("TYPE", "signed fixed"), ("PIXSIZE", "16 bits"), ("CPU", "sun")], struct.pack('>32h', *([0, 1, 2, 3] * 8))))
put('inr', 'float.inr', inr(base + [("TYPE", "float"), ("PIXSIZE", "32 bits"), ("CPU", "pc")], struct.pack('<32f', *([0.0, 0.5, 1.0, 2.5] * 8))))
put('inr', 'truncated.inr', inr(base + [("TYPE", "unsigned fixed"), ("PIXSIZE", "8 bits")], u8[:10]))
for f in os.listdir(os.path.join(root, 'inr')):
    put('inr_gz', f, open(os.path.join(root, 'inr', f), 'rb').read())

# NIfTI-1 and NIfTI-2, single file (.nii), by hand.
def nifti1(dim, datatype, bitpix, payload, pixdim=(1, 1, 1, 1), sform=True):
    h = bytearray(348)
    struct.pack_into('<i', h, 0, 348)
    d = [len(dim)] + list(dim) + [1] * (7 - len(dim))
    struct.pack_into('<8h', h, 40, *d)
    struct.pack_into('<hh', h, 70, datatype, bitpix)
    struct.pack_into('<8f', h, 76, 1.0, *pixdim[:3], 1, 0, 0, 0)
    struct.pack_into('<f', h, 108, 352.0)  # vox_offset
    struct.pack_into('<ff', h, 112, 1.0, 0.0)  # scl_slope, scl_inter
    struct.pack_into('<hh', h, 252, 1, 1 if sform else 0)  # qform_code, sform_code
    struct.pack_into('<3f', h, 256, 0, 0, 0)  # quatern_b..d
    struct.pack_into('<3f', h, 268, 1.0, 2.0, 3.0)  # qoffset
    if sform:
        struct.pack_into('<4f', h, 280, pixdim[0], 0, 0, 1.0)
        struct.pack_into('<4f', h, 296, 0, pixdim[1], 0, 2.0)
        struct.pack_into('<4f', h, 312, 0, 0, pixdim[2], 3.0)
    h[344:348] = b'n+1\0'
    return bytes(h) + b'\0' * 4 + payload
def nifti2(dim, datatype, bitpix, payload, pixdim=(1, 1, 1, 1)):
    h = bytearray(540)
    struct.pack_into('<i', h, 0, 540)
    h[4:12] = b'n+2\0\r\n\x1a\n'
    struct.pack_into('<hh', h, 12, datatype, bitpix)
    d = [len(dim)] + list(dim) + [1] * (7 - len(dim))
    struct.pack_into('<8q', h, 16, *d)
    struct.pack_into('<8d', h, 104, 1.0, *pixdim[:3], 1, 0, 0, 0)
    struct.pack_into('<q', h, 168, 544)  # vox_offset
    struct.pack_into('<dd', h, 176, 1.0, 0.0)  # scl_slope, scl_inter
    struct.pack_into('<ii', h, 344, 1, 0)  # qform_code, sform_code
    struct.pack_into('<6d', h, 352, 0, 0, 0, 1.0, 2.0, 3.0)  # quatern b c d, qoffset x y z
    return bytes(h) + b'\0' * 4 + payload
put('nifti', 'uint8.nii', nifti1((4, 4, 2), 2, 8, u8, (1, 1, 2)))
put('nifti', 'int16.nii', nifti1((4, 4, 2), 4, 16, struct.pack('<32h', *([0, 1, 2, 3] * 8)), sform=False))
put('nifti', 'float.nii', nifti1((4, 4, 2), 16, 32, struct.pack('<32f', *([0.0, 0.5, 1.0, 2.5] * 8))))
put('nifti', 'uint16_4d.nii', nifti1((4, 4, 2, 1), 512, 16, struct.pack('<32H', *([0, 1, 2, 3] * 8))))
put('nifti', 'nifti2_uint8.nii', nifti2((4, 4, 2), 2, 8, u8))
put('nifti', 'nifti2_float.nii', nifti2((4, 4, 2), 16, 32, struct.pack('<32f', *([0.0, 0.5, 1.0, 2.5] * 8))))
for f in os.listdir(os.path.join(root, 'nifti')):
    put('nifti_gz', f, open(os.path.join(root, 'nifti', f), 'rb').read())

# NRRD, attached.
def nrrd(fields, payload):
    return ("NRRD0004\n" + "".join(f"{k}: {v}\n" for k, v in fields) + "\n").encode() + payload
put('nrrd', 'uint8_raw.nrrd', nrrd([("type", "uint8"), ("dimension", 3), ("sizes", "4 4 2"), ("spacings", "1 1 2"), ("encoding", "raw")], u8))
put('nrrd', 'int16_space.nrrd', nrrd([("type", "short"), ("dimension", 3), ("space", "left-posterior-superior"), ("sizes", "4 4 2"), ("space directions", "(1,0,0) (0,1,0) (0,0,2)"), ("space origin", "(5,-3,0.5)"), ("endian", "big"), ("encoding", "raw")], struct.pack('>32h', *([0, 1, 2, 3] * 8))))
put('nrrd', 'float_gzip.nrrd', nrrd([("type", "float"), ("dimension", 3), ("sizes", "4 4 2"), ("endian", "little"), ("encoding", "gzip")], gzip.compress(struct.pack('<32f', *([0.0, 0.5, 1.0, 2.5] * 8)))))
put('nrrd', 'uint8_ascii.nrrd', nrrd([("type", "uchar"), ("dimension", 3), ("sizes", "2 2 2"), ("encoding", "ascii")], b"0 1 2 1 0 1 2 1\n"))
# .seg.nrrd: a list axis of layers, and a plain labelmap.
seg_fields = [("type", "uint8"), ("dimension", 4), ("space", "right-anterior-superior"), ("sizes", "2 4 4 2"),
              ("space directions", "none (1,0,0) (0,1,0) (0,0,1)"), ("kinds", "list domain domain domain"),
              ("encoding", "raw"), ("space origin", "(0,0,0)")]
seg_keys = "Segment0_ID:=bone\nSegment0_Layer:=0\nSegment0_LabelValue:=1\nSegment0_Name:=bone\nSegment1_ID:=skin\nSegment1_Layer:=1\nSegment1_LabelValue:=1\nSegment1_Name:=skin\n"
hdr = "NRRD0005\n" + "".join(f"{k}: {v}\n" for k, v in seg_fields) + seg_keys + "\n"
put('seg_nrrd', 'two_layers.seg.nrrd', hdr.encode() + bytes([1, 0, 0, 1] * 16))
seg3 = [("type", "uint8"), ("dimension", 3), ("space", "right-anterior-superior"), ("sizes", "4 4 2"), ("space directions", "(1,0,0) (0,1,0) (0,0,1)"), ("kinds", "domain domain domain"), ("encoding", "raw")]
hdr = "NRRD0005\n" + "".join(f"{k}: {v}\n" for k, v in seg3) + "Segment0_ID:=a\nSegment0_Layer:=0\nSegment0_LabelValue:=1\nSegment1_ID:=b\nSegment1_Layer:=0\nSegment1_LabelValue:=2\n\n"
put('seg_nrrd', 'one_layer.seg.nrrd', hdr.encode() + u8)
# NRRD, detached: header, marker, data.
det = lambda fields: ("NRRD0004\n" + "".join(f"{k}: {v}\n" for k, v in fields)).encode()
put('nrrd_detached', 'raw.nhdr', det([("type", "uint8"), ("dimension", 3), ("sizes", "4 4 2"), ("spacings", "1 1 2"), ("encoding", "raw"), ("data file", "data.raw")]) + MARK + u8)
put('nrrd_detached', 'gzip.nhdr', det([("type", "float"), ("dimension", 3), ("sizes", "4 4 2"), ("endian", "little"), ("encoding", "gzip"), ("data file", "data.raw.gz")]) + MARK + gzip.compress(struct.pack('<32f', *([0.0, 0.5, 1.0, 2.5] * 8))))
put('nrrd_detached', 'short_data.nhdr', det([("type", "uint16"), ("dimension", 3), ("sizes", "4 4 2"), ("encoding", "raw"), ("data file", "./data.raw")]) + MARK + u8)
put('nrrd_detached', 'outside.nhdr', det([("type", "uint8"), ("dimension", 3), ("sizes", "4 4 2"), ("encoding", "raw"), ("data file", "../data.raw")]) + MARK + u8)
# Raw + sidecar.
put('raw', 'uint8.raw', json.dumps({"dims": [4, 4, 2], "spacing": [1, 1, 2], "origin": [5, -3, 0.5], "type": "uint8"}).encode() + MARK + u8)
put('raw', 'int16_big.raw', json.dumps({"dims": [4, 4, 2], "type": "int16", "endian": "big"}).encode() + MARK + struct.pack('>32h', *([0, 1, 2, 3] * 8)))
put('raw', 'float.raw', json.dumps({"dims": [4, 4, 2], "type": "float32", "endian": "little"}).encode() + MARK + struct.pack('<32f', *([0.0, 0.5, 1.0, 2.5] * 8)))
put('raw', 'uint16_short.raw', json.dumps({"dims": [4, 4, 2], "type": "uint16"}).encode() + MARK + u8)

# Meshes: a tetrahedron (closed, manifold) in each format.
V = [(0, 0, 0), (1, 0, 0), (0, 1, 0), (0, 0, 1)]
F = [(0, 2, 1), (0, 1, 3), (0, 3, 2), (1, 2, 3)]
put('obj_mesh', 'tetra.obj', "# tetrahedron\n" + "".join(f"v {x} {y} {z}\n" for x, y, z in V) + "".join(f"f {a+1} {b+1} {c+1}\n" for a, b, c in F))
put('obj_mesh', 'tetra_normals.obj', "mtllib none.mtl\no tetra\n" + "".join(f"v {x} {y} {z}\n" for x, y, z in V) + "vn 0 0 1\nvt 0 0\nusemtl a\ns off\n" + "".join(f"f {a+1}/1/1 {b+1}/1/1 {c+1}/1/1\n" for a, b, c in F))
put('off_mesh', 'tetra.off', "OFF\n4 4 6\n" + "".join(f"{x} {y} {z}\n" for x, y, z in V) + "".join(f"3 {a} {b} {c}\n" for a, b, c in F))
put('off_mesh', 'quad_faces.off', "OFF\n# a square pyramid\n5 5 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n0.5 0.5 1\n4 0 3 2 1\n3 0 1 4\n3 1 2 4\n3 2 3 4\n3 3 0 4\n")
def stl_ascii():
    s = "solid tetra\n"
    for f in F:
        s += " facet normal 0 0 0\n  outer loop\n" + "".join(f"   vertex {V[i][0]} {V[i][1]} {V[i][2]}\n" for i in f) + "  endloop\n endfacet\n"
    return s + "endsolid tetra\n"
def stl_binary():
    b = b"binary tetra".ljust(80, b" ") + struct.pack('<I', len(F))
    for f in F:
        b += struct.pack('<3f', 0, 0, 0) + b"".join(struct.pack('<3f', *V[i]) for i in f) + b"\0\0"
    return b
put('stl_mesh', 'tetra_ascii.stl', stl_ascii())
put('stl_mesh', 'tetra_binary.stl', stl_binary())
ply_head = lambda fmt: f"ply\nformat {fmt} 1.0\ncomment tetrahedron\nelement vertex 4\nproperty float x\nproperty float y\nproperty float z\nelement face 4\nproperty list uchar int vertex_indices\nend_header\n"
put('ply_mesh', 'tetra_ascii.ply', ply_head("ascii") + "".join(f"{x} {y} {z}\n" for x, y, z in V) + "".join(f"3 {a} {b} {c}\n" for a, b, c in F))
put('ply_mesh', 'tetra_binary_le.ply', ply_head("binary_little_endian").encode() + b"".join(struct.pack('<3f', *v) for v in V) + b"".join(struct.pack('<B3i', 3, *f) for f in F))
put('ply_mesh', 'tetra_binary_be.ply', ply_head("binary_big_endian").encode() + b"".join(struct.pack('>3f', *v) for v in V) + b"".join(struct.pack('>B3i', 3, *f) for f in F))

# Trajectories.
csv = "t,x,y,z,qw,qx,qy,qz\n0,0,0,0,1,0,0,0\n0.001,0.1,0,0,1,0,0,0\n0.002,0.2,0.1,0,0.70710678,0.70710678,0,0\n"
put('trajectory_csv', 'plain.csv', csv)
put('trajectory_csv', 'buttons_force.csv', "t,x,y,z,qw,qx,qy,qz,buttons,fx,fy,fz\n0,1,2,3,1,0,0,0,0,0,0,0\n0.5,1,2,3.5,1,0,0,0,1,0.1,-0.2,0.3\n\n1.0,1,2,4,0.999,0.01,0,0,3,0,0,1e-3\n")
put('trajectory_csv', 'reordered.csv', "qw,qx,qy,qz,t,z,y,x\n1,0,0,0,0,0,0,0\n1,0,0,0,1e-3,1,2,3\n")
put('device_log', 'basic.log', "TIME POSITION ORIENTATION\n0 0 0 0 1 0 0 0\n0.001 0.001 0 0 0 0 1 0.5\n0.002 0.002 0.0005 0 0 0 1 0.6\n")
put('device_log', 'all_columns.log', "TIME RAW_POSITION POSITION ORIENTATION RAW_ORIENTATION BUTTONS FORCE RAW_FORCE VELOCITY RAW_VELOCITY TORQUE RAW_TORQUE ANGULAR_VELOCITY\n" +
    "".join(f"{t*0.001} 0 0 0 0.01 0 {t*1e-4} 1 0 0 0 0 0 1 0 {t%2} 0 0 0.5 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0\n" for t in range(4)))
# Waypoints: from the repository's own scripts (small ones) and a hand-made one.
src = os.path.join(repo, 'scenes', 'trajectories')
for f in ['retract.waypoints', 'slide_bone.waypoints', 'oblique_slide.waypoints']:
    put('waypoints', f, open(os.path.join(src, f), 'rb').read())
put('waypoints', 'every_statement.waypoints', "# all statements\npreset falcon\nrate 500\nseed 7\ntremor 0\ncentre 1 2 3\n0 0 0 0\n0.5 1 0 0 0.70710678 0 0.70710678 0\n1.0 1 1 0\n")
# Scenes: the repository's small scene files (also parsed with the --set target's overrides).
for f in ['solids.toml', 'spheres.toml', 'default.toml', 'skin_surface.toml']:
    put('scene', f, open(os.path.join(os.path.join(repo, 'scenes'), f), 'rb').read())
put('scene_set', 'render.txt', "render.delta=0.3\nrender.criterion=\"optical\"\nrender.mode=\"paper\"\n")
put('scene_set', 'materials.txt', "material.sphere.transparency=0.5\nmaterial.cone.color=[0.1, 0.2, 0.3]\nmaterial.sphere.haptics.stiffness=2.0\n")
put('scene_set', 'tables.txt', "camera.projection=\"perspective\"\ncamera.fov_deg=30\nprobe.opacity=0.5\nsim.duration=2.5\ndevice.kind=\"null\"\nvolume.size=[16, 16, 16]\n")
# Bench baselines: the repository's.
for f in ['default.json', 'knee_large.json']:
    put('bench_baseline', f, open(os.path.join(os.path.join(repo, 'bench', 'baselines'), f), 'rb').read())
put('bench_baseline', 'minimal.json', '{"scene": "x.toml", "machine": "m", "counters": {"frames": 2}, "ratios": {"full_recast_over_frame": 1.5}, "times_ms": {}}')
