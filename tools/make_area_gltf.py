#!/usr/bin/env python3
"""Writes assets/emissive_panels.gltf (standard library only): the area-light study's glTF scene.

A glossy floor (8 x 8 at y = 0) and a matte back wall (z = -3), lit only by emissive triangles,
which a scene file's gltf_area_lights turns into area lights:
- a lamp panel (two triangles, 1.6 x 0.5) at height 3, tilted to face down and towards the
  camera: it lights the floor and grazes the wall;
- a strip (one triangle) standing on the floor and facing the camera: its lower edge lies on the
  floor, where its samples sit on the surface they light.
The emission is emissiveFactor x KHR_materials_emissive_strength (required, as the scene needs it).
usage: tools/make_area_gltf.py [OUTPUT]   (default: assets/emissive_panels.gltf beside tools/)
"""
import base64, json, math, os, struct, sys


def normalize(v):
    n = math.sqrt(sum(c * c for c in v))
    return [c / n for c in v]


def cross(a, b):
    return [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]


def sub(a, b):
    return [x - y for x, y in zip(a, b)]


def mesh_data(triangles):
    """Flat-shaded positions and normals of triangles given counter-clockwise seen from their front."""
    positions, normals = [], []
    for a, b, c in triangles:
        n = normalize(cross(sub(b, a), sub(c, a)))
        for p in (a, b, c):
            positions += p
            normals += n
    return positions, normals


def quad(center, u, v):
    """Two triangles of the quad center +- u +- v, front side along cross(u, v)."""
    corner = lambda su, sv: [center[i] + su * u[i] + sv * v[i] for i in range(3)]
    p00, p10, p11, p01 = corner(-1, -1), corner(1, -1), corner(1, 1), corner(-1, 1)
    return [(p00, p10, p11), (p00, p11, p01)]


def document():
    tilt = math.radians(40)  # cross(u, v): 40 degrees from straight down, towards +z (the camera)
    panel_u = [0.8, 0.0, 0.0]
    panel_v = [0.0, 0.25 * math.sin(tilt), 0.25 * math.cos(tilt)]
    meshes = {
        "floor": (quad([0, 0, 0], [4, 0, 0], [0, 0, -4]), 0),
        "back wall": (quad([0, 2, -3], [4, 0, 0], [0, 2, 0]), 1),
        "lamp panel": (quad([-0.6, 3.0, -1.0], panel_u, panel_v), 2),
        "floor strip": ([([1.4, 0.0, 0.2], [2.2, 0.0, 0.2], [1.8, 0.9, 0.2])], 3),
    }
    blob = b""
    doc = {
        "asset": {"version": "2.0", "generator": "shadelab tools/make_area_gltf.py"},
        "extensionsUsed": ["KHR_materials_emissive_strength"],
        "extensionsRequired": ["KHR_materials_emissive_strength"],
        "scene": 0, "scenes": [{"nodes": list(range(len(meshes)))}], "nodes": [], "meshes": [],
        "buffers": [], "bufferViews": [], "accessors": [],
        "materials": [
            {"name": "glossy floor", "pbrMetallicRoughness": {"baseColorFactor": [0.5, 0.5, 0.5, 1],
             "metallicFactor": 0, "roughnessFactor": 0.3}, "extras": {"specular": [0.4, 0.4, 0.4], "shininess": 64}},
            {"name": "matte wall", "pbrMetallicRoughness": {"baseColorFactor": [0.6, 0.55, 0.5, 1],
             "metallicFactor": 0, "roughnessFactor": 1}, "extras": {"specular": [0, 0, 0], "shininess": 1}},
            {"name": "warm lamp", "pbrMetallicRoughness": {"baseColorFactor": [0.1, 0.1, 0.1, 1], "metallicFactor": 0},
             "emissiveFactor": [1.0, 0.85, 0.7], "extensions": {"KHR_materials_emissive_strength": {"emissiveStrength": 80}}},
            {"name": "cool strip", "pbrMetallicRoughness": {"baseColorFactor": [0.1, 0.1, 0.1, 1], "metallicFactor": 0},
             "emissiveFactor": [0.6, 0.8, 1.0], "extensions": {"KHR_materials_emissive_strength": {"emissiveStrength": 30}}},
        ],
    }
    for name, (triangles, material) in meshes.items():
        positions, normals = mesh_data(triangles)
        count = len(positions) // 3
        for data, kind in ((positions, "position"), (normals, "normal")):
            offset = len(blob)
            blob += struct.pack(f"<{len(data)}f", *data)
            doc["bufferViews"].append({"buffer": 0, "byteOffset": offset, "byteLength": 4 * len(data)})
            accessor = {"bufferView": len(doc["bufferViews"]) - 1, "componentType": 5126, "count": count, "type": "VEC3"}
            if kind == "position":
                accessor["min"] = [min(positions[i::3]) for i in range(3)]
                accessor["max"] = [max(positions[i::3]) for i in range(3)]
            doc["accessors"].append(accessor)
        first = len(doc["accessors"]) - 2
        doc["meshes"].append({"name": name, "primitives": [
            {"attributes": {"POSITION": first, "NORMAL": first + 1}, "material": material}]})
        doc["nodes"].append({"name": name, "mesh": len(doc["meshes"]) - 1})
    doc["buffers"].append({"byteLength": len(blob),
                           "uri": "data:application/octet-stream;base64," + base64.b64encode(blob).decode()})
    return doc


def main():
    here = os.path.dirname(os.path.abspath(__file__))
    out = sys.argv[1] if len(sys.argv) > 1 else os.path.join(here, "..", "assets", "emissive_panels.gltf")
    with open(out, "w", encoding="utf-8") as f:
        json.dump(document(), f, indent=1)
        f.write("\n")


if __name__ == "__main__":
    main()
