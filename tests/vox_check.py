#!/usr/bin/env python3
"""Independent check of `cvrsplat convert UNIT.cvr UNIT.vox`.

A second MagicaVoxel reader, written from the public format spec
(ephtracy/voxel-model, MagicaVoxel-file-format-vox.txt and
-vox-extension.txt), shares no code with the project's C++ reader. For each
input .cvr it runs the exporter, then reads every chunk of the .vox: every
model (SIZE/XYZI), the palette (RGBA) and every scene-graph node
(nTRN/nGRP/nSHP), and checks them against the spec and against the .cvr:

- chunk sizes add up, MAIN holds everything, models are 1..256 per axis with
  voxels inside their size, colour indices 1..255, no position twice;
- node ids are unique, every reference resolves, the graph from node 0 is a
  tree, every model is reached, rotations are valid signed permutations;
- the RGBA entries are the .cvr's own palette (read from its PALETTE_DATA);
- per object of the sidecar: the world positions of its voxels, taken back
  through its stored placement, are exactly its LOD 0 positions, each with
  .vox index colour + 1 (255 for the listed colour-255 positions), and the
  object sits under a _hidden node exactly when frame 0 hides it.

Usage: vox_check.py --exe CVRSPLAT --out DIR FILE_OR_DIR...  (a missing
folder is skipped with a message). Exit 0 when every file checks out, 77
(skip) when no input is present.
"""
import argparse
import concurrent.futures
import json
import os
import struct
import subprocess
import sys


class Bad(Exception):
    pass


def read_dict(b, at):
    (n,) = struct.unpack_from("<i", b, at)
    at += 4
    d = {}
    for _ in range(n):
        vals = []
        for _ in range(2):
            (ln,) = struct.unpack_from("<i", b, at)
            at += 4
            if ln < 0 or at + ln > len(b):
                raise Bad("string runs past its chunk")
            vals.append(b[at:at + ln].decode("utf-8", "replace"))
            at += ln
        d[vals[0]] = vals[1]
    return d, at


def rotation(byte):
    """_r: bits 0-1 / 2-3 the column of row 0 / row 1's non-zero, bits 4-6 the row signs."""
    c0, c1 = byte & 3, (byte >> 2) & 3
    if c0 > 2 or c1 > 2 or c0 == c1:
        raise Bad("invalid rotation byte %d" % byte)
    cols = [c0, c1, 3 - c0 - c1]
    m = [[0] * 3 for _ in range(3)]
    for r in range(3):
        m[r][cols[r]] = -1 if (byte >> (4 + r)) & 1 else 1
    return m


def parse_vox(b):
    if b[:4] != b"VOX ":
        raise Bad("no 'VOX ' magic")
    (version,) = struct.unpack_from("<i", b, 4)
    if version not in (150, 200):
        raise Bad("version %d" % version)
    if b[8:12] != b"MAIN":
        raise Bad("no MAIN chunk")
    n, m = struct.unpack_from("<ii", b, 12)
    if 20 + n + m != len(b):
        raise Bad("MAIN's sizes (%d + %d) do not cover the file" % (n, m))
    at, models, nodes, palette, pending = 20 + n, [], {}, None, None
    while at < len(b):
        cid = b[at:at + 4].decode("ascii", "replace")
        n, m = struct.unpack_from("<ii", b, at + 4)
        c = at + 12
        if n < 0 or m < 0 or c + n + m > len(b):
            raise Bad("chunk %s runs past the file" % cid)
        body = b[c:c + n]
        if cid == "SIZE":
            pending = struct.unpack_from("<iii", body, 0)
            if not all(1 <= s <= 256 for s in pending):
                raise Bad("model size %s outside 1..256" % (pending,))
        elif cid == "XYZI":
            if pending is None:
                raise Bad("XYZI without SIZE")
            (k,) = struct.unpack_from("<i", body, 0)
            if 4 + 4 * k != n:
                raise Bad("XYZI count %d does not match its %d bytes" % (k, n))
            data = body[4:4 + 4 * k]
            xs, ys, zs, cs = data[0::4], data[1::4], data[2::4], data[3::4]
            if k and (max(xs) >= pending[0] or max(ys) >= pending[1] or max(zs) >= pending[2]):
                raise Bad("voxel outside its model's size")
            if 0 in cs:
                raise Bad("colour index 0")
            vox = list(zip(xs, ys, zs, cs))
            if len(set(zip(xs, ys, zs))) != k:
                raise Bad("a position twice in one model")
            models.append((pending, vox))
            pending = None
        elif cid == "RGBA":
            if n != 1024:
                raise Bad("RGBA of %d bytes" % n)
            palette = [tuple(body[4 * i:4 * i + 4]) for i in range(256)]
        elif cid in ("nTRN", "nGRP", "nSHP"):
            (nid,) = struct.unpack_from("<i", body, 0)
            attrs, p = read_dict(body, 4)
            node = {"kind": cid[1], "attrs": attrs}
            if cid == "nTRN":
                child, _reserved, _layer, frames = struct.unpack_from("<iiii", body, p)
                p += 16
                node["children"] = [child]
                fr = {}
                if frames >= 1:
                    fr, p = read_dict(body, p)
                node["r"] = rotation(int(fr.get("_r", "4")))
                node["t"] = [int(v) for v in fr.get("_t", "0 0 0").split()]
            elif cid == "nGRP":
                (k,) = struct.unpack_from("<i", body, p)
                node["children"] = list(struct.unpack_from("<%di" % k, body, p + 4))
                p += 4 + 4 * k
            else:
                (k,) = struct.unpack_from("<i", body, p)
                p += 4
                node["models"] = []
                for _ in range(k):
                    (mid,) = struct.unpack_from("<i", body, p)
                    _, p = read_dict(body, p + 4)
                    node["models"].append(mid)
            if p != n:
                raise Bad("%s node %d: %d bytes read of %d" % (cid, nid, p, n))
            if nid in nodes:
                raise Bad("node id %d twice" % nid)
            nodes[nid] = node
        at = c + n + m
    return version, models, nodes, palette


def matmul(a, b):
    return [[sum(a[i][k] * b[k][j] for k in range(3)) for j in range(3)] for i in range(3)]


def matvec(a, v):
    return [sum(a[i][k] * v[k] for k in range(3)) for i in range(3)]


def walk(nodes, models):
    """Instances (model id, world rotation, world translation, name, hidden) from node 0."""
    if 0 not in nodes or nodes[0]["kind"] != "T":
        raise Bad("node 0 is not a transform")
    out, visited = [], set()

    def go(nid, r, t, name, hidden):
        if nid not in nodes:
            raise Bad("reference to missing node %d" % nid)
        if nid in visited:
            raise Bad("node %d reached twice (not a tree)" % nid)
        visited.add(nid)
        nd = nodes[nid]
        hidden = hidden or nd["attrs"].get("_hidden") == "1"
        if nd["kind"] == "T":
            t2 = [a + b for a, b in zip(t, matvec(r, nd["t"]))]
            go(nd["children"][0], matmul(r, nd["r"]), t2, nd["attrs"].get("_name") or name, hidden)
        elif nd["kind"] == "G":
            for c in nd["children"]:
                go(c, r, t, name, hidden)
        else:
            for mid in nd["models"]:
                if not 0 <= mid < len(models):
                    raise Bad("shape refers to missing model %d" % mid)
                out.append((mid, r, t, name, hidden))

    go(0, [[1, 0, 0], [0, 1, 0], [0, 0, 1]], [0, 0, 0], "", False)
    if visited != set(nodes):
        raise Bad("nodes not reached from node 0: %s" % sorted(set(nodes) - visited))
    if sorted(i[0] for i in out) != list(range(len(models))):
        raise Bad("models not placed exactly once")
    return out


def cvr_palette(path):
    """RGB of the .cvr's PALETTE_DATA (tag 0x01020000, 8 + 6914 bytes: first, last, rgb[256], shade)."""
    b = open(path, "rb").read()
    tag = struct.pack("<II", 0x01020000, 8 + 6914)
    at = b.find(tag)
    if at < 0:
        raise Bad("no PALETTE_DATA in the .cvr")
    rgb = b[at + 10:at + 10 + 768]
    return [tuple(rgb[3 * i:3 * i + 3]) for i in range(256)]


def check(exe, cvr, out_dir):
    name = os.path.splitext(os.path.basename(cvr))[0]
    vox_path = os.path.join(out_dir, name + ".vox")
    meta_path = os.path.join(out_dir, name + ".cvrmeta.json")
    run = subprocess.run([exe, "convert", cvr, vox_path], capture_output=True, text=True)
    if run.returncode != 0:
        if "no object has geometry" in run.stderr:
            return None  # animation-only files have no .vox
        raise Bad("export failed: " + run.stderr.strip())
    version, models, nodes, palette = parse_vox(open(vox_path, "rb").read())
    meta = json.load(open(meta_path))
    if palette is None:
        raise Bad("no RGBA palette")
    if [p[:3] for p in palette] != cvr_palette(cvr):
        raise Bad("the RGBA palette is not the .cvr's")
    if list(palette[255][:3]) != meta["palette_255"]:
        raise Bad("RGBA entry 255 differs from the sidecar's palette_255")
    by_name = {}
    for mid, r, t, nm, hidden in walk(nodes, models):
        by_name.setdefault(nm, []).append((mid, r, t, hidden))
    objects = [o for o in meta["objects"] if o["lods"]]
    if sorted(by_name) != sorted(o["node"] for o in objects):
        raise Bad("node names %s are not the sidecar's objects" % sorted(by_name))
    voxels = 0
    for o in objects:
        pr = o["placement"]["rotation"]
        rt = [[pr[3 * i + j] for j in range(3)] for i in range(3)]
        pt = o["placement"]["translation"]
        c255 = {tuple(p) for p in o["colour255"]}
        got = {}
        hidden_flags = set()
        for mid, r, t, hidden in by_name[o["node"]]:
            hidden_flags.add(hidden)
            size, vox = models[mid]
            centre = [s // 2 for s in size]
            # world w = r (v - centre) + t; the object's point p = R^T (w - T), as one affine map.
            rtt = [[rt[k][i] for k in range(3)] for i in range(3)]
            (a, b, e), (f, g, h), (i, j, k) = matmul(rtt, r)
            o0, o1, o2 = matvec(rtt, [tt - cc - q for tt, cc, q in zip(t, matvec(r, centre), pt)])
            placed = {(a * x + b * y + e * z + o0, -(f * x + g * y + h * z + o1), i * x + j * y + k * z + o2): ci
                      for x, y, z, ci in vox}
            if len(placed) != len(vox) or not placed.keys().isdisjoint(got):
                raise Bad("%s: a position twice" % o["node"])
            got.update(placed)
        tab = o["lod0_voxels"]
        want = {c: (255 if col == 255 and c in c255 else col + 1)
                for c, col in zip(zip(tab[0::5], tab[1::5], tab[2::5]), tab[4::5])}
        if got != want:
            missing = len(set(want) - set(got))
            extra = len(set(got) - set(want))
            raise Bad("%s: voxels differ from LOD 0 (%d missing, %d extra, %d recoloured)" % (
                o["node"], missing, extra, sum(got[k] != want[k] for k in set(got) & set(want))))
        anim = o["animation"]
        hide = bool(anim and anim["flags"] and anim["flags"][0] & 0x80)
        if hidden_flags != {hide}:
            raise Bad("%s: hidden in the .vox %s, in frame 0 %s" % (o["node"], hidden_flags, hide))
        voxels += len(got)
    return version, len(models), len(nodes), len(objects), voxels


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--exe", required=True)
    ap.add_argument("--out", required=True)
    ap.add_argument("inputs", nargs="+")
    a = ap.parse_args()
    os.makedirs(a.out, exist_ok=True)
    files = []
    for p in a.inputs:
        if os.path.isdir(p):
            files += sorted(os.path.join(p, f) for f in os.listdir(p) if f.lower().endswith(".cvr"))
        elif os.path.exists(p):
            files.append(p)
        else:
            print("skipped: %s is absent" % p)
    if not files:
        print("skipped: no .cvr input present")
        return 77  # ctest's SKIP_RETURN_CODE
    def one(f):
        try:
            return check(a.exe, f, a.out)
        except (Bad, struct.error, KeyError, ValueError, IndexError) as e:
            return e

    failures = checked = 0
    # Two at a time: one file's export runs while another's .vox is read.
    with concurrent.futures.ThreadPoolExecutor(max_workers=2) as pool:
        results = list(zip(files, pool.map(one, files)))
    for f, r in results:
        if isinstance(r, Exception):
            failures += 1
            print("FAIL %s: %s" % (f, r), flush=True)
            continue
        if r is None:
            print("no geometry, no .vox: %s" % f, flush=True)
            continue
        checked += 1
        print("ok %s: version %d, %d models, %d nodes, %d objects, %d voxels" % ((f,) + r), flush=True)
    print("%d files checked, %d failed" % (checked, failures))
    return 1 if failures or not checked else 0


if __name__ == "__main__":
    sys.exit(main())
