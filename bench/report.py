#!/usr/bin/env python3
"""Turns Google Benchmark JSON (with repetitions) into the tables of
BENCHMARKS.md: medians only, simd/scalar ratios from the same run, and the
scaling exponent of cost against voxel count. Writes a gnuplot PNG."""
import json, math, re, subprocess, sys, os

def load(path):
    d = json.load(open(path))
    med = {}
    for b in d["benchmarks"]:
        if b.get("aggregate_name") == "median" or b.get("run_type") == "iteration" and "aggregate_name" not in b:
            name = b.get("run_name", b["name"])
            med.setdefault(name, b)
    return d["context"], med

def rate(b, key):
    v = b.get(key)
    return None if v is None else float(v)

def fmt_rate(v):
    if v is None: return "–"
    for unit, div in (("G", 1e9), ("M", 1e6), ("k", 1e3)):
        if v >= div: return f"{v / div:.2f} {unit}"
    return f"{v:.1f}"

def fmt_time(b):
    t, unit = b["cpu_time"], b["time_unit"]
    return f"{t:.3g} {unit}"

def exponent(points):
    pts = [(math.log(n), math.log(t)) for n, t in points if n >= 10000]
    if len(pts) < 2: return None
    mx = sum(p[0] for p in pts) / len(pts); my = sum(p[1] for p in pts) / len(pts)
    num = sum((x - mx) * (y - my) for x, y in pts); den = sum((x - mx) ** 2 for x, _ in pts)
    return num / den

def main(src, out_md, out_png):
    ctx, med = load(src)
    lines = ["# Benchmarks", "",
             "Measured by `bench/run` (Google Benchmark, 3 repetitions of at least 0.1 s, **medians**; CPU time per",
             "iteration, rates per core). Do not edit by hand: rerun `bench/run`.", "",
             f"Machine: {ctx.get('num_cpus')} CPUs at {ctx.get('mhz_per_cpu')} MHz, "
             f"caches {', '.join(str(c['size'] // 1024) + ' KiB L' + str(c['level']) for c in ctx.get('caches', []))}; "
             f"date {ctx.get('date')}; Google Benchmark library build {ctx.get('library_build_type')}.", ""]
    def best(prefix, key="voxels/s"):
        vals = [rate(b, key) for n, b in med.items() if n.startswith(prefix) and rate(b, key)]
        return max(vals) if vals else None
    def get(name, key):
        b = med.get(name)
        return rate(b, key) if b else None
    targets = []
    # L2-resident decode: every real file decoded repeatedly on its own
    # (BM_Decode/real/*), total voxels over total time. real_all cycles through
    # all 100 files (6.4 MB in, ~18 MB out), so it streams from L3 and memory.
    per_file = [b for n, b in med.items() if n.startswith("BM_Decode/real/") and b.get("voxels")]
    unit_s = {"ns": 1e-9, "us": 1e-6, "ms": 1e-3, "s": 1.0}
    l2 = (sum(float(b["voxels"]) for b in per_file) /
          sum(b["cpu_time"] * unit_s[b["time_unit"]] for b in per_file)) if per_file else None
    targets.append(("decode ≥ 1.5 G voxels/s (L2-resident)",
                    f"{fmt_rate(l2)} voxels/s: each real file decoded on its own, Σ voxels / Σ time "
                    f"over the {len(per_file)} files with voxels" if l2 else "–", l2 and l2 >= 1.5e9))
    # Issue 18 item 4: every real file on its own at >= 1.5 G voxels/s.
    if per_file:
        names = {id(b): n[len("BM_Decode/real/"):].rsplit(".", 1)[0] for n, b in med.items() if b in per_file}
        under = sorted((b for b in per_file if rate(b, "voxels/s") < 1.5e9), key=lambda b: rate(b, "voxels/s"))
        targets.append(("every real file ≥ 1.5 G voxels/s (issue 18 item 4)",
                        f"{len(per_file) - len(under)} of {len(per_file)}" +
                        (": under: " + ", ".join(f"{names[id(b)]} {rate(b, 'voxels/s') / 1e9:.2f}" for b in under) + " G"
                         if under else ""), not under))
    dec = get("BM_Decode/real_all", "voxels/s")
    if dec:
        targets.append(("decode, all 100 files in turn (past L2; for information)",
                        f"{fmt_rate(dec)} voxels/s", dec >= 1.5e9))
    # The target is for the game's models (issue 18 item 5: real 1-px views);
    # the synthetic solid boxes, mostly hidden voxels, are shown beside it.
    real = [rate(b, "voxels/s") for n, b in med.items()
            if n.startswith("BM_Splat/simd/") and "/synthetic_" not in n and rate(b, "voxels/s")]
    sp, syn = (max(real) if real else None), best("BM_Splat/simd/synthetic_")
    targets.append(("SIMD splat ≥ 1.5 G voxels/s (real 1-px views)",
                    f"best real file {fmt_rate(sp)} voxels/s (synthetic boxes: {fmt_rate(syn)})" if sp else "–",
                    sp and sp >= 1.5e9))
    rs = []
    for n, b in med.items():
        if n.startswith("BM_Splat/simd/") and "VLIGHTS" not in n:
            sc = med.get(n.replace("/simd/", "/scalar/"))
            if sc and rate(sc, "voxels/s"): rs.append(rate(b, "voxels/s") / rate(sc, "voxels/s"))
    if rs:
        targets.append(("SIMD ≥ 3× scalar, same run", f"{min(rs):.2f}×–{max(rs):.2f}× (VLIGHTS, 184–565 voxels, excluded)", min(rs) >= 3))
    sh = med.get("BM_Sheet/VI.cvr/threads:2/real_time")
    if sh:
        targets.append(("VI.cvr sheet (136 views) ≤ 3 ms, 2 threads", f"{fmt_time(sh)} (CPU of the calling thread; wall {sh['real_time']:.3g} {sh['time_unit']})", sh["real_time"] <= 3 and sh["time_unit"] == "ms"))
    lines.extend(["## Targets", "", "| target | measured (median) | met |", "|---|---|---|"])
    lines.extend(f"| {t} | {m} | {'yes' if ok else 'no'} |" for t, m, ok in targets)
    lines.extend(["", "Why the unmet ones are not met, with numbers: see *Where the time goes* at the end.", ""])
    def section(title, prefix, cols):
        rows = [(n, b) for n, b in med.items() if n.startswith(prefix)]
        if not rows: return
        lines.extend([f"## {title}", "", "| case | time | " + " | ".join(cols) + " |",
                      "|---|---|" + "---|" * len(cols)])
        for n, b in rows:
            shown = n[len(prefix):] or b.get("label") or n  # a lone benchmark: its label names the input
            lines.append(f"| `{shown}` | {fmt_time(b)} | " +
                         " | ".join(fmt_rate(rate(b, c)) for c in cols) + " |")
        lines.append("")
    section("Decode", "BM_Decode/", ["voxels/s", "bytes/s"])
    section("Splat", "BM_Splat/", ["voxels/s", "views/s"])
    # simd / scalar ratios from the same run
    ratios = []
    for n, b in med.items():
        if n.startswith("BM_Splat/simd/"):
            s = med.get(n.replace("/simd/", "/scalar/"))
            if s and rate(s, "voxels/s"):
                ratios.append((n[len("BM_Splat/simd/"):], rate(b, "voxels/s") / rate(s, "voxels/s")))
    if ratios:
        lines.extend(["## SIMD over scalar (same run)", "", "| case | simd / scalar |", "|---|---|"])
        lines.extend(f"| `{c}` | {r:.2f}× |" for c, r in ratios)
        lines.append("")
    section("Sheets", "BM_Sheet/", ["views/s"])
    # PNG (bench/bench_png.cpp): each encoder against zlib 6 of the same image, same run
    png = [(n[len("BM_Png/"):], b) for n, b in med.items() if n.startswith("BM_Png/")]
    images = list(dict.fromkeys(n.rsplit("/", 1)[0] for n, _ in png))  # first-seen order
    encoders = list(dict.fromkeys(re.sub(r"\d+$", "", n.rsplit("/", 1)[1]) for n, _ in png))  # registration order
    def png_key(item):
        image, enc = item[0].rsplit("/", 1)
        m = re.match(r"([a-z]+)(\d+)$", enc)
        return (images.index(image), encoders.index(m.group(1)), int(m.group(2))) if m else (images.index(image), 99, 99)
    png.sort(key=png_key)
    if png:
        lines.extend(["## PNG encoding", "",
                      "In memory, CPU time; MB/s of raw pixels (4 bytes a pixel RGBA, 1 indexed); "
                      "`zlibL`: the libpng + zlib writer cvrsplat had before, `deflateL`: today's encoder "
                      "at libdeflate level L (RGBA: truecolour, `--png-rgba`), `paletteL`: the RGBA sheet as a "
                      "palette PNG from its indexed twin (what `render` writes), `countedL`: the same "
                      "found by counting its RGBA values (what sheets write); × and size against `zlib6` of the same image in "
                      "the same run.", "",
                      "| image | encoder | time | MB/s | bytes | speed × zlib6 | size vs zlib6 |",
                      "|---|---|---|---|---|---|---|"])
        for n, b in png:
            image, enc = n.rsplit("/", 1)
            ref = med.get(f"BM_Png/{image}/zlib6")
            sp = f"{ref['cpu_time'] / b['cpu_time']:.2f}×" if ref else "–"
            sz = f"{100 * (float(b['bytes']) / float(ref['bytes']) - 1):+.1f} %" if ref else "–"
            lines.append(f"| `{image}` ({b.get('label', '')}) | `{enc}` | {fmt_time(b)} | {fmt_rate(rate(b, 'MB/s'))} | "
                         f"{fmt_rate(rate(b, 'bytes'))} | {sp} | {sz} |")
        lines.append("")
    section("Encoding", "BM_Encode/", ["voxels/s"])
    section(".vox import (largest bundled model)", "BM_VoxImport", ["voxels/s"])
    # scaling
    series = {}
    for n, b in med.items():
        m = re.match(r"BM_(Decode/synthetic|Splat/(?:scalar|simd)/synthetic)[_/](\d+)(.*)$", n)
        if m:
            key = m.group(1) + m.group(3)
            series.setdefault(key, []).append((int(m.group(2)), b["cpu_time"], rate(b, "voxels/s")))
    if series:
        lines.extend(["## Scaling with voxel count", "",
                      "Exponent k of cost ∝ voxels^k fitted over 10k–4M voxels (1.0 = linear).", "",
                      "| series | k |", "|---|---|"])
        for key, pts in sorted(series.items()):
            k = exponent([(n, t) for n, t, _ in pts])
            lines.append(f"| `{key}` | {k:.3f} |" if k is not None else f"| `{key}` | – |")
        lines.append("")
        data = os.path.splitext(out_png)[0] + ".dat"
        os.makedirs(os.path.dirname(out_png) or ".", exist_ok=True)
        with open(data, "w") as f:
            for i, (key, pts) in enumerate(sorted(series.items())):
                f.write(f"# {key}\n")
                for n, _, r in sorted(pts): f.write(f"{n} {r / 1e6 if r else 0}\n")
                f.write("\n\n")
        plots = ", ".join(f"'{data}' index {i} with linespoints title '{key}'" for i, key in enumerate(sorted(series)))
        script = (f"set terminal png size 900,500; set output '{out_png}'; set logscale x; "
                  "set xlabel 'voxels'; set ylabel 'M voxels/s (median)'; set key outside; set grid; "
                  f"plot {plots}")
        try:
            subprocess.run(["gnuplot", "-e", script], check=True)
            lines.extend([f"![throughput against voxel count]({os.path.relpath(out_png, os.path.dirname(out_md) or '.')})", ""])
        except (OSError, subprocess.CalledProcessError) as e:
            print(f"report: no plot ({e})", file=sys.stderr)
        os.remove(data)
    jobs = os.path.join(os.path.dirname(__file__), "JOBS.md")  # bench/jobs: the job-level table
    if os.path.exists(jobs):
        lines.extend(open(jobs).read().splitlines())
    # bench/startup --write keeps its own section (CLI start-up) in bench/startup.md.
    startup = os.path.join(os.path.dirname(__file__), "startup.md")
    if os.path.exists(startup):
        lines.extend(open(startup).read().splitlines())
    notes = os.path.join(os.path.dirname(__file__), "NOTES.md")
    if os.path.exists(notes):
        lines.extend(open(notes).read().splitlines())
    open(out_md, "w").write("\n".join(lines) + "\n")

if __name__ == "__main__":
    main(*sys.argv[1:4])
