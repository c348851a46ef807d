#!/usr/bin/env python3
"""Writes the broken-file corpus of tests/scene_broken_test.cpp into this folder.

Every file is authored here (no third-party data): a one-triangle glTF, OBJ and PLY, each damaged in
one way. Run it again after changing a case; the files are committed so the tests need no Python.
"""
import base64
import copy
import json
import os
import struct

HERE = os.path.dirname(os.path.abspath(__file__))


def write(name, data):
    mode = "wb" if isinstance(data, bytes) else "w"
    with open(os.path.join(HERE, name), mode) as f:
        f.write(data)


# ---- glTF: a triangle, positions (36 bytes) then uint16 indices (6 bytes + 2 padding) --------------
POSITIONS = struct.pack("<9f", 0, 0, 0, 1, 0, 0, 0, 1, 0)
INDICES = struct.pack("<3H", 0, 1, 2) + b"\0\0"
BIN = POSITIONS + INDICES
URI = "data:application/octet-stream;base64," + base64.b64encode(BIN).decode()
PNG_1x1 = base64.b64decode(
    "iVBORw0KGgoAAAANSUhEUgAAAAEAAAABCAYAAAAfFcSJAAAADUlEQVR42mP8z8DwHwAFBQIAX8jx0gAAAABJRU5ErkJggg==")

BASE = {
    "asset": {"version": "2.0"},
    "scene": 0,
    "scenes": [{"nodes": [0]}],
    "nodes": [{"mesh": 0}],
    "meshes": [{"primitives": [{"attributes": {"POSITION": 0}, "indices": 1}]}],
    "buffers": [{"byteLength": len(BIN), "uri": URI}],
    "bufferViews": [
        {"buffer": 0, "byteOffset": 0, "byteLength": 36},
        {"buffer": 0, "byteOffset": 36, "byteLength": 6},
    ],
    "accessors": [
        {"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3",
         "min": [0, 0, 0], "max": [1, 1, 0]},
        {"bufferView": 1, "componentType": 5123, "count": 3, "type": "SCALAR"},
    ],
}


def gltf(name, edit):
    doc = copy.deepcopy(BASE)
    edit(doc)
    write(name, json.dumps(doc, indent=1))


def glb(doc, bin_data):
    body = json.dumps(doc).encode()
    body += b" " * (-len(body) % 4)
    bin_data += b"\0" * (-len(bin_data) % 4)
    chunks = struct.pack("<II", len(body), 0x4E4F534A) + body + struct.pack("<II", len(bin_data), 0x004E4942) + bin_data
    return struct.pack("<III", 0x46546C67, 2, 12 + len(chunks)) + chunks


GLB_DOC = copy.deepcopy(BASE)
GLB_DOC["buffers"] = [{"byteLength": len(BIN)}]
GOOD_GLB = glb(GLB_DOC, BIN)


def main():
    # GLB container
    write("glb_truncated.glb", GOOD_GLB[: len(GOOD_GLB) - 20])
    write("glb_bad_version.glb", GOOD_GLB[:4] + struct.pack("<I", 1) + GOOD_GLB[8:])
    bad_chunk = bytearray(GOOD_GLB)
    json_len = struct.unpack_from("<I", GOOD_GLB, 12)[0]
    struct.pack_into("<I", bad_chunk, 20 + json_len, 4096)  # BIN chunk length past the end
    write("glb_chunk_past_end.glb", bytes(bad_chunk))
    write("glb_header_only.glb", GOOD_GLB[:16])

    # JSON
    write("gltf_bad_json.gltf", json.dumps(BASE)[:-40] + "\n")
    write("gltf_not_object.gltf", "[1, 2, 3]\n")

    # accessors, buffer views, buffers
    gltf("gltf_accessor_count.gltf", lambda d: d["accessors"][0].update(count=1000))
    gltf("gltf_huge_count.gltf", lambda d: d["accessors"][0].update(count=4000000000))
    gltf("gltf_bufferview_past_buffer.gltf", lambda d: d["bufferViews"][1].update(byteOffset=40))
    gltf("gltf_bad_component_type.gltf", lambda d: d["accessors"][0].update(componentType=5130))
    gltf("gltf_bad_stride.gltf", lambda d: d["bufferViews"][0].update(byteStride=3))
    gltf("gltf_accessor_type_mismatch.gltf", lambda d: d["accessors"][0].update(type="VEC2"))

    def bad_indices(d):
        d["buffers"][0]["uri"] = "data:application/octet-stream;base64," + base64.b64encode(
            POSITIONS + struct.pack("<3H", 0, 1, 7) + b"\0\0").decode()
    gltf("gltf_index_out_of_range.gltf", bad_indices)

    def sparse(d):
        # Sparse substitution whose index (5) is past the accessor's 3 elements.
        extra = struct.pack("<H", 5) + b"\0\0" + struct.pack("<3f", 9, 9, 9)
        data = BIN + extra
        d["buffers"][0] = {"byteLength": len(data),
                           "uri": "data:application/octet-stream;base64," + base64.b64encode(data).decode()}
        d["bufferViews"] += [{"buffer": 0, "byteOffset": 44, "byteLength": 2},
                             {"buffer": 0, "byteOffset": 48, "byteLength": 12}]
        d["accessors"][0]["sparse"] = {"count": 1,
                                       "indices": {"bufferView": 2, "componentType": 5123},
                                       "values": {"bufferView": 3}}
    gltf("gltf_sparse_index_out_of_range.gltf", sparse)

    def attr_mismatch(d):
        d["accessors"].append({"bufferView": 0, "componentType": 5126, "count": 2, "type": "VEC3"})
        d["meshes"][0]["primitives"][0]["attributes"]["NORMAL"] = 2
    gltf("gltf_attribute_count_mismatch.gltf", attr_mismatch)

    gltf("gltf_missing_bin.gltf", lambda d: d["buffers"][0].update(uri="gltf_missing_bin.bin"))
    gltf("gltf_bad_data_uri.gltf",
         lambda d: d["buffers"][0].update(uri="data:application/octet-stream;base64,@@@@not base64@@@@"))

    def image(d, img):
        d["images"] = [img]
        d["textures"] = [{"source": 0}]
        d["materials"] = [{"pbrMetallicRoughness": {"baseColorTexture": {"index": 0}}}]
        d["meshes"][0]["primitives"][0]["material"] = 0
    gltf("gltf_missing_image.gltf", lambda d: image(d, {"uri": "gltf_missing_image.png"}))
    gltf("gltf_bad_image_data.gltf", lambda d: image(
        d, {"uri": "data:image/png;base64," + base64.b64encode(b"this is not a PNG file").decode()}))
    gltf("gltf_image_bufferview_past_buffer.gltf", lambda d: (
        d["bufferViews"].append({"buffer": 0, "byteOffset": 40, "byteLength": 4096}),
        image(d, {"bufferView": 2, "mimeType": "image/png"})))
    gltf("gltf_truncated_png.gltf", lambda d: image(
        d, {"uri": "data:image/png;base64," + base64.b64encode(PNG_1x1[:30]).decode()}))

    # meshes, materials, nodes, cameras, lights, extensions
    gltf("gltf_bad_mode.gltf", lambda d: d["meshes"][0]["primitives"][0].update(mode=9))
    gltf("gltf_bad_material_index.gltf", lambda d: d["meshes"][0]["primitives"][0].update(material=3))
    gltf("gltf_bad_mesh_index.gltf", lambda d: d["nodes"][0].update(mesh=5))
    gltf("gltf_bad_alpha_mode.gltf", lambda d: (
        d.update(materials=[{"alphaMode": "SEMI"}]), d["meshes"][0]["primitives"][0].update(material=0)))
    gltf("gltf_node_cycle.gltf", lambda d: d.update(
        nodes=[{"children": [1]}, {"children": [0], "mesh": 0}], scenes=[{"nodes": []}]))
    gltf("gltf_node_two_parents.gltf", lambda d: d.update(
        nodes=[{"children": [2]}, {"children": [2]}, {"mesh": 0}], scenes=[{"nodes": [0, 1]}]))
    gltf("gltf_scene_node_not_root.gltf", lambda d: d.update(
        nodes=[{"children": [1]}, {"mesh": 0}], scenes=[{"nodes": [1]}]))
    gltf("gltf_bad_default_scene.gltf", lambda d: d.update(scene=4))
    gltf("gltf_float_overflow.gltf", lambda d: d["nodes"][0].update(translation=[1e300, 0, 0]))
    gltf("gltf_bad_matrix.gltf", lambda d: d["nodes"][0].update(matrix=[1, 0, 0, 0, 1]))
    gltf("gltf_bad_camera.gltf", lambda d: (
        d.update(cameras=[{"type": "perspective", "perspective": {"yfov": 0.0, "znear": 0.1}}]),
        d["nodes"][0].update(camera=0)))
    gltf("gltf_bad_sampler.gltf", lambda d: (
        image(d, {"uri": "data:image/png;base64," + base64.b64encode(PNG_1x1).decode()}),
        d.update(samplers=[{"wrapS": 1234}]), d["textures"][0].update(sampler=0)))
    gltf("gltf_bad_spot_light.gltf", lambda d: (
        d.update(extensionsUsed=["KHR_lights_punctual"], extensions={"KHR_lights_punctual": {"lights": [
            {"type": "spot", "spot": {"innerConeAngle": 0.9, "outerConeAngle": 0.5}}]}}),
        d["nodes"][0].update(extensions={"KHR_lights_punctual": {"light": 0}})))
    gltf("gltf_required_extension.gltf", lambda d: d.update(
        extensionsUsed=["KHR_draco_mesh_compression"], extensionsRequired=["KHR_draco_mesh_compression"]))

    # ---- OBJ / MTL ------------------------------------------------------------------------------
    tri = "v 0 0 0\nv 1 0 0\nv 0 1 0\n"
    write("obj_index_out_of_range.obj", tri + "f 1 2 9\n")
    write("obj_zero_index.obj", tri + "f 0 1 2\n")
    write("obj_relative_index.obj", tri + "f -5 -1 -2\n")
    write("obj_garbage_number.obj", "v 0 0 0\nv 1 abc 0\nv 0 1 0\nf 1 2 3\n")
    write("obj_huge_exponent.obj", "v 1e2147483649 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n")
    write("obj_float_range.obj", "v 1e300 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n")
    write("obj_short_face.obj", tri + "f 1 2\n")
    write("obj_bad_reference.obj", tri + "f 1/2/3/4 2 3\n")
    write("obj_missing_mtl.obj", "mtllib obj_missing_mtl.mtl\n" + tri + "f 1 2 3\n")
    write("obj_missing_texture.obj", "mtllib obj_missing_texture.mtl\nusemtl m\n" + tri + "f 1 2 3\n")
    write("obj_missing_texture.mtl", "newmtl m\nKd 1 1 1\nmap_Kd obj_missing_texture.png\n")
    write("obj_mtl_garbage.obj", "mtllib obj_mtl_garbage.mtl\nusemtl m\n" + tri + "f 1 2 3\n")
    write("obj_mtl_garbage.mtl", "newmtl m\nKd 0.5 x 0.5\n")
    write("obj_binary.obj", b"v 0 0 0\n\0\0\0\x01\x02garbage\n")

    # ---- PLY --------------------------------------------------------------------------------------
    def ply_header(fmt, vertices=3, faces=1, face_prop="property list uchar int vertex_indices", extra=""):
        return (f"ply\nformat {fmt} 1.0\nelement vertex {vertices}\nproperty float x\nproperty float y\n"
                f"property float z\n{extra}element face {faces}\n{face_prop}\nend_header\n")
    verts = "0 0 0\n1 0 0\n0 1 0\n"
    write("ply_bad_magic.ply", "plx\nformat ascii 1.0\nend_header\n")
    write("ply_no_end_header.ply", "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\n")
    write("ply_bad_format.ply", ply_header("binary_middle_endian") + verts + "3 0 1 2\n")
    write("ply_index_out_of_range.ply", ply_header("ascii") + verts + "3 0 1 9\n")
    write("ply_ascii_garbage.ply", ply_header("ascii") + "0 0 0\n1 abc 0\n0 1 0\n3 0 1 2\n")
    write("ply_ascii_truncated.ply", ply_header("ascii") + "0 0 0\n1 0 0\n0 1\n")
    write("ply_face_two_vertices.ply", ply_header("ascii") + verts + "2 0 1\n")
    write("ply_trailing_data.ply", ply_header("ascii") + verts + "3 0 1 2\n3 0 1 2\n")
    write("ply_no_xyz.ply", "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nend_header\n0\n")
    write("ply_property_before_element.ply", "ply\nformat ascii 1.0\nproperty float x\nend_header\n")
    write("ply_huge_count.ply", ply_header("binary_little_endian", vertices=99999999999) + "\0" * 64)
    write("ply_float_list_count.ply", ply_header("ascii", face_prop="property list float int vertex_indices")
          + verts + "3 0 1 2\n")
    le_verts = struct.pack("<9f", 0, 0, 0, 1, 0, 0, 0, 1, 0)
    write("ply_count_vs_size.ply", ply_header("binary_little_endian", vertices=1000000).encode() + le_verts)
    write("ply_truncated_binary.ply", ply_header("binary_big_endian").encode()
          + struct.pack(">9f", 0, 0, 0, 1, 0, 0, 0, 1, 0) + struct.pack(">B2i", 3, 0, 1))
    write("ply_bad_list_size.ply", ply_header("binary_little_endian",
                                              face_prop="property list int int vertex_indices").encode()
          + le_verts + struct.pack("<i", 100000) + struct.pack("<3i", 0, 1, 2))
    write("ply_negative_list_count.ply", ply_header("binary_little_endian",
                                                    face_prop="property list int int vertex_indices").encode()
          + le_verts + struct.pack("<i", -3) + struct.pack("<3i", 0, 1, 2))

    write("unknown_extension.fbx", "Kaydara FBX Binary\n")


if __name__ == "__main__":
    main()
