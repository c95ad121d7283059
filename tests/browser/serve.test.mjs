// End-to-end test of `hpopt serve` in a real browser: Debian's headless
// Chromium driven by playwright-core (no browser download).
//
//   HPOPT_CLI=target/release/hpopt node --test tests/browser/serve.test.mjs
//
// Run from anywhere; paths resolve from the repository root. CHROMIUM
// overrides /usr/bin/chromium. The screenshots go to $HPOPT_SCREENSHOTS
// (default: a temporary folder, printed).
import { test, before, after } from "node:test";
import assert from "node:assert/strict";
import { spawn, execFileSync } from "node:child_process";
import { mkdtempSync, readFileSync, mkdirSync, existsSync } from "node:fs";
import { tmpdir } from "node:os";
import { join, resolve, dirname } from "node:path";
import { fileURLToPath } from "node:url";
import { chromium } from "playwright-core";

const ROOT = resolve(dirname(fileURLToPath(import.meta.url)), "..", "..");
const CLI = resolve(ROOT, process.env.HPOPT_CLI || "target/release/hpopt");
const TMP = mkdtempSync(join(tmpdir(), "hpopt-serve-"));
const SHOTS = process.env.HPOPT_SCREENSHOTS || TMP;
mkdirSync(SHOTS, { recursive: true });
// Printed digits: the page's value tables print 6 decimals.
const DIGITS = 6;

let browser;
const servers = [];

/** Starts `hpopt serve CONFIG --port 0` and resolves to its printed URL. */
function serve(config, out) {
  return new Promise((res, rej) => {
    const p = spawn(CLI, ["serve", config, "--port", "0", "--out", out], { cwd: ROOT });
    servers.push(p);
    let text = "";
    p.stdout.on("data", d => {
      text += d;
      const m = text.match(/http:\/\/[^ ]+\//);
      if (m) res(m[0]);
    });
    p.stderr.on("data", d => { text += d; });
    p.on("exit", code => rej(new Error(`hpopt serve exited ${code}: ${text}`)));
  });
}

async function open(url) {
  const page = await browser.newPage({ viewport: { width: 1300, height: 1000 } });
  const errors = [];
  page.on("pageerror", e => errors.push(e.message));
  await page.goto(url);
  await page.waitForSelector("body[data-ready='1']", { timeout: 20000 });
  return { page, errors };
}

/** Parses a CSV written by hpopt into {header: [values]}. */
function csv(path) {
  const [head, ...rows] = readFileSync(path, "utf8").trim().split("\n");
  const cols = head.split(",");
  const out = Object.fromEntries(cols.map(c => [c, []]));
  for (const r of rows) r.split(",").forEach((v, i) => out[cols[i]].push(Number(v)));
  return out;
}

function median(xs) {
  const s = xs.slice().sort((a, b) => a - b);
  return s.length % 2 ? s[(s.length - 1) / 2] : (s[s.length / 2 - 1] + s[s.length / 2]) / 2;
}

before(async () => {
  browser = await chromium.launch({
    executablePath: process.env.CHROMIUM || "/usr/bin/chromium",
    args: ["--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
      "--disable-background-networking", "--disable-component-update", "--disable-sync"],
  });
});

after(async () => {
  if (browser) await browser.close();
  for (const p of servers) p.kill();
});

test("drag A5 up 5 mm: the page's camber curve is the library's sweep of the moved geometry", async () => {
  const out = join(TMP, "min_camber_saved");
  const url = await serve("configs/min_camber.toml", out);
  const { page, errors } = await open(url);
  assert.match(await page.textContent("#title"), /five-link/);
  // The five-link is in the Adams frame (x rearward): its front view is seen from behind.
  assert.match(await page.textContent("figure:has(#view-front) figcaption"), /Front view, from behind, looking forward/);
  // Every movable point is a handle in each of the three views.
  const movable = await page.evaluate(() => window.hpopt.model.points.filter(p => p.movable).length);
  assert.equal(movable, 12);
  for (const v of ["front", "side", "top"]) {
    assert.equal(await page.locator(`#view-${v} .handle:not(.fixed)`).count(), movable);
  }
  const z0 = await page.evaluate(() => window.hpopt.model.points.find(p => p.name === "A5").xyz[2]);
  const before = await page.evaluate(() => window.hpopt.current.curves.camber_deg.slice());

  // Drag A5 in the front view, 5 mm up, in 25 pointer moves.
  const scale = await page.evaluate(() => window.hpopt.scale);
  const box = await page.locator("#view-front .handle[data-point='A5'] circle").boundingBox();
  const x = box.x + box.width / 2, y = box.y + box.height / 2;
  await page.mouse.move(x, y);
  await page.mouse.down();
  const steps = 25;
  for (let k = 1; k <= steps; k++) {
    await page.mouse.move(x, y - (5 * scale * k) / steps);
    await page.waitForTimeout(16);
  }
  await page.mouse.up();
  await page.waitForFunction(() => !document.querySelector("#status").classList.contains("error"));
  await page.evaluate(() => new Promise(r => { const w = () => window.hpopt.current.points.A5[2] === window.hpopt.design.A5?.[2] ? r() : setTimeout(w, 10); w(); }));
  await page.waitForTimeout(300);
  const a5 = await page.evaluate(() => window.hpopt.current.points.A5);
  assert.ok(Math.abs(a5[2] - z0 - 5) < 0.011, `A5.z moved ${a5[2] - z0} mm, not 5`);
  const base = await page.evaluate(() => window.hpopt.model.points.find(p => p.name === "A5").xyz);
  assert.equal(a5[0], base[0], "a vertical drag in the front view leaves x");
  assert.equal(a5[1], base[1], "a vertical drag in the front view leaves y");

  // The camber values as the page prints them.
  await page.click("#plot-camber_deg summary");
  // The table is drawn by the details' toggle event, which fires after the click.
  await page.waitForFunction(() => document.querySelectorAll("#plot-camber_deg table.values tr").length > 1);
  const printed = await page.$$eval("#plot-camber_deg table.values tr", rows =>
    rows.slice(1).map(r => [...r.children].map(c => c.textContent)));
  assert.equal(printed.length, 201);

  // Save, then the CLI's sweep of the saved geometry.
  await page.click("#save");
  await page.waitForFunction(() => window.hpopt.saved !== null);
  assert.match(await page.textContent("#status"), /saved geometry\.toml and study\.toml/);
  const saved = join(out, "geometry.toml");
  const sweepOut = join(TMP, "moved_sweep");
  execFileSync(CLI, ["sweep", saved, "--out", sweepOut], { cwd: ROOT });
  const lib = csv(join(sweepOut, "sweep.csv"));
  assert.equal(lib.travel_mm.length, 201);
  let changed = 0;
  printed.forEach(([t, c], i) => {
    assert.equal(t, lib.travel_mm[i].toFixed(DIGITS), `travel at step ${i}`);
    assert.equal(c, lib.camber_deg[i].toFixed(DIGITS), `camber at travel ${t}`);
    if (Math.abs(before[i] - lib.camber_deg[i]) > 1e-3) changed++;
  });
  assert.ok(changed > 100, `moving A5 by 5 mm changes camber at most steps (${changed})`);
  // The saved geometry's A5 is the dragged one.
  assert.match(readFileSync(saved, "utf8"), new RegExp(`A5[^\\n]*${a5[2]}`));

  // The other target: camber RMS over the geometry's sweep, as `hpopt
  // relocate` of the five-link evaluates the same move.
  await page.selectOption("#targetChoice", "1");
  await page.waitForFunction(() => window.hpopt.current.target && window.hpopt.current.target.name.startsWith("camber RMS"));
  const rms = await page.textContent("#targetValue");
  const relocated = join(TMP, "relocated");
  execFileSync(CLI, ["relocate", "configs/five_link.toml", "--move", `A5.z=+${a5[2] - z0}`, "--out", relocated], { cwd: ROOT });
  const rs = JSON.parse(readFileSync(join(relocated, "summary.json"), "utf8"));
  const cand = rs.objective.relocated ?? rs.objective.optimum;
  assert.equal(rms, cand.toFixed(DIGITS), "camber RMS of the moved five-link");

  // Latency: pointer event to redrawn curves, every update of the drag.
  const lat = await page.evaluate(() => window.hpopt.latencies);
  assert.ok(lat.length >= 5, `the drag redrew ${lat.length} times`);
  const med = median(lat);
  const parts = await page.evaluate(() => window.hpopt.breakdown);
  const [wait, trip, redraw] = [0, 1, 2].map(k => median(parts.map(p => p[k])));
  console.log(`# of which (medians): waiting to be sent ${wait.toFixed(2)} ms, server round trip ${trip.toFixed(2)} ms, redraw ${redraw.toFixed(2)} ms`);
  console.log(`# serve latency, pointer event to redrawn curves: median ${med.toFixed(2)} ms over ${lat.length} updates (max ${Math.max(...lat).toFixed(2)} ms)`);
  console.log(`# target: median ≤ 16 ms (one frame): ${med <= 16 ? "met" : "NOT met"} on this run`);
  // The target is reported, not asserted (a timed test on a shared 2-core
  // machine fails by the hour); this bound catches stale work queueing up,
  // which would grow the latency with every pointer move.
  assert.ok(med <= 40, `median latency ${med.toFixed(2)} ms: drags are queueing`);
  await page.screenshot({ path: join(SHOTS, "serve_min_camber.png"), fullPage: true });
  console.log(`# screenshot: ${join(SHOTS, "serve_min_camber.png")}`);
  assert.deepEqual(errors, []);
  await page.close();
});

test("Optimise on a5_b5_relocation gives the committed optimum", async () => {
  const url = await serve("configs/a5_b5_relocation.toml", join(TMP, "a5_b5_saved"));
  const { page, errors } = await open(url);
  await page.click("#optimise");
  await page.waitForFunction(() => window.hpopt.optimum !== null, null, { timeout: 60000 });
  const r = await page.evaluate(() => window.hpopt.optimum);
  const summary = JSON.parse(readFileSync(join(ROOT, "results/a5_b5_relocation/summary.json"), "utf8"));
  assert.equal(r.status, summary.status);
  assert.equal(r.optimum.objective.toFixed(DIGITS), summary.objective.optimum.toFixed(DIGITS));
  assert.equal(r.baseline_objective.toFixed(DIGITS), summary.objective.baseline.toFixed(DIGITS));
  for (const v of summary.variables) {
    const [name, axis] = v.coordinate.split(".");
    const got = r.optimum.points[name]["xyz".indexOf(axis)];
    assert.equal(got.toFixed(3), v.optimum.toFixed(3), v.coordinate);
  }
  assert.ok(r.iterates.length >= 2, `${r.iterates.length} iterates animated`);
  // The page shows the optimum: status line, design and target.
  assert.match(await page.textContent("#status"), new RegExp(`objective ${summary.objective.optimum.toFixed(DIGITS)}`));
  const shown = await page.evaluate(() => window.hpopt.current.points.A5[2]);
  assert.equal(shown, r.optimum.points.A5[2]);
  // Undo returns to the baseline.
  await page.click("#undo");
  await page.waitForFunction(() => Object.keys(window.hpopt.design).length === 0 && window.hpopt.current.points.A5[2] === window.hpopt.model.points.find(p => p.name === "A5").xyz[2]);
  await page.screenshot({ path: join(SHOTS, "serve_a5_b5_optimised.png"), fullPage: true });
  assert.deepEqual(errors, []);
  await page.close();
});

test("a page of another origin cannot call the server", async () => {
  const url = await serve("configs/five_link.toml", join(TMP, "five_link_saved"));
  const { page } = await open(url);
  // The browser's own fetch from another origin: refused by the server (403).
  const other = await browser.newPage();
  await other.goto("data:text/html,<p>elsewhere</p>");
  const answer = await other.evaluate(async u => {
    try {
      const r = await fetch(u + "api/save", { method: "POST", headers: { "Content-Type": "text/plain" }, body: "{}" });
      return "status " + r.status;
    } catch (e) { return "blocked: " + e.message; }
  }, url);
  assert.ok(!answer.startsWith("status 2"), answer);
  assert.ok(!existsSync(join(TMP, "five_link_saved")), "the foreign page's Save was refused");
  // Said directly: the server refuses a foreign Origin and a foreign Host.
  const r = await fetch(url + "api/model", { headers: { Origin: "http://evil.example" } });
  assert.equal(r.status, 403);
  assert.match((await r.json()).error, /another origin/);
  // A bad request is an error on the page, and the server keeps serving.
  await page.fill("#cz", "");
  await page.selectOption("#point", "A5");
  await page.fill("#cz", "1e6");
  await page.dispatchEvent("#cz", "change");
  await page.waitForFunction(() => document.querySelector("#status").classList.contains("error"));
  assert.match(await page.textContent("#status"), /A5/);
  const ok = await fetch(url + "api/model");
  assert.equal(ok.status, 200);
  await page.close();
  await other.close();
});
