// Shared by the browser tests: TAP-like checks, `armkin serve --port 0` started and stopped, and
// headless Chromium through playwright-core (from viewer/node_modules).
import { spawn } from 'node:child_process';
import { existsSync } from 'node:fs';
import path from 'node:path';
import { fileURLToPath, pathToFileURL } from 'node:url';

export const SKIP = 77;
export const repo = path.resolve(path.dirname(fileURLToPath(import.meta.url)), '..', '..');
export const chromiumPath = process.env.ARMKIN_CHROMIUM || '/usr/bin/chromium';

let failures = 0;

/** Prints "ok - what" or "not ok - what" (with the detail); counts failures. */
export function check(ok, what, detail = '') {
  console.log(`${ok ? 'ok' : 'not ok'} - ${what}${ok || !detail ? '' : `\n    ${detail}`}`);
  if (!ok) failures += 1;
  return ok;
}

/** Number of failed checks so far. */
export const failureCount = () => failures;

/** Starts `armkin serve --port 0 ARGS`; resolves to {url, proc, stderr()} once it prints its
 *  URL, or rejects with its stderr when it exits first. */
export function startServer(armkin, args, env = process.env) {
  const proc = spawn(armkin, ['serve', '--port', '0', ...args], { stdio: ['ignore', 'pipe', 'pipe'], env });
  let err = '';
  proc.stderr.on('data', (d) => { err += d; });
  return new Promise((resolve, reject) => {
    let out = '';
    proc.stdout.on('data', (d) => {
      out += d;
      if (out.includes('\n')) resolve({ url: out.split('\n')[0].trim(), proc, stderr: () => err });
    });
    proc.on('exit', (code) => reject(new Error(`armkin serve ${args.join(' ')} exited ${code}: ${err}`)));
  });
}

/** Stops a server started by startServer; resolves to its exit code. */
export function stopServer(server) {
  if (server.proc.exitCode !== null) return Promise.resolve(server.proc.exitCode);
  return new Promise((resolve) => {
    server.proc.removeAllListeners('exit');
    server.proc.on('exit', (code) => resolve(code));
    server.proc.kill('SIGTERM');
  });
}

/** playwright-core's chromium, or exits 77 (no Chromium) / 1 (no playwright-core). */
export async function chromiumOrExit() {
  if (!existsSync(chromiumPath)) {
    console.log(`SKIP: no Chromium at ${chromiumPath} (install Debian's chromium, or set ARMKIN_CHROMIUM)`);
    process.exit(SKIP);
  }
  try {
    const { chromium } = await import(pathToFileURL(path.join(repo, 'viewer', 'node_modules', 'playwright-core', 'index.mjs')));
    return chromium;
  } catch (e) {
    console.log(`not ok - playwright-core is missing: run viewer/setup.sh (npm ci in viewer/) first (${e.message})`);
    process.exit(1);
  }
}

/** Headless Chromium with WebGL in software. */
export function launch(chromium) {
  return chromium.launch({
    executablePath: chromiumPath,
    args: ['--headless', '--no-sandbox', '--disable-gpu', '--disable-background-networking'],
  });
}
