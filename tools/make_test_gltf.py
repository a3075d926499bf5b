#!/usr/bin/env python3
"""Writes the glTF assets of the render tests into tests/gltf/ (standard library only).

textured_quad.gltf: a 4x4 quad in the xz plane with a 2x2 sRGB checker base-colour texture
(red and white), a KHR_lights_punctual point light 1.5 above it, and a perspective camera.
bare_quad.glb: the same quad without texture, light or camera (shadelab must frame and light it).
"""
import base64, json, math, os, struct, sys, zlib

def png_rgba(width, height, rows):
    def chunk(kind, data):
        return struct.pack(">I", len(data)) + kind + data + struct.pack(">I", zlib.crc32(kind + data) & 0xFFFFFFFF)
    raw = b"".join(b"\x00" + bytes(row) for row in rows)
    return (b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", width, height, 8, 6, 0, 0, 0)) +
            chunk(b"IDAT", zlib.compress(raw)) + chunk(b"IEND", b""))

def quad_buffer():
    positions = [-2, 0, -2, 2, 0, -2, 2, 0, 2, -2, 0, 2]
    normals = [0, 1, 0] * 4
    uvs = [0, 0, 1, 0, 1, 1, 0, 1]
    indices = [0, 2, 1, 0, 3, 2]  # counter-clockwise seen from +y
    data = struct.pack("<12f", *positions) + struct.pack("<12f", *normals) + struct.pack("<8f", *uvs) + struct.pack("<6H", *indices)
    return data + b"\x00" * (-len(data) % 4)

def quad_document(buffer_len, textured):
    doc = {
        "asset": {"version": "2.0", "generator": "shadelab tools/make_test_gltf.py"},
        "buffers": [{"byteLength": buffer_len}],
        "bufferViews": [
            {"buffer": 0, "byteOffset": 0, "byteLength": 48},
            {"buffer": 0, "byteOffset": 48, "byteLength": 48},
            {"buffer": 0, "byteOffset": 96, "byteLength": 32},
            {"buffer": 0, "byteOffset": 128, "byteLength": 12},
        ],
        "accessors": [
            {"bufferView": 0, "componentType": 5126, "count": 4, "type": "VEC3", "min": [-2, 0, -2], "max": [2, 0, 2]},
            {"bufferView": 1, "componentType": 5126, "count": 4, "type": "VEC3"},
            {"bufferView": 2, "componentType": 5126, "count": 4, "type": "VEC2"},
            {"bufferView": 3, "componentType": 5123, "count": 6, "type": "SCALAR"},
        ],
        "meshes": [{"primitives": [{"attributes": {"POSITION": 0, "NORMAL": 1, "TEXCOORD_0": 2}, "indices": 3, "material": 0}]}],
        "materials": [{"pbrMetallicRoughness": {"baseColorFactor": [1, 1, 1, 1], "metallicFactor": 0.0, "roughnessFactor": 0.5}}],
        "nodes": [{"mesh": 0}],
        "scenes": [{"nodes": [0]}],
        "scene": 0,
    }
    if textured:
        red, white = [255, 0, 0, 255], [255, 255, 255, 255]
        png = png_rgba(2, 2, [red + white, white + red])
        doc["images"] = [{"uri": "data:image/png;base64," + base64.b64encode(png).decode()}]
        doc["samplers"] = [{"magFilter": 9728, "minFilter": 9728}]
        doc["textures"] = [{"source": 0, "sampler": 0}]
        doc["materials"][0]["pbrMetallicRoughness"]["baseColorTexture"] = {"index": 0}
        doc["extensionsUsed"] = ["KHR_lights_punctual"]
        doc["extensions"] = {"KHR_lights_punctual": {"lights": [{"type": "point", "color": [1, 0.9, 0.8], "intensity": 6}]}}
        # The camera at (0, 4, 5) looking at the origin: a rotation about x by -atan(4/5).
        angle = -math.atan2(4, 5)
        doc["cameras"] = [{"type": "perspective", "perspective": {"yfov": 0.8, "znear": 0.1, "zfar": 50}}]
        doc["nodes"] += [
            {"translation": [0.5, 1.5, 0.5], "extensions": {"KHR_lights_punctual": {"light": 0}}},
            {"camera": 0, "translation": [0, 4, 5], "rotation": [math.sin(angle / 2), 0, 0, math.cos(angle / 2)]},
        ]
        doc["scenes"][0]["nodes"] = [0, 1, 2]
    return doc

def main(out_dir):
    os.makedirs(out_dir, exist_ok=True)
    data = quad_buffer()
    doc = quad_document(len(data), True)
    doc["buffers"][0]["uri"] = "data:application/octet-stream;base64," + base64.b64encode(data).decode()
    with open(os.path.join(out_dir, "textured_quad.gltf"), "w") as f:
        json.dump(doc, f, indent=1)
        f.write("\n")
    bare = json.dumps(quad_document(len(data), False)).encode()
    bare += b" " * (-len(bare) % 4)
    glb = struct.pack("<III", 0x46546C67, 2, 12 + 8 + len(bare) + 8 + len(data))
    glb += struct.pack("<II", len(bare), 0x4E4F534A) + bare + struct.pack("<II", len(data), 0x004E4942) + data
    with open(os.path.join(out_dir, "bare_quad.glb"), "wb") as f:
        f.write(glb)

if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else os.path.join(os.path.dirname(__file__), "..", "tests", "gltf"))
