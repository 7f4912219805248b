#!/usr/bin/env python3
"""Writes the seed corpora of tests/fuzz/corpus/<target>/: tiny valid files of every format, in
the shapes the test fixtures use. Run again after changing it; the output is checked in."""
import os
import struct
import zlib

HERE = os.path.dirname(os.path.abspath(__file__))
OUT = os.path.join(HERE, "corpus")


def put(target, name, data):
    d = os.path.join(OUT, target)
    os.makedirs(d, exist_ok=True)
    with open(os.path.join(d, name), "wb") as f:
        f.write(data if isinstance(data, bytes) else data.encode())


# ---- PLY: a tetrahedron (mm), ASCII, binary LE, binary BE with normals and colours, a quad
V = [(0, 0, 0), (40, 0, 0), (0, 40, 0), (0, 0, 40)]
F = [(0, 2, 1), (0, 1, 3), (0, 3, 2), (1, 2, 3)]


def ply_header(fmt, extra="", face="property list uchar int vertex_indices\n", nf=len(F)):
    return (f"ply\nformat {fmt} 1.0\ncomment seed\nelement vertex {len(V)}\n"
            "property float x\nproperty float y\nproperty float z\n" + extra +
            f"element face {nf}\n{face}end_header\n")


ascii_ply = ply_header("ascii") + "".join("%g %g %g\n" % v for v in V) + "".join("3 %d %d %d\n" % f for f in F)
put("ply", "ascii.ply", ascii_ply)
le = ply_header("binary_little_endian").encode()
le += b"".join(struct.pack("<3f", *v) for v in V) + b"".join(struct.pack("<B3i", 3, *f) for f in F)
put("ply", "binary_le.ply", le)
extra = "property float nx\nproperty float ny\nproperty float nz\nproperty uchar red\nproperty uchar green\nproperty uchar blue\n"
be = ply_header("binary_big_endian", extra, "property list uchar uint vertex_index\n").encode()
be += b"".join(struct.pack(">3f3f3B", *v, 0, 0, 1, 200, 100, 50) for v in V)
be += b"".join(struct.pack(">B3I", 3, *f) for f in F)
put("ply", "binary_be_normals_colors.ply", be)
quad = ply_header("ascii", "property uchar alpha\n".replace("alpha", "alpha"), nf=1).replace(
    "property uchar alpha\n", "property double confidence\n")
quad += "".join("%g %g %g 0.5\n" % v for v in V) + "4 0 1 2 3\n"
put("ply", "ascii_quad_extra_property.ply", quad)

# ---- BOP JSON (the fixtures of tests/io/test_bop.cpp, shortened)
put("bop_scene_gt", "scene_gt.json",
    '{"0": [{"cam_R_m2c": [1, 0, 0, 0, 1, 0, 0, 0, 1], "cam_t_m2c": [0, 0, 700], "obj_id": 1}]}')
put("bop_scene_gt", "scene_gt_two.json",
    '{"0": [{"cam_R_m2c": [0, -1, 0, 1, 0, 0, 0, 0, 1], "cam_t_m2c": [-20.5, 15, 800.25], "obj_id": 1}, '
    '{"cam_R_m2c": [1, 0, 0, 0, 1, 0, 0, 0, 1], "cam_t_m2c": [0, 0, 700], "obj_id": 2}],\n'
    '"7": [{"cam_R_m2c": [1, 0, 0, 0, 1, 0, 0, 0, 1], "cam_t_m2c": [0, 0, 700], "obj_id": 1}]}')
put("bop_scene_camera", "scene_camera.json",
    '{"0": {"cam_K": [52.5, 0, 3.5, 0, 51, 2.5, 0, 0, 1], "depth_scale": 0.1, "width": 8, "height": 6}}')
put("bop_scene_camera", "scene_camera_nosize.json",
    '{"0": {"cam_K": [52.5, 0.0, 3.5, 0.0, 51.0, 2.5, 0.0, 0.0, 1.0], "depth_scale": 1.0}}')
put("bop_scene_gt_info", "scene_gt_info.json",
    '{"0": [{"bbox_obj": [1, 1, 4, 4], "bbox_visib": [1, 1, 4, 4], "px_count_all": 16, '
    '"px_count_visib": 13, "visib_fract": 0.8125}]}')
put("bop_scene_gt_info", "scene_gt_info_unknown.json", '{"0": [{"visib_fract": -1}]}')
put("bop_models_info", "models_info.json",
    '{"1": {"diameter": 69.3, "min_x": 0, "min_y": 0, "min_z": 0, "size_x": 40, "size_y": 40, "size_z": 40}}')
put("bop_models_info", "models_info_symmetries_keypoints.json",
    '{"1": {"diameter": 69.3, "min_x": 0, "min_y": 0, "min_z": 0, "size_x": 40, "size_y": 40, "size_z": 40,\n'
    '"symmetries_discrete": [[-1, 0, 0, 40, 0, -1, 0, 40, 0, 0, 1, 0, 0, 0, 0, 1]],\n'
    '"symmetries_continuous": [{"axis": [0, 0, 1], "offset": [0, 0, 0]}],\n'
    '"keypoints": [[0,0,0],[40,0,0],[0,40,0],[0,0,40],[10,10,10],[20,0,0],[0,20,0],[0,0,20],[5,5,5]]}}')

# ---- BOP results CSV
put("bop_results", "results.csv",
    "scene_id,im_id,obj_id,score,R,t,time\n"
    "0,2,1,0.9,1 0 0 0 1 0 0 0 1,10 -20.5 700,0.113\n"
    "3,7,2,1,0 -1 0 1 0 0 0 0 1,0 0 812.25,-1\n")

# ---- Linemod_preprocessed YAML
put("linemod_gt", "gt.yml",
    "0:\n- cam_R_m2c: [1, 0, 0, 0, 1, 0, 0, 0, 1]\n  cam_t_m2c: [0, 0, 700]\n  obj_bb: [1, 1, 4, 4]\n  obj_id: 1\n")
put("linemod_gt", "gt_two_objects.yml",
    "0:\n- cam_R_m2c: [0.0, -1.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 1.0]\n  cam_t_m2c: [-20.5, 15.0, 800.25]\n"
    "  obj_bb: [1, 1, 4, 4]\n  obj_id: 2\n- cam_R_m2c: [1, 0, 0, 0, 1, 0, 0, 0, 1]\n  cam_t_m2c: [0, 0, 700]\n"
    "  obj_bb: [1, 1, 4, 4]\n  obj_id: 1\n")
put("linemod_info", "info.yml",
    "0:\n  cam_K: [572.4114, 0.0, 325.2611, 0.0, 573.57043, 242.04899, 0.0, 0.0, 1.0]\n  depth_scale: 1.0\n")
put("linemod_info", "info_flow.yml", "0: {cam_K: [52.5, 0, 3.5, 0, 51, 2.5, 0, 0, 1], depth_scale: 0.1}\n")


# ---- images: PNG (8-bit RGB, RGBA, grey, 16-bit grey), PGM 16-bit, PPM, BMP
def png(w, h, depth, colour_type, row_bytes):
    def chunk(kind, data):
        return struct.pack(">I", len(data)) + kind + data + struct.pack(">I", zlib.crc32(kind + data) & 0xFFFFFFFF)
    raw = b"".join(b"\x00" + row_bytes(y) for y in range(h))
    return (b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", w, h, depth, colour_type, 0, 0, 0)) +
            chunk(b"IDAT", zlib.compress(raw)) + chunk(b"IEND", b""))


W, H = 8, 6
put("image", "rgb8.png", png(W, H, 8, 2, lambda y: bytes((x * 30 + y) % 256 for x in range(W) for _ in range(3))))
put("image", "rgba8.png", png(W, H, 8, 6, lambda y: bytes((x * 30 + y * 7) % 256 for x in range(W) for _ in range(4))))
put("image", "mask8.png", png(W, H, 8, 0, lambda y: bytes(255 if 2 <= x < 6 else 0 for x in range(W))))
put("image", "depth16.png", png(W, H, 16, 0, lambda y: b"".join(struct.pack(">H", 7000 + 10 * x + y) for x in range(W))))
put("image", "depth16.pgm", b"P5\n8 6\n65535\n" + b"".join(struct.pack(">H", 7000 + i) for i in range(W * H)))
put("image", "rgb.ppm", b"P6\n8 6\n255\n" + bytes(i % 256 for i in range(W * H * 3)))
row = bytes(i % 256 for i in range(W * 3))
bmp_pixels = row * H
put("image", "rgb.bmp", b"BM" + struct.pack("<IHHI", 54 + len(bmp_pixels), 0, 0, 54) +
    struct.pack("<IiiHHIIiiII", 40, W, H, 1, 24, 0, len(bmp_pixels), 2835, 2835, 0, 0) + bmp_pixels)


# ---- container: "PCLGAML\n" | u32 version | u32 kind | u64 json size | json | u64 blob size | blob | u32 crc32
def container(kind, js, blob=b""):
    body = b"PCLGAML\n" + struct.pack("<II", 1, kind) + struct.pack("<Q", len(js)) + js.encode()
    body += struct.pack("<Q", len(blob)) + blob
    return body + struct.pack("<I", zlib.crc32(body) & 0xFFFFFFFF)


L = 2
emb = ('{"object_id": 7, "diameter": 0.12, "model_id": "seed", "latent_dim": %d, "z_kp": [%s], "z_seg": [0.5, -0.5], '
       '"keypoints_m": [%s], "appearance_points_m": [0, 0, 0, 0.01, 0, 0], "appearance_chroma": [0.3, 0.3, 0.4, 0.2, 0.5, 0.3], '
       '"model_points_m": [0, 0, 0, 0.04, 0, 0, 0, 0.04, 0]}') % (
    L, ", ".join("%g" % (0.1 * i) for i in range(9 * L)), ", ".join("%g" % (0.01 * i) for i in range(27)))
put("container", "embedding.emb", container(3, emb))
put("container", "embedding_minimal.emb", container(3, emb.split(', "appearance_points_m"')[0] + "}"))
put("container", "model.model", container(1, '{"name": "seed", "backbone": {"type": "precomputed", "feature_dim": 8}, '
                                             '"meta": {"latent_dim": 2, "decoder": "mlp"}, "loss": {"focal_gamma": 2.0}}',
                                          b"\x00" * 16))
put("container", "checkpoint.ckpt", container(2, '{"iteration": 3, "rng": "1", "model": "{}", "weights_size": 4}', b"abcdefgh"))

# ---- OFF: a cube of quads with comments, CNOFF vertex normals and colours, glued counts and face colours
put("off", "cube_quads.off", "OFF\n# a unit cube of quads\n8 6 12\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n0 0 1\n1 0 1\n1 1 1\n0 1 1\n"
    "4 0 3 2 1\n4 4 5 6 7\n4 0 1 5 4\n4 2 3 7 6\n4 1 2 6 5\n4 0 4 7 3\n")
put("off", "cnoff_colors.off", "CNOFF\n3 1 0\n0 0 0 0 0 1 255 0 0 255\n1 0 0 0 0 1 0 255 0 255\n0 1 0 0 0 1 0 0 255 255\n3 0 1 2\n")
put("off", "glued_face_colors.off", "OFF4 2 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n3 0 1 2 1.0 0.0 0.0\n3 0 2 3 0 0 255 255\n")

# ---- user meshes: first byte picks the extension (fuzz_user_mesh.cpp: obj ply stl off dae 3ds glb gltf ac)
put("user_mesh", "tetra.obj", b"\x00" + ("".join("v %g %g %g\n" % v for v in V) +
                                       "".join("f %d %d %d\n" % (a + 1, b + 1, c + 1) for a, b, c in F)).encode())
put("user_mesh", "tetra.ply", b"\x01" + le)
stl = "solid t\n" + "".join("facet normal 0 0 0\nouter loop\n" + "".join("vertex %g %g %g\n" % V[i] for i in f) +
                            "endloop\nendfacet\n" for f in F) + "endsolid t\n"
put("user_mesh", "tetra.stl", b"\x02" + stl.encode())
put("user_mesh", "tetra_binary.stl", b"\x02" + b"\x00" * 80 + struct.pack("<I", len(F)) +
    b"".join(struct.pack("<12fH", 0, 0, 0, *V[f[0]], *V[f[1]], *V[f[2]], 0) for f in F))
put("user_mesh", "tetra.off", b"\x03" + ("OFF\n4 4 0\n" + "".join("%g %g %g\n" % v for v in V) +
                                       "".join("3 %d %d %d\n" % f for f in F)).encode())
put("user_mesh", "tetra.ac", b"\x08" + ("AC3Db\nMATERIAL \"m\" rgb 0.8 0.2 0.2 amb 0.2 0.2 0.2 emis 0 0 0 spec 0 0 0 shi 10 trans 0\n"
                                      "OBJECT world\nkids 1\nOBJECT poly\nname \"t\"\nnumvert 4\n" +
                                      "".join("%g %g %g\n" % v for v in V) + "numsurf 4\n" +
                                      "".join("SURF 0x10\nmat 0\nrefs 3\n%d 0 0\n%d 0 0\n%d 0 0\n" % f for f in F) +
                                      "kids 0\n").encode())
