// Aseprite's frame tags, as Phaser 3 reads them: a sheet of the
// golden turret (8 facings x 8 frames) written with `--meta aseprite` is
// loaded in headless Chromium by Phaser's `load.aseprite`, and
// `anims.createFromAseprite` must give 8 animations, one per facing, each
// with the 8 frames of its meta.frameTags range in order, every frame the
// JSON's rectangle, pivot and duration, and a sprite that plays. The same
// sheet in the default TexturePacker hash gives animations of 0 frames
// (Phaser looks frames up by index), which the test also shows, so it can
// tell the two apart. Phaser is the npm package in node_modules here
// (.ci/setup: npm ci); nothing is fetched at run time.
//   node phaser_test.mjs --exe build/cvrsplat --model golden/inputs/turret.cvr --work DIR
import fs from "node:fs";
import path from "node:path";
import { fileURLToPath, pathToFileURL } from "node:url";
import { findChromium, parseArgs, run, runBrowserTest, skipOrFail } from "./cdp.mjs";

const here = path.dirname(fileURLToPath(import.meta.url));
const opt = parseArgs();
const chromium = findChromium();
if (!chromium) skipOrFail("no chromium on PATH (Debian package chromium)");
const phaser = path.join(here, "node_modules", "phaser", "dist", "phaser.min.js");
if (!fs.existsSync(phaser)) skipOrFail(`no Phaser at ${phaser} (run npm ci in tests/browser)`);
const work = path.resolve(opt.work || "phaser-work");
fs.rmSync(work, { recursive: true, force: true });

// A page that loads NAME.png + NAME.json with load.aseprite and reports what Phaser made.
function page(dir, name) {
  const file = path.join(dir, "phaser.html");
  fs.writeFileSync(file, `<!doctype html><meta charset="utf-8"><body>
<script src="${pathToFileURL(phaser).href}"></script>
<script>
window.result = new Promise((done) => {
  new Phaser.Game({ type: Phaser.CANVAS, width: 256, height: 256, banner: false, audio: { noAudio: true },
    scene: {
      preload() {
        this.load.on("loaderror", (f) => done({ error: "cannot load " + f.src }));
        this.load.aseprite("unit", ${JSON.stringify(name + ".png")}, ${JSON.stringify(name + ".json")});
      },
      create() {
        const anims = this.anims.createFromAseprite("unit");
        const sprite = this.add.sprite(128, 128, "unit");
        const playable = anims.find((a) => a.frames.length > 1);
        if (playable) sprite.play(playable.key);
        setTimeout(() => done({
          textureFrames: this.textures.get("unit").getFrameNames().length,
          anims: anims.map((a) => ({ key: a.key, duration: a.duration, frames: a.frames.map((f) => ({
            name: f.textureFrame, x: f.frame.cutX, y: f.frame.cutY, w: f.frame.cutWidth, h: f.frame.cutHeight,
            pivotX: f.frame.pivotX, pivotY: f.frame.pivotY, duration: f.duration })) })),
          playing: sprite.anims.isPlaying, at: sprite.anims.currentFrame ? sprite.anims.currentFrame.textureFrame : null,
        }), 350);
      },
    } });
});
</script>`);
  return file;
}

// --allow-file-access-from-files: Phaser's loader reads the JSON by XHR, which file:// forbids otherwise.
await runBrowserTest(chromium, ["--allow-file-access-from-files"], async (browser, check) => {
  const tab = await browser.newPage();
  const name = path.basename(opt.model, ".cvr");
  for (const meta of ["aseprite", "hash"]) {
    const dir = path.join(work, meta);
    run(opt.exe, ["sheet", opt.model, "-o", dir, "--meta", meta, "--no-progress"]);
    const json = JSON.parse(fs.readFileSync(path.join(dir, name + ".json"), "utf8"));
    await tab.open(page(dir, name));
    const got = await tab.eval("window.result");
    if (!check.ok(!got.error, `${meta}: ${got.error}`)) continue;
    const tags = json.meta.frameTags;
    check.ok(got.anims.length === 8 && tags.length === 8, `${meta}: ${got.anims.length} animations, expected 8`);
    if (meta === "hash") {
      // Phaser looks up frame i of a tag as the frame named i: the hash's names are not.
      check.ok(got.anims.every((a) => a.frames.length === 0), `${meta}: expected animations of 0 frames`);
      console.log(`${meta}: ${got.anims.length} animations of ${got.anims.map((a) => a.frames.length)} frames (as expected)`);
      continue;
    }
    const frames = json.frames;
    got.anims.forEach((a, k) => {
      const t = tags[k];
      check.ok(a.key === t.name, `${meta}: animation ${k} is ${a.key}, expected ${t.name}`);
      check.ok(a.frames.length === t.to - t.from + 1 && a.frames.length === 8,
               `${meta}: ${a.key} has ${a.frames.length} frames, expected ${t.to - t.from + 1}`);
      a.frames.forEach((f, i) => {
        const j = frames[t.from + i], where = `${meta}: ${a.key} frame ${i}`;
        check.ok(f.name === String(t.from + i) && j.filename === f.name, `${where}: texture frame ${f.name}`);
        check.ok(f.x === j.frame.x && f.y === j.frame.y && f.w === j.frame.w && f.h === j.frame.h,
                 `${where}: rectangle ${[f.x, f.y, f.w, f.h]}, the JSON says ${JSON.stringify(j.frame)}`);
        check.ok(Math.abs(f.pivotX - j.pivot.x) < 1e-9 && Math.abs(f.pivotY - j.pivot.y) < 1e-9,
                 `${where}: pivot ${f.pivotX},${f.pivotY}, the JSON says ${JSON.stringify(j.pivot)}`);
        check.ok(f.duration === j.duration && j.duration > 0, `${where}: duration ${f.duration}`);
      });
      check.ok(a.duration === a.frames.length * frames[0].duration, `${meta}: ${a.key} lasts ${a.duration} ms`);
    });
    check.ok(got.textureFrames === frames.length, `${meta}: ${got.textureFrames} texture frames`);
    check.ok(got.playing && got.at !== null, `${meta}: the sprite does not play`);
    console.log(`${meta}: ${got.anims.length} animations of ${got.anims.map((a) => a.frames.length)} frames, ` +
                `sprite playing at frame ${got.at}`);
  }
});
