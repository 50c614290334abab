// A headless Chromium driven over its DevTools protocol on a pipe
// (--remote-debugging-pipe: commands on fd 3, replies and events on fd 4,
// each message JSON ended by a NUL byte), so no WebSocket client or port is
// needed. Shared by the browser tests in this folder.
import { spawn, spawnSync } from "node:child_process";
import fs from "node:fs";
import os from "node:os";
import path from "node:path";
import { pathToFileURL } from "node:url";

// Exit code ctest reads as "skipped" (SKIP_RETURN_CODE in tests/CMakeLists.txt).
export const SKIP = 77;

// Skips (exit 77) with WHY, or fails when CI is set: CI must run every test.
export function skipOrFail(why) {
  if (process.env.CI) {
    console.error(`FAIL: ${why} (CI is set, so this is an error; .ci/setup installs it)`);
    process.exit(1);
  }
  console.log(`SKIP: ${why}`);
  process.exit(SKIP);
}

export function findChromium() {
  const names = process.env.CHROMIUM ? [process.env.CHROMIUM] : ["chromium", "chromium-browser", "google-chrome"];
  for (const n of names) {
    const r = spawnSync("sh", ["-c", `command -v "${n}"`], { encoding: "utf8" });
    if (r.status === 0 && r.stdout.trim()) return r.stdout.trim();
  }
  return null;
}

export async function launch(binary, extraArgs = []) {
  const profile = fs.mkdtempSync(path.join(os.tmpdir(), "cvrsplat-chromium-"));
  const args = ["--headless", "--remote-debugging-pipe", `--user-data-dir=${profile}`, "--no-first-run",
    "--no-default-browser-check", "--disable-gpu", "--disable-extensions", "--mute-audio",
    "--disable-background-networking", "--disable-component-update", "--disable-sync", ...extraArgs];
  if (process.getuid && process.getuid() === 0) args.push("--no-sandbox");  // the sandbox refuses root
  const proc = spawn(binary, [...args, "about:blank"], { stdio: ["ignore", "ignore", "pipe", "pipe", "pipe"] });
  let stderr = "";
  proc.stderr.on("data", (d) => { stderr = (stderr + d).slice(-4000); });
  const toChrome = proc.stdio[3], fromChrome = proc.stdio[4];
  let nextId = 1, buffer = "";
  const waiting = new Map(), listeners = [];
  fromChrome.on("data", (chunk) => {
    buffer += chunk.toString("utf8");
    let end;
    while ((end = buffer.indexOf("\0")) >= 0) {
      const msg = JSON.parse(buffer.slice(0, end));
      buffer = buffer.slice(end + 1);
      if (msg.id && waiting.has(msg.id)) {
        const { ok, fail, method } = waiting.get(msg.id);
        waiting.delete(msg.id);
        if (msg.error) fail(new Error(`${method}: ${msg.error.message}`));
        else ok(msg.result);
      } else if (msg.method) {
        for (const l of listeners.slice()) l(msg);
      }
    }
  });
  const exited = new Promise((ok) => proc.on("exit", (code) => {
    for (const { fail, method } of waiting.values()) fail(new Error(`${method}: chromium exited (${code}): ${stderr}`));
    waiting.clear();
    ok(code);
  }));
  function send(method, params = {}, sessionId) {
    const id = nextId++;
    return new Promise((ok, fail) => {
      waiting.set(id, { ok, fail, method });
      toChrome.write(JSON.stringify({ id, method, params, ...(sessionId ? { sessionId } : {}) }) + "\0");
    });
  }
  function once(method, sessionId, timeoutMs = 60000) {
    return new Promise((ok, fail) => {
      const timer = setTimeout(() => fail(new Error(`timed out waiting for ${method}`)), timeoutMs);
      const l = (msg) => {
        if (msg.method !== method || (sessionId && msg.sessionId !== sessionId)) return;
        listeners.splice(listeners.indexOf(l), 1);
        clearTimeout(timer);
        ok(msg.params);
      };
      listeners.push(l);
    });
  }
  const consoleLines = [];
  // A new tab, attached in flat mode; open(file) loads a page and waits for its load event.
  async function newPage() {
    const { targetId } = await send("Target.createTarget", { url: "about:blank" });
    const { sessionId } = await send("Target.attachToTarget", { targetId, flatten: true });
    listeners.push((msg) => {
      if (msg.sessionId !== sessionId) return;
      if (msg.method === "Runtime.exceptionThrown")
        consoleLines.push("exception: " + (msg.params.exceptionDetails.exception?.description ||
                                             msg.params.exceptionDetails.text));
      if (msg.method === "Runtime.consoleAPICalled")
        consoleLines.push(msg.params.type + ": " + msg.params.args.map((a) => a.value ?? a.description).join(" "));
    });
    await send("Page.enable", {}, sessionId);
    await send("Runtime.enable", {}, sessionId);
    return {
      async open(file) {
        const loaded = once("Page.loadEventFired", sessionId);
        const r = await send("Page.navigate", { url: pathToFileURL(file).href }, sessionId);
        if (r.errorText) throw new Error(`cannot open ${file}: ${r.errorText}`);
        await loaded;
      },
      // The value of EXPRESSION (awaited when it is a promise); page exceptions become errors.
      async eval(expression) {
        const r = await send("Runtime.evaluate", { expression, awaitPromise: true, returnByValue: true }, sessionId);
        if (r.exceptionDetails)
          throw new Error(`${expression.slice(0, 80)}…: ${r.exceptionDetails.exception?.description ||
                          r.exceptionDetails.text}`);
        return r.result.value;
      },
      async screenshot(file) {
        const { data } = await send("Page.captureScreenshot", { format: "png" }, sessionId);
        fs.writeFileSync(file, Buffer.from(data, "base64"));
      },
    };
  }
  async function close() {
    try { await Promise.race([send("Browser.close"), new Promise((ok) => setTimeout(ok, 5000))]); } catch { /* gone */ }
    const t = setTimeout(() => proc.kill("SIGKILL"), 5000);
    await exited;
    clearTimeout(t);
    fs.rmSync(profile, { recursive: true, force: true });
  }
  return { newPage, close, consoleLines };
}

// Counts checks and prints the closing line ctest's log and the CI read: "N passed, N failed".
export class Checks {
  constructor() { this.passed = 0; this.failed = 0; }
  ok(cond, what) {
    if (cond) this.passed++;
    else { this.failed++; console.error(`FAIL: ${what}`); }
    return cond;
  }
  finish() {
    console.log(`${this.passed} passed, ${this.failed} failed`);
    process.exit(this.failed ? 1 : 0);
  }
}

export function run(cmd, args) {
  const r = spawnSync(cmd, args, { encoding: "utf8", maxBuffer: 64 << 20 });
  if (r.status !== 0) throw new Error(`${cmd} ${args.join(" ")} exited ${r.status}: ${r.stderr}`);
  return r;
}

// --name value pairs of the command line.
export function parseArgs(argv = process.argv.slice(2)) {
  const opt = {};
  for (let i = 0; i + 1 < argv.length; i += 2) opt[argv[i].replace(/^--/, "")] = argv[i + 1];
  return opt;
}

// Runs BODY(browser, check) in a fresh headless Chromium (EXTRA_ARGS added to its
// command line); any exception and any error the pages logged fail the test; then
// the closing line and the exit code.
export async function runBrowserTest(binary, extraArgs, body) {
  const check = new Checks();
  const browser = await launch(binary, extraArgs);
  try {
    await body(browser, check);
    for (const l of browser.consoleLines)
      check.ok(!l.startsWith("exception") && !l.startsWith("error"), `page said ${l}`);
  } catch (e) {
    check.ok(false, e.stack || String(e));
  } finally {
    await browser.close();
  }
  check.finish();
}
