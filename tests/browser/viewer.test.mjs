#!/usr/bin/env node
// End-to-end test of the viewer in headless Chromium: `armkin serve --port 0`, then the page is
// driven like a user would and every number it shows is compared with `armkin fk` / `armkin ik`.
//   node tests/browser/viewer.test.mjs path/to/armkin [screenshot.png]
// Exit 0 pass, 1 fail, 77 skip (no Chromium: Debian's chromium package, or $ARMKIN_CHROMIUM).
// Needs playwright-core from viewer/node_modules (viewer/setup.sh runs npm ci there).
import { execFileSync } from 'node:child_process';
import { existsSync, mkdtempSync, readFileSync, rmSync } from 'node:fs';
import { tmpdir } from 'node:os';
import path from 'node:path';
import { inflateSync } from 'node:zlib';
import { check, chromiumOrExit, failureCount, launch, startServer } from './common.mjs';

const armkin = process.argv[2];
const work = mkdtempSync(path.join(tmpdir(), 'armkin-browser-'));
const screenshotPath = process.argv[3] || path.join(work, 'viewer.png');

let server = null;
let browser = null;

async function finish(code) {
  if (browser) await browser.close().catch(() => {});
  if (server && server.exitCode === null) server.kill('SIGKILL');
  rmSync(work, { recursive: true, force: true });
  process.exit(code);
}

async function fail(what) {
  console.log(`not ok - ${what}`);
  await finish(1);
}

const watchdog = setTimeout(() => { fail('the test took longer than 230 s'); }, 230_000);

if (!armkin || !existsSync(armkin)) await fail(`usage: viewer.test.mjs ARMKIN_BINARY (got '${armkin}')`);
const chromium = await chromiumOrExit();

/** `armkin ARGS --json` parsed (ik exits 1 for no solution: its JSON still counts). */
function armkinJson(...args) {
  try {
    return JSON.parse(execFileSync(armkin, [...args, '--json'], { encoding: 'utf8', stdio: ['ignore', 'pipe', 'ignore'] }));
  } catch (e) {
    if (e.stdout) return JSON.parse(e.stdout);
    throw e;
  }
}

/** The page's way of showing a number (panels.js fmt). */
const fmt = (v, d) => { const t = v.toFixed(d); return /^-0\.?0*$/.test(t) ? t.slice(1) : t; };

/** RGB(A) pixels of an 8-bit PNG (colour types 2 and 6), enough for a screenshot. */
function decodePng(buffer) {
  let at = 8;
  let width = 0, height = 0, channels = 0;
  const data = [];
  while (at < buffer.length) {
    const length = buffer.readUInt32BE(at);
    const type = buffer.toString('latin1', at + 4, at + 8);
    const body = buffer.subarray(at + 8, at + 8 + length);
    if (type === 'IHDR') {
      width = body.readUInt32BE(0);
      height = body.readUInt32BE(4);
      if (body[8] !== 8 || (body[9] !== 2 && body[9] !== 6)) throw new Error(`PNG type ${body[9]}/${body[8]} not handled`);
      channels = body[9] === 6 ? 4 : 3;
    } else if (type === 'IDAT') data.push(body);
    at += 12 + length;
  }
  const raw = inflateSync(Buffer.concat(data));
  const stride = width * channels;
  const pixels = Buffer.alloc(stride * height);
  for (let y = 0; y < height; ++y) {
    const filter = raw[y * (stride + 1)];
    for (let x = 0; x < stride; ++x) {
      const v = raw[y * (stride + 1) + 1 + x];
      const a = x >= channels ? pixels[y * stride + x - channels] : 0;
      const b = y > 0 ? pixels[(y - 1) * stride + x] : 0;
      const c = x >= channels && y > 0 ? pixels[(y - 1) * stride + x - channels] : 0;
      const p = a + b - c;
      const pa = Math.abs(p - a), pb = Math.abs(p - b), pc = Math.abs(p - c);
      const paeth = pa <= pb && pa <= pc ? a : pb <= pc ? b : c;
      const predictor = [0, a, b, (a + b) >> 1, paeth][filter];
      pixels[y * stride + x] = (v + predictor) & 0xff;
    }
  }
  return { width, height, channels, pixels };
}

// --- the server -----------------------------------------------------------------------------
let started;
try {
  started = await startServer(armkin, []);
} catch (e) {
  await fail(e.message);
}
server = started.proc;
const url = started.url;
const serverErr = () => started.stderr();
if (!/^http:\/\/127\.0\.0\.1:\d+\/$/.test(url)) await fail(`armkin serve printed '${url}' first; stderr: ${serverErr()}`);
check(true, `armkin serve listens at ${url}`);

// --- the page -------------------------------------------------------------------------------
browser = await launch(chromium);
const context = await browser.newContext({ viewport: { width: 1400, height: 860 }, acceptDownloads: true });
const page = await context.newPage();
const pageErrors = [];
page.on('pageerror', (e) => pageErrors.push(e.message));
page.on('requestfailed', (r) => pageErrors.push(`request failed: ${r.url()}`));
await page.goto(url);
await page.waitForFunction(() => document.body.dataset.ready, null, { timeout: 120_000 });  // a loaded machine is slow
check(await page.evaluate(() => document.body.dataset.ready) === 'true', 'the page loads the model and draws it',
  await page.textContent('#status'));
check(await page.locator('#canvas-host canvas').count() === 1 && await page.locator('#view-message').isHidden(),
  'the 3D view started (WebGL canvas, no fallback message)', await page.textContent('#view-message'));
check(await page.textContent('#model-name') === 'rrp', 'the header names the model');

const readout = async () => Promise.all(['x', 'y', 'z', 'roll', 'pitch', 'yaw'].map((a) => page.textContent(`#pose-${a}`)));
const jointBoxes = async () => Promise.all([0, 1, 2].map((i) => page.inputValue(`#joint-${i}-value`)));
const counter = (name) => page.evaluate((n) => Number(document.body.dataset[n] || 0), name);
async function settle(name, before) {
  await page.waitForFunction(([n, b]) => Number(document.body.dataset[n] || 0) > b, [name, before], { timeout: 10_000 });
  await page.waitForTimeout(150);  // a last queued request, if any
}
function expectPose(shown, fk, what) {
  const expected = [...fk.position.map((v) => fmt(v, 3)), ...fk.rpy.map((v) => fmt(v, 3))];
  check(JSON.stringify(shown) === JSON.stringify(expected), what, `page ${shown} vs armkin fk ${expected}`);
}

// Moving a slider with the mouse: the readout is what `armkin fk` says for the slider values.
{
  const before = await counter('fkDone');
  const box = await page.locator('#joint-0-range').boundingBox();
  await page.mouse.move(box.x + box.width / 2, box.y + box.height / 2);
  await page.mouse.down();
  await page.mouse.move(box.x + box.width * 0.8, box.y + box.height / 2, { steps: 8 });
  await page.mouse.up();
  await settle('fkDone', before);
  const q = await Promise.all([0, 1, 2].map((i) => page.inputValue(`#joint-${i}-range`)));
  check(Number(q[0]) > 60, `dragging the theta1 slider moves it (to ${Number(q[0]).toFixed(3)} deg)`);
  expectPose(await readout(), armkinJson('fk', ...q), 'after a slider drag, the tool pose readout equals armkin fk');
}

// Typed joint values: the seed's Question 1 configuration.
{
  for (const [i, v] of [[0, '130'], [1, '10'], [2, '20']]) {
    const before = await counter('fkDone');
    await page.fill(`#joint-${i}-value`, v);
    await page.press(`#joint-${i}-value`, 'Enter');
    await settle('fkDone', before);
  }
  expectPose(await readout(), armkinJson('fk', '130', '10', '20'), 'typed joints 130 10 20: the readout equals armkin fk');
  await page.click('#record');
}

// IK: a typed target moves the joints to armkin ik's preferred solution.
async function solve(x, y, z) {
  await page.fill('#ik-x', x);
  await page.fill('#ik-y', y);
  await page.fill('#ik-z', z);
  const before = await counter('ikDone');
  await page.click('#ik-solve');
  await settle('ikDone', before);
}
{
  await solve('68.4', '12.0', '703.9');
  const ik = armkinJson('ik', '--all', '68.4', '12.0', '703.9');
  const expected = ik.solutions[0].q.map((v) => fmt(v, 3));
  const shown = await jointBoxes();
  check(JSON.stringify(shown) === JSON.stringify(expected), 'an IK target moves the joints to armkin ik\'s answer',
    `page ${shown} vs armkin ik ${expected}`);
  const position = (await readout()).slice(0, 3);
  check(JSON.stringify(position) === JSON.stringify(['68.400', '12.000', '703.900']),
    'the tool is then at the target', `readout ${position}`);
  check(await page.getAttribute('#ik-message', 'data-status') === 'solved', 'the IK message says solved',
    await page.textContent('#ik-message'));
  check(await page.locator('#ik-solutions li').count() === ik.solutions.length,
    `every solution is listed (${ik.solutions.length})`);
  await page.click('#record');
}

// Unreachable: said in words; the arm stays where it was.
{
  const jointsBefore = await jointBoxes();
  await solve('2000', '0', '0');
  const ik = armkinJson('ik', '2000', '0', '0');
  const message = await page.textContent('#ik-message');
  check(await page.getAttribute('#ik-message', 'data-status') === 'unreachable' && /Unreachable/.test(message) &&
    message.includes(`${fmt(ik.distance_outside, 1)} mm outside`), 'an unreachable target shows its message', message);
  check(JSON.stringify(await jointBoxes()) === JSON.stringify(jointsBefore), 'the arm stays where it was');
  await solve('0', '0', '800');
  check(await page.getAttribute('#ik-message', 'data-status') === 'singular' &&
    /singular/.test(await page.textContent('#ik-message')), 'a target on the base axis is said to be singular');
}

// Record: the table and its CSV hold the recorded joints and poses.
{
  check(await page.locator('#record-table tbody tr').count() === 2, 'two recorded rows in the table');
  const [download] = await Promise.all([page.waitForEvent('download'), page.click('#download-csv')]);
  const csv = readFileSync(await download.path(), 'utf8').trim().split('\n');
  const fk = armkinJson('fk', '130', '10', '20');
  const first = csv[2]?.split(',').map(Number) ?? [];
  check(csv[1] === 'theta1,theta2,d,x,y,z,roll,pitch,yaw' && csv.length === 4 &&
    Math.abs(first[3] - fk.position[0]) < 1e-9 && Math.abs(first[5] - fk.position[2]) < 1e-9,
  'the CSV download has a header and the recorded rows', csv.join(' | '));
}

// The workspace view loads its points.
{
  await page.click('#show-workspace');
  await page.waitForFunction(() => /workspace: \d+ tool positions/.test(document.getElementById('status').textContent), null, { timeout: 10_000 });
  check(true, 'the workspace view loads sampled points');
}

// A screenshot, which must show a drawing, not a blank canvas.
{
  await page.click('#show-workspace');  // off again, to see the arm alone
  await page.waitForTimeout(300);
  const png = await page.screenshot({ path: screenshotPath });
  const { width, height, channels, pixels } = decodePng(png);
  const view = await page.locator('#view').boundingBox();
  const background = [0xe9, 0xed, 0xf2];
  const colours = new Set();
  let differing = 0, total = 0;
  for (let y = Math.ceil(view.y); y < Math.min(height, view.y + view.height); y += 2) {
    for (let x = Math.ceil(view.x); x < Math.min(width, view.x + view.width); x += 2) {
      const i = (y * width + x) * channels;
      const rgb = [pixels[i], pixels[i + 1], pixels[i + 2]];
      colours.add(rgb.join(','));
      if (Math.abs(rgb[0] - background[0]) + Math.abs(rgb[1] - background[1]) + Math.abs(rgb[2] - background[2]) > 40) differing += 1;
      total += 1;
    }
  }
  check(colours.size > 100 && differing / total > 0.01,
    `the screenshot shows the robot (${colours.size} colours, ${(100 * differing / total).toFixed(1)}% drawn) -> ${screenshotPath}`);
}

check(pageErrors.length === 0, 'no errors in the page', pageErrors.join('; '));
await browser.close();
browser = null;
server.removeAllListeners('exit');
const code = await new Promise((resolve) => { server.on('exit', (c) => resolve(c)); server.kill('SIGTERM'); });
check(code === 0 && /stopped \(SIGTERM\)/.test(serverErr()), 'armkin serve stops cleanly on SIGTERM', serverErr());
clearTimeout(watchdog);
const failures = failureCount();
console.log(failures === 0 ? 'viewer browser test: all checks passed' : `viewer browser test: ${failures} check(s) failed`);
await finish(failures === 0 ? 0 : 1);
