// The gallery in a real browser: headless Chromium opens
// index.html from file:// over the golden sheets (copied from golden/expected,
// written by `cvrsplat gallery`) and over a `units` run on the test game
// folder (`--html`; skipped with a message when the folder is absent), and
// checks that every sprite's first frame is drawn on its canvas with
// non-background pixels at the pivot (in the 5x5 block around it), the pivot
// pixel being the sheet PNG's at the frame rectangle the TexturePacker JSON
// gives, that the filter narrows the list to the sheets that match and that
// the layer toggle draws the shadow.
//   node gallery_test.mjs --exe build/cvrsplat --golden golden/expected --smac DIR --work DIR
import fs from "node:fs";
import path from "node:path";
import { findChromium, parseArgs, run, runBrowserTest, skipOrFail } from "./cdp.mjs";

const opt = parseArgs();
const chromium = findChromium();
if (!chromium) skipOrFail("no chromium on PATH (Debian package chromium)");
const work = path.resolve(opt.work || "browser-work");
fs.rmSync(work, { recursive: true, force: true });
fs.mkdirSync(work, { recursive: true });

// Every sprite of every page: first frame, pivot pixel on the canvas and in the PNG.
const SPRITES = `(async () => {
  const G = window.cvrsplatGallery;
  await G.firstFrames();
  const pngPixel = async (file, x, y) => {
    const img = new Image();
    img.src = encodeURI(file);
    await img.decode();
    const c = new OffscreenCanvas(1, 1), g = c.getContext("2d");
    g.drawImage(img, x, y, 1, 1, 0, 0, 1, 1);
    return [...g.getImageData(0, 0, 1, 1).data];
  };
  const out = [];
  for (let p = 0; p < G.pages(); p++) {
    await G.page(p);
    for (const s of G.sprites()) {
      const g = s.canvas.getContext("2d");
      const px = [...g.getImageData(Math.floor(s.pivot.x + s.zoom / 2), Math.floor(s.pivot.y + s.zoom / 2), 1, 1).data];
      const f = s.cell;  // the frame: the pivot is at anchor - spriteSourceSize inside its rectangle
      const inFrame = s.anchor.x >= f.spriteSourceSize.x && s.anchor.x < f.spriteSourceSize.x + f.frame.w &&
                      s.anchor.y >= f.spriteSourceSize.y && s.anchor.y < f.spriteSourceSize.y + f.frame.h;
      const want = inFrame ? await pngPixel(s.image, f.frame.x + s.anchor.x - f.spriteSourceSize.x,
                                            f.frame.y + s.anchor.y - f.spriteSourceSize.y) : [0, 0, 0, 0];
      // Drawn pixels within 2 cell pixels of the pivot (a 5x5 block of cells).
      const r = 2 * s.zoom, near = g.getImageData(s.pivot.x - r, s.pivot.y - r, 2 * r + s.zoom, 2 * r + s.zoom).data;
      let drawnNear = 0;
      for (let i = 3; i < near.length; i += 4) drawnNear += near[i] > 0;
      out.push({ name: s.name, drawn: s.drawn, facing: s.facing, frame: s.frame, px, want, drawnNear,
                 w: s.canvas.width, h: s.canvas.height });
    }
  }
  return out;
})()`;

// LAYER: the layer whose pivot is checked. For units it is the composite, what the game draws
// (the unit over its shadow).
async function checkGallery(page, check, dir, expectSheets, filterWord, layer = "unit") {
  await page.open(path.join(dir, "index.html"));
  await page.eval(`(() => { const l = document.getElementById("layer"); l.value = ${JSON.stringify(layer)};
                   l.dispatchEvent(new Event("change")); })()`);
  const total = await page.eval("window.cvrsplatGallery.total()");
  check.ok(total === expectSheets, `${dir}: ${total} sheets in the gallery, expected ${expectSheets}`);
  const sprites = await page.eval(SPRITES);
  check.ok(sprites.length === total, `${dir}: ${sprites.length} sprites over all pages, expected ${total}`);
  for (const s of sprites) {
    const where = `${dir}: ${s.name}`;
    check.ok(s.drawn && s.frame === 0 && s.w > 0 && s.h > 0, `${where}: first frame not drawn`);
    // At the pivot itself a soldier can show background: its ground point lies between its feet
    // and its shadow (Infantry-Hand_Weapons at facing 0), so "at" is the 5x5 block around it.
    check.ok(s.drawnNear > 0, `${where}: only background around the pivot of the ${layer} layer`);
    if (s.px[3] === 0) console.log(`${where}: background at the pivot pixel itself, drawn pixels beside it`);
    check.ok(s.px.every((v, i) => v === s.want[i]), `${where}: pivot pixel ${s.px}, the PNG has ${s.want}`);
  }
  // The filter: typed into the box as a person would.
  await page.eval(`(() => { const f = document.getElementById("filter"); f.value = ${JSON.stringify(filterWord)};
                   f.dispatchEvent(new Event("input")); })()`);
  const shown = await page.eval("window.cvrsplatGallery.shown()");
  const matches = await page.eval(`(async () => { const G = window.cvrsplatGallery; let all = [];
    for (let p = 0; p < G.pages(); p++) { await G.page(p); all = all.concat(G.sprites()); }
    return all.map((s) => s.search); })()`);
  check.ok(shown > 0 && shown < total, `${dir}: filter "${filterWord}" shows ${shown} of ${total}`);
  check.ok(matches.length === shown && matches.every((m) => m.includes(filterWord.toLowerCase())),
           `${dir}: filter "${filterWord}" shows sheets that do not match`);
  const cards = await page.eval("document.querySelectorAll('#grid .card').length");
  check.ok(cards === Math.min(shown, 60), `${dir}: ${cards} cards on the page for ${shown} matches`);
  console.log(`${dir}: ${total} sheets drawn, filter "${filterWord}" -> ${shown}`);
  return sprites.length;
}

// --allow-file-access-from-files only lets the test read the canvas back (file:// images
// taint it otherwise); the page draws the same without it.
await runBrowserTest(chromium, ["--allow-file-access-from-files"], async (browser, check) => {
  const page = await browser.newPage();
  // 1. The golden sheets, as committed.
  const golden = path.join(work, "golden");
  fs.mkdirSync(golden);
  let n = 0;
  for (const f of fs.readdirSync(opt.golden))
    if (/\.(json|png)$/.test(f)) fs.copyFileSync(path.join(opt.golden, f), path.join(golden, f)), n += f.endsWith(".json");
  run(opt.exe, ["gallery", golden]);
  await checkGallery(page, check, golden, n, "cube");

  // 2. A units run on the game folder: ground and air, several armours, with layers.
  if (opt.smac && fs.existsSync(path.join(opt.smac, "alpha.txt"))) {
    const units = path.join(work, "units");
    run(opt.exe, ["units", "--smac", opt.smac, "-o", units, "--chassis", "Infantry,Speeder,Copter",
                  "--weapon", "Laser,Hand Weapons,Missile Launcher", "--armour", "No Armor,Synthmetal",
                  "--reactor", "Fission", "--composite", "--html", "--no-progress"]);
    const index = JSON.parse(fs.readFileSync(path.join(units, "index.json"), "utf8"));
    check.ok(index.failed === 0, `units: ${index.failed} designs failed`);
    await checkGallery(page, check, units, index.ok, "speeder", "composite");
    // The layer toggle: the composite draws the shadow too, so it has more drawn pixels.
    const drawn = await page.eval(`(async () => {
      const G = window.cvrsplatGallery, count = () => G.sprites().map((s) => {
        const d = s.canvas.getContext("2d").getImageData(0, 0, s.canvas.width, s.canvas.height).data;
        let n = 0; for (let i = 3; i < d.length; i += 4) n += d[i] > 0; return n; });
      const f = document.getElementById("filter"); f.value = ""; f.dispatchEvent(new Event("input"));
      const l = document.getElementById("layer"); l.value = "unit"; l.dispatchEvent(new Event("change"));
      await G.firstFrames(); const unit = count();
      l.value = "composite"; l.dispatchEvent(new Event("change"));
      await G.firstFrames(); return { unit, composite: count() }; })()`);
    check.ok(drawn.unit.length > 0 && drawn.unit.every((u, i) => drawn.composite[i] > u),
             `units: the composite layer does not add the shadow (${drawn.unit} vs ${drawn.composite})`);
    if (opt.screenshot) await page.screenshot(opt.screenshot);
  } else {
    console.log(`SKIP (part): no game folder at ${opt.smac}: the units gallery is not tested`);
  }
});
