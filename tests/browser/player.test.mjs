#!/usr/bin/env node
// The trajectory player in headless Chromium: `armkin trajectory ... > traj.csv`, then
// `armkin serve --trajectory traj.csv` on the RRP built-in, the PUMA 560 DH file and the UR5 URDF
// (with its meshes). For each: the player appears with the CSV's duration, sample count and
// joints; the tool path is drawn; moving the time slider moves the robot, whose tool (the pose
// readout and the drawn tool) is where the CSV's x,y,z says at that time; play advances time.
// On the RRP also a trajectory planned on the page (POST /api/trajectory) against the command.
//   node tests/browser/player.test.mjs path/to/armkin [screenshot-folder]
// Exit 0 pass, 1 fail, 77 skip (no Chromium). About 15 s.
import { execFileSync } from 'node:child_process';
import { mkdirSync, mkdtempSync, rmSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import path from 'node:path';
import { check, chromiumOrExit, failureCount, launch, repo, startServer, stopServer } from './common.mjs';

const armkin = process.argv[2];
const shots = process.argv[3] || '';
const work = mkdtempSync(path.join(tmpdir(), 'armkin-player-'));
const data = path.join(repo, 'data', 'robots');
const chromium = await chromiumOrExit();
const browser = await launch(chromium);
const watchdog = setTimeout(() => { console.log('not ok - the test took longer than 120 s'); process.exit(1); }, 120_000);
if (shots) mkdirSync(shots, { recursive: true });

/** The CSV of `armkin trajectory ARGS` as {header, rows (numbers)}, written to `file` too. */
function trajectory(file, args) {
  const csv = execFileSync(armkin, ['trajectory', ...args], { encoding: 'utf8' });
  writeFileSync(file, csv);
  const lines = csv.trim().split('\n');
  return { header: lines[0].split(','), rows: lines.slice(1).map((l) => l.split(',').map(Number)) };
}

/** Waits until the page has drawn the FK of its latest joint values. */
async function settled(page, before) {
  await page.waitForFunction((b) => Number(document.body.dataset.fkDone || 0) > b, before, { timeout: 10_000 });
  await page.waitForTimeout(150);  // a last queued request, if any
}
const fkCount = (page) => page.evaluate(() => Number(document.body.dataset.fkDone || 0));
const readout = async (page) => (await Promise.all(['x', 'y', 'z'].map((a) => page.textContent(`#pose-${a}`)))).map(Number);
const near = (a, b, tol) => a.length === b.length && a.every((v, i) => Math.abs(v - b[i]) <= tol);

async function checkModel(name, modelArgs, waypointArgs, extra) {
  const csvPath = path.join(work, `${name}.csv`);
  const { header, rows } = trajectory(csvPath, [...modelArgs, ...waypointArgs]);
  const col = (c) => header.indexOf(c);
  const dof = (header.length - 9) / 3;
  const server = await startServer(armkin, [...modelArgs, '--trajectory', csvPath]);
  const page = await browser.newPage({ viewport: { width: 1400, height: 900 } });
  const errors = [];
  page.on('pageerror', (e) => errors.push(e.message));
  page.on('requestfailed', (r) => errors.push(`request failed: ${r.url()}`));
  try {
    await page.goto(server.url);
    await page.waitForFunction(() => document.body.dataset.ready, null, { timeout: 60_000 });
    check(await page.evaluate(() => document.body.dataset.ready) === 'true', `${name}: the page loads`, await page.textContent('#status'));
    const state = await page.evaluate(() => window.__armkinPlayer.state());
    const last = rows.at(-1)[0];
    check(state.loaded && await page.locator('#player').isVisible(), `${name}: the player appears`);
    check(Math.abs(state.duration - last) < 1e-9 && state.samples === rows.length,
      `${name}: it plays the file's ${rows.length} samples over ${last.toFixed(3)} s`, JSON.stringify(state));
    check(state.joints.length === dof && JSON.stringify(state.joints) === JSON.stringify(header.slice(1, 1 + dof)) &&
      await page.locator('#player-legend .item').count() === dof,
    `${name}: ${dof} joints, named as in the CSV`, JSON.stringify(state.joints));
    check(state.plots.length === 3 && state.plots.every((p) => p.series === dof),
      `${name}: three plots (positions, speeds, accelerations) of every joint`, JSON.stringify(state.plots));
    const drawnPath = await page.evaluate(() => window.__armkinScene.path());
    check(drawnPath?.points === rows.length, `${name}: the tool path is drawn in 3D`, JSON.stringify(drawnPath));
    const clock = await page.textContent('#player-clock');
    check(clock === `0.00 / ${last.toFixed(2)} s`, `${name}: the clock reads ${clock}`);

    // The slider: at a sample's time the tool is at that row's x,y,z.
    const start = await readout(page);
    const row = rows[Math.floor(rows.length * 0.6)];
    let before = await fkCount(page);
    await page.locator('#player-time').fill(String(row[0]));
    await settled(page, before);
    const shown = await readout(page);
    const expected = [row[col('x')], row[col('y')], row[col('z')]];
    check(!near(shown, start, 1) && near(shown, expected, 2e-3),
      `${name}: the slider at t = ${row[0]} s moves the tool to the CSV's x,y,z`, `readout ${shown} vs CSV ${expected}; start ${start}`);
    const tool = await page.evaluate(() => window.__armkinScene.tool());
    check(near(tool.map((v) => v * 1000), expected, 2e-3), `${name}: the drawn tool is there too`, `${tool} m`);
    const q = await Promise.all([...Array(dof).keys()].map((i) => page.inputValue(`#joint-${i}-value`)));
    check(near(q.map(Number), row.slice(1, 1 + dof), 2e-3), `${name}: the joint sliders follow`, `${q} vs ${row.slice(1, 1 + dof)}`);

    // Play from the start (x2 on the RRP: faster than x1 can go): time advances and the robot
    // moves; pause holds it where it is. Every trajectory here lasts more than 1.5 s.
    const speed = name === 'rrp' ? 2 : 1;
    const wait = name === 'rrp' ? 800 : 500;
    await page.locator('#player-time').fill('0');
    await page.selectOption('#player-speed', String(speed));
    before = await fkCount(page);
    await page.click('#player-play');
    await page.waitForTimeout(wait);
    await page.click('#player-play');
    await settled(page, before);
    const played = await page.evaluate(() => window.__armkinPlayer.state());
    check(!played.playing && played.time > (speed === 1 ? 0.1 : 1.25 * wait / 1000) && played.time < last,
      `${name}: play at x${speed} advances time (to ${played.time.toFixed(2)} s in ${wait / 1000} s)`, JSON.stringify(played));
    await page.waitForTimeout(200);
    check((await page.evaluate(() => window.__armkinPlayer.state())).time === played.time, `${name}: pause holds the time`);
    const at = await page.evaluate((t) => window.__armkinPlayer.at(t), played.time);
    const boxes = await Promise.all([...Array(dof).keys()].map((i) => page.inputValue(`#joint-${i}-value`)));
    check(near(boxes.map(Number), at, 2e-3) && !near(await readout(page), start, 1e-3),
      `${name}: the robot is at the paused time`, `${boxes} vs ${at}`);

    await page.locator('#player-time').fill(String(row[0]));
    await page.waitForTimeout(300);
    if (shots) await page.screenshot({ path: path.join(shots, `player-${name}.png`) });
    if (extra) await extra(page);
    check(errors.length === 0, `${name}: no errors in the page`, errors.join('; '));
  } catch (e) {
    check(false, `${name}: ${e.message}`);
  } finally {
    await page.close();
    check(await stopServer(server) === 0, `${name}: armkin serve stops cleanly`, server.stderr());
  }
}

/** A trajectory planned on the page: the same samples as `armkin trajectory` for the waypoints;
 *  a rate beyond the sample cap is refused in words. */
async function planOnThePage(page) {
  await page.click('#player-make summary');
  await page.fill('#player-waypoints', '0, 0, 0\n90, 30, 100');
  await page.selectOption('#player-profile', 'trapezoid');
  await page.fill('#player-rate', '50');
  const before = await page.evaluate(() => Number(document.body.dataset.trajectory || 0));
  await page.click('#player-plan');
  await page.waitForFunction((b) => Number(document.body.dataset.trajectory || 0) > b, before, { timeout: 10_000 });
  const { rows } = trajectory(path.join(work, 'planned.csv'), ['--to', '0,0,0', '--to', '90,30,100', '--profile', 'trapezoid', '--rate', '50']);
  const state = await page.evaluate(() => window.__armkinPlayer.state());
  check(state.source === 'request' && state.samples === rows.length && Math.abs(state.duration - rows.at(-1)[0]) < 1e-9,
    `rrp: a trajectory planned on the page has armkin trajectory's ${rows.length} samples`, JSON.stringify(state));
  const mid = rows[Math.floor(rows.length / 2)];
  const q = await page.evaluate((t) => window.__armkinPlayer.at(t), mid[0]);
  check(near(q, mid.slice(1, 4), 1e-5), 'rrp: and its joint values', `${q} vs ${mid.slice(1, 4)}`);
  if (shots) await page.screenshot({ path: path.join(shots, 'player-rrp-planned.png') });
  await page.fill('#player-rate', '1e9');
  await page.click('#player-plan');
  await page.waitForFunction(() => document.getElementById('player-message').dataset.status === 'error', null, { timeout: 10_000 });
  const message = await page.textContent('#player-message');
  check(/more than the 20000 the viewer plays/.test(message), 'rrp: a huge rate is refused in words', message);
}

await checkModel('rrp', [], ['--to', '0,0,0', '--to', '90,30,100', '--to', '-45,-20,20'], planOnThePage);
await checkModel('puma560.dh', ['--dh', path.join(data, 'puma560.dh')],
  ['--to', '0,0,0,0,0,0', '--to', '120,60,-120,60,60,120', '--rate', '50']);
await checkModel('ur5.urdf', ['--urdf', path.join(data, 'ur5.urdf'), '--tip', 'tool0'],
  // 60 deg/s (4.6 s in all, not the URDF's 1.9 s): on a loaded machine the pause click can land
  // more than a second after the play click, and the playhead must not reach the end first.
  ['--to', '0,-90,90,-90,-90,0', '--to', '120,-45,30,-120,-30,90', '--to', '0,-90,90,-90,-90,0', '--rate', '50', '--vel', '60']);

await browser.close();
clearTimeout(watchdog);
rmSync(work, { recursive: true, force: true });
const failures = failureCount();
console.log(failures === 0 ? 'player browser test: all checks passed' : `player browser test: ${failures} check(s) failed`);
process.exit(failures === 0 ? 0 : 1);
